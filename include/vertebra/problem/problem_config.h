// Everything that defines one planning problem, with embedded defaults: the
// thesis's example plan (articulated bound, 2.5 m in 3 s, flat ground).
// YAML files in config/problems/ override any subset of the fields; the
// schema is documented in config/problems/README.md.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vertebra/common/spatial.h"
#include "vertebra/common/status.h"
#include "vertebra/problem/joint_limit_config.h"
#include "vertebra/terrain/terrain_factory.h"

namespace vertebra {

struct ReferencePoint {
  double t = 0.0;                  // [s]
  Vec3 position = Vec3::Zero();    // r_IB [m]
  std::optional<Vec3> euler;       // theta_IB [rad]
};

struct ProblemConfig {
  std::string robot = "spot_articulated";
  bool rigid = false;              // torso joint variables are not created

  std::string gait = "bound";
  double duration = 3.0;           // T [s]
  std::string gaits_file;          // optional gait durations (config/problems/gaits.yaml)
  // Gait cycle rule (planning_problem.h): "speed_adaptive" scales every duration by
  // s = max(0.3, f L / (v T_st)) when v T_st > f L (v cruise speed, T_st longest stance,
  // L shortest range-of-motion box length, f = cycle_box_fraction); "fixed" never does.
  std::string cycle_rule = "speed_adaptive";
  double cycle_box_fraction = 0.7;

  // Start: base at rest, nominal height above the terrain, level.
  Vec3 initial_position = Vec3::Zero();   // x, y [m]; z is ignored (nominal height used)
  double initial_yaw = 0.0;               // [rad]
  Vec3 initial_velocity = Vec3::Zero();   // [m/s] in I
  // Goal: base position (x, y) [m] reached at T; z = terrain + nominal height.
  double distance = 2.5;                  // used when goal_xy is not given: along the initial heading
  std::optional<Eigen::Vector2d> goal_xy;
  std::optional<double> goal_yaw;         // final orientation constraint (roll = pitch = 0)
  bool final_at_rest = true;              // zero base velocity at T

  std::string terrain = "flat";
  TerrainParams terrain_params;
  std::optional<double> friction_coefficient;  // problem-level mu (terrain's wins)

  // Discretization [s]. Base/torso knots: every phase switch, plus equal pieces of at
  // most base_node_dt between them (trajectory.h BaseKnotTimes).
  double base_node_dt = 0.1;
  // Dynamics collocation per base piece: both ends (each one-sided limit at a knot) and
  // interior points, at least collocation_midpoints and at most dynamics_dt apart.
  double dynamics_dt = 0.1;
  bool dynamics_both_sides = true;   // false: right-hand limit at knots only (the old scheme)
  int collocation_midpoints = 0;
  // Stance forces start at zero at touch-down and return to zero at lift-off.
  bool continuous_forces = true;
  double rom_dt = 0.08;
  double contact_dt = 0.05;        // force and swing-terrain checks
  int swing_pieces = 2;
  int stance_force_pieces = 3;

  // Bounds that keep "feasible" sensible.
  double base_height_min = 0.6;    // fraction of nominal height
  double base_height_max = 1.25;   // fraction of nominal height
  double roll_max = 0.5;           // [rad]
  double pitch_max = 0.6;          // [rad]
  double foot_separation_min = 0.05;  // [m] front foot ahead of the hind foot, per side
  double swing_clearance = 0.0;    // [m] minimum swing-foot height above the terrain
  double max_stance_slope = 0.6;   // [rad] steepest ground a stance foot may stand on

  // Costs (dimensionless weights; 0 disables).
  double force_smoothness = 1e-3;
  double base_smoothness = 1e-3;
  double acceleration_jump = 1e-2;
  double swing_smoothness = 1e-2;   // swing-foot acceleration at sampled times  // jump of base/torso accelerations at spline nodes
  std::vector<ReferencePoint> reference;  // optional reference base path
  double reference_position_weight = 1.0;   // [1/m]
  double reference_orientation_weight = 0.5;  // [1/rad]

  // Solver.
  double tolerance = 1e-4;         // every family, natural units
  int max_outer_iterations = 40;
  int max_inner_iterations = 30;   // measured: 30 halves the total inner iterations of 100 (default bound 375 vs 787)
  double max_time = 60.0;          // [s] wall-clock budget
  int threads = 0;                 // 0: number of cores
  // Eigen's sparse Cholesky measured ~1.7x faster per solve than CHOLMOD here.
  std::string sparse_library = "eigen";  // or "suite_sparse"
  double output_rate = 100.0;      // [Hz] trajectory.csv
  // Mesh refinement: rounds of splitting the base pieces where the dense check fails.
  int max_refinements = 4;

  // Dense check (solver/dense_check.h): success needs every family within these
  // tolerances at dense_rate samples and on both sides of every knot and switch.
  double dense_rate = 1000.0;              // [Hz]
  double dense_tol_dynamics_linear = 0.5;  // [m/s^2] base linear-acceleration error
  double dense_tol_dynamics_angular = 1.0; // [rad/s^2] base angular-acceleration error
  double dense_tol_force = 0.5;            // [N] unilateral, friction, maximum normal force
  double dense_tol_position = 1e-3;        // [m] terrain, range of motion, base height, separation
  double dense_tol_angle = 1e-3;           // [rad] torso position (or m), base attitude, slope
  double dense_tol_torso_velocity = 1e-2;  // [rad/s or m/s]
  double dense_tol_torso_acceleration = 0.1;  // [rad/s^2 or m/s^2]

  // Joint-space families (joint_limit_config.h; problem file block `joint_limits:`).
  JointLimitConfig joint_limits;

  // Checks every field; messages name the field.
  Status Validate() const;
};

// Applies a YAML file's fields on top of `config`. Errors name the file and field.
Status LoadProblemFile(const std::string& path, ProblemConfig* config);
// The same for YAML text; `source` names it in errors and is the directory
// base of relative file names in it (gaits_file, a height map's file).
Status ParseProblemYaml(const std::string& text, const std::string& source, ProblemConfig* config);

}  // namespace vertebra
