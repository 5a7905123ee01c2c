# The discretization, bounds, cost, solver and output fields of a problem
# (the problem-file keys of the same names, config/problems/README or
# include/vertebra/problem/problem_config.h).
float64 base_node_dt
float64 dynamics_dt
bool dynamics_both_sides
float64 rom_dt
float64 contact_dt
int32 swing_pieces
int32 stance_force_pieces
float64 base_height_min
float64 base_height_max
float64 roll_max
float64 pitch_max
float64 foot_separation_min
float64 swing_clearance
float64 force_smoothness
float64 base_smoothness
float64 acceleration_jump
float64 tolerance
int32 max_outer_iterations
int32 max_inner_iterations
# The solver's own wall-clock budget in s (code 4 when reached).
float64 max_time
# 0: the server's per-job thread count; capped by the server.
int32 threads
# "suite_sparse" or "eigen"
string sparse_library
# trajectory_csv sample rate in Hz
float64 output_rate
bool has_friction_coefficient
# Problem-level friction coefficient (the terrain's wins).
float64 friction_coefficient
