// The one description of every scalar problem option: its problem-file path,
// C++ type and member, default, unit, bounds and doc line. ProblemConfig's
// fields are declared from this list (problem_config.h), and one visitor
// (VisitOptions) over it drives the YAML loader, ProblemConfig::Validate, the
// YAML emitter the DDS client sends (ProblemConfigToYaml), the `problem` echo
// in plan.json (ProblemConfigToJson, io/problem_json.cpp) and the options
// table of config/problems/README.md (OptionsMarkdownTable, checked by
// test/problem/problem_options_test.cpp).
//
// Adding an option: add ONE line to VERTEBRA_PROBLEM_OPTIONS below:
//   X(type, member, "yaml.path", default, "unit", bounds, "doc line")
// - type: bool, int, double, std::string, Vec3 or std::optional<double>
//   (optional: absent unless given; not echoed or sent when absent).
// - "yaml.path": the dotted problem-file key; a new first segment becomes a new
//   top-level mapping (unknown-key checks follow the table).
// - bounds: one of the constructors below (Any(), Name(), Path(), OneOf(...),
//   Positive(), PositiveAtMost(b), PositiveBelow(b), AtLeast(b), Within(b),
//   Range(lo, hi)); bounds come from include/vertebra/common/limits.h.
// - then regenerate the README table (the test prints it; or run the test with
//   VERTEBRA_UPDATE_DOCS=1) and, if the round-trip test's automatic
//   non-default value does not suit the option, give it one there.
// Nothing else: no loader, validation, echo, DDS or IDL edit. Checks that relate
// two fields (a spacing <= duration, min < max) stay in ValidateRelations
// (problem_config.cpp). Structured keys (goal.x/goal.y, terrain,
// reference.points) are handled by hand next to the visitor. Options of the
// joint-space families are the same kind of line in VERTEBRA_JOINT_LIMIT_OPTIONS
// (joint_limit_config.h), stored in ProblemConfig::joint_limits.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "vertebra/common/limits.h"
#include "vertebra/common/spatial.h"
#include "vertebra/problem/joint_limit_config.h"

namespace vertebra {

struct ProblemConfig;

// How an option's value is checked (messages name the field and the bound).
struct OptionBounds {
  enum class Kind {
    kAny,             // no check (bools)
    kName,            // non-empty, at most limits::kMaxNameLength characters
    kPath,            // a file name, relative to the problem file's directory; sent nowhere
    kOneOf,           // one of `choices` ("a|b")
    kPositive,        // finite, > 0, and <= hi (< hi if hi_open)
    kAtLeast,         // finite, >= lo (lo > 0)
    kWithin,          // finite, |v| <= hi
    kRange,           // finite, lo <= v <= hi
  };
  Kind kind = Kind::kAny;
  double lo = 0.0;
  double hi = std::numeric_limits<double>::infinity();
  bool hi_open = false;
  const char* choices = "";
};

namespace option_bounds {
constexpr OptionBounds Any() { return {}; }
constexpr OptionBounds Name() { return {OptionBounds::Kind::kName}; }
constexpr OptionBounds Path() { return {OptionBounds::Kind::kPath}; }
constexpr OptionBounds OneOf(const char* choices) {
  return {OptionBounds::Kind::kOneOf, 0.0, std::numeric_limits<double>::infinity(), false, choices};
}
constexpr OptionBounds Positive() { return {OptionBounds::Kind::kPositive}; }
constexpr OptionBounds PositiveAtMost(double hi) { return {OptionBounds::Kind::kPositive, 0.0, hi}; }
constexpr OptionBounds PositiveBelow(double hi) { return {OptionBounds::Kind::kPositive, 0.0, hi, true}; }
constexpr OptionBounds AtLeast(double lo) { return {OptionBounds::Kind::kAtLeast, lo}; }
constexpr OptionBounds Within(double hi) { return {OptionBounds::Kind::kWithin, 0.0, hi}; }
constexpr OptionBounds Range(double lo, double hi) { return {OptionBounds::Kind::kRange, lo, hi}; }
}  // namespace option_bounds

// Units: s, m, rad, m/s, Hz; "h0" = fraction of the nominal base height; "" = dimensionless.
// clang-format off
#define VERTEBRA_PROBLEM_OPTIONS(X) \
  X(std::string, robot, "robot", "spot_articulated", "", Name(), \
    "robot id (`config/robots/<id>.yaml`) or path to a role file") \
  X(bool, rigid, "rigid", false, "", Any(), \
    "rigid torso: no torso-joint variables, the torso is locked at `torso_nominal` and the dynamics use the single-rigid-body tree (SRBD) instead of TRBD") \
  X(std::string, gait, "gait", "bound", "", Name(), \
    "`stand`, `walk`, `trot`, `pace`, `bound`, `gallop`, `pronk` (see \"Gait cycles\")") \
  X(std::string, gaits_file, "gaits_file", "", "", Path(), \
    "gait durations file, format of `gaits.yaml` here, relative to the problem file (default: the embedded durations); not accepted by a server") \
  X(double, duration, "duration", 3.0, "s", PositiveAtMost(limits::kMaxDuration), \
    "horizon T, on the 0.1 ms grid; a moving gait needs T > `initial_stance + final_stance` (0.6 s by default)") \
  X(std::string, cycle_rule, "gait_cycle.rule", "speed_adaptive", "", OneOf("speed_adaptive|fixed"), \
    "`speed_adaptive`: shorten the gait's durations when a stance would carry the base too far (\"Gait cycle rule\"); `fixed`: the durations as they are") \
  X(double, cycle_box_fraction, "gait_cycle.box_fraction", 0.7, "", Range(0.1, 1.0), \
    "f in the gait cycle rule") \
  X(Vec3, initial_position, "initial.position", Vec3::Zero(), "m", Within(limits::kMaxCoordinate), \
    "start base position [x, y, z]; z is ignored (terrain height + h0 is used)") \
  X(double, initial_yaw, "initial.yaw", 0.0, "rad", Within(limits::kMaxAngle), \
    "initial heading; `distance` is travelled along it") \
  X(Vec3, initial_velocity, "initial.velocity", Vec3::Zero(), "m/s", Within(limits::kMaxBaseSpeed), \
    "initial base velocity [vx, vy, vz] in I (fixed, like the start pose)") \
  X(double, distance, "distance", 2.5, "m", Within(limits::kMaxDistance), \
    "travel along the initial heading when `goal.x`/`goal.y` are not given") \
  X(std::optional<double>, goal_yaw, "goal.yaw", std::nullopt, "rad", Within(limits::kMaxAngle), \
    "final yaw, with roll = pitch = 0; absent: the final orientation is free") \
  X(bool, final_at_rest, "final_at_rest", true, "", Any(), \
    "base velocity (linear and Euler rates) zero at T; false: only the final position is fixed") \
  X(std::optional<double>, friction_coefficient, "friction_coefficient", std::nullopt, "", PositiveAtMost(limits::kMaxFriction), \
    "problem-level mu; precedence: the terrain's mu (terrain parameter or height-map file) > this > the robot's (role file, 0.8 for Spot)") \
  X(double, base_node_dt, "discretization.base_node_dt", 0.1, "s", AtLeast(limits::kMinDiscretizationDt), \
    "longest piece of the base and torso-joint splines (<= T). Knots sit at 0, T and every phase switch; each interval between two of them is cut into ceil(length / base_node_dt) equal pieces") \
  X(double, dynamics_dt, "discretization.dynamics_dt", 0.1, "s", AtLeast(limits::kMinDiscretizationDt), \
    "longest spacing of the dynamics collocation points inside a piece (<= T)") \
  X(bool, dynamics_both_sides, "discretization.dynamics_both_sides", true, "", Any(), \
    "collocate the dynamics at both one-sided limits of every knot; `false` is round 1's scheme: right-hand limits at times k * dynamics_dt only") \
  X(int, collocation_midpoints, "discretization.collocation_midpoints", 0, "", Range(0, 5), \
    "interior collocation points per piece, at least") \
  X(bool, continuous_forces, "discretization.continuous_forces", true, "", Any(), \
    "a stance force is zero at its touch-down and at its lift-off; `false` leaves them free, so a force may jump at a contact switch") \
  X(double, rom_dt, "discretization.rom_dt", 0.08, "s", AtLeast(limits::kMinDiscretizationDt), \
    "spacing of the range-of-motion and foot-separation checks (range of motion is also checked at every collocation point and a quarter swing piece after lift-off and before touch-down)") \
  X(double, contact_dt, "discretization.contact_dt", 0.05, "s", AtLeast(limits::kMinDiscretizationDt), \
    "spacing of the swing-foot terrain checks (at least one interior check per swing)") \
  X(int, swing_pieces, "discretization.swing_pieces", 2, "", Range(1, limits::kMaxPieces), \
    "cubic Hermite pieces per swing of a foot-position spline") \
  X(int, stance_force_pieces, "discretization.stance_force_pieces", 3, "", Range(1, limits::kMaxPieces), \
    "kept for old problem files and plan.json; forces have one linear piece per base piece (see \"Transcription\")") \
  X(double, base_height_min, "bounds.base_height_min", 0.6, "h0", Positive(), \
    "base height above the terrain under it, lower bound (< `base_height_max`)") \
  X(double, base_height_max, "bounds.base_height_max", 1.25, "h0", PositiveAtMost(limits::kMaxHeightFraction), \
    "base height above the terrain under it, upper bound") \
  X(double, roll_max, "bounds.roll_max", 0.5, "rad", PositiveBelow(limits::kMaxTiltBound), \
    "bound on the absolute roll angle") \
  X(double, pitch_max, "bounds.pitch_max", 0.6, "rad", PositiveBelow(limits::kMaxTiltBound), \
    "bound on the absolute pitch angle") \
  X(double, foot_separation_min, "bounds.foot_separation_min", 0.05, "m", Within(limits::kMaxBoundLength), \
    "each front foot at least this far ahead of the hind foot on its side, along the body's forward axis") \
  X(double, swing_clearance, "bounds.swing_clearance", 0.0, "m", Within(limits::kMaxBoundLength), \
    "minimum height of a swing foot above the terrain") \
  X(double, max_stance_slope, "bounds.max_stance_slope", 0.6, "rad", PositiveBelow(limits::kMaxTiltBound), \
    "steepest ground a stance foot may stand on") \
  X(double, force_smoothness, "costs.force_smoothness", 1e-3, "", Range(0.0, limits::kMaxWeight), \
    "weight of the contact-force rates, scaled by the robot's weight (0 disables)") \
  X(double, base_smoothness, "costs.base_smoothness", 1e-3, "", Range(0.0, limits::kMaxWeight), \
    "weight of the base accelerations at the dynamics times, scaled by g (0 disables)") \
  X(double, acceleration_jump, "costs.acceleration_jump", 1e-2, "", Range(0.0, limits::kMaxWeight), \
    "weight of the jumps of the base, Euler-angle and torso-joint accelerations at the spline nodes (0 disables)") \
  X(double, swing_smoothness, "costs.swing_smoothness", 1e-2, "", Range(0.0, limits::kMaxWeight), \
    "weight of the swing-foot accelerations at sampled times (0 disables)") \
  X(double, reference_position_weight, "reference.position_weight", 1.0, "1/m", Range(0.0, limits::kMaxWeight), \
    "weight of the reference position error (with `reference.points`)") \
  X(double, reference_orientation_weight, "reference.orientation_weight", 0.5, "1/rad", Range(0.0, limits::kMaxWeight), \
    "weight of the reference Euler-angle error (with `reference.points`)") \
  X(double, tolerance, "solver.tolerance", 1e-4, "natural units", PositiveAtMost(limits::kMaxTolerance), \
    "success: every constraint family's largest violation at its constraint points is <= this (m, rad, N, m/s^2, rad/s^2 ...)") \
  X(int, max_outer_iterations, "solver.max_outer_iterations", 40, "", Range(1, limits::kMaxOuterIterations), \
    "augmented-Lagrangian outer iterations") \
  X(int, restart_after, "solver.restart_after", 15, "", Range(0, limits::kMaxOuterIterations), \
    "outer iterations after which a solve (or refinement round) that has not met every tolerance restarts its augmented Lagrangian at the current iterate: multipliers 0, penalties 1, as a cold solve starts; again after as many more; 0 never (see \"Outer loop\")") \
  X(int, max_inner_iterations, "solver.max_inner_iterations", 30, "", Range(1, limits::kMaxInnerIterations), \
    "Ceres (Levenberg-Marquardt) iterations per outer iteration; 30 rather than round 1's 100 halves the total inner iterations (default bound 375 vs 787)") \
  X(int, warm_first_inner_iterations, "solver.warm_first_inner_iterations", 10, "", Range(1, limits::kMaxInnerIterations), \
    "Ceres iterations of the first outer iteration of a replan warm-started with the previous plan's multipliers (vertebra-mpc, the server's warm starts by id); the multipliers are updated sooner. Measured on the 3 m trot loop (30 s budget): median inner iterations per warm replan 118.5 vs 130 (joint-space families off) and 165.5 vs 188.5 (on) against 30") \
  X(double, max_time, "solver.max_time", 60.0, "s", PositiveAtMost(limits::kMaxSolverTime), \
    "wall-clock budget of the solve; when it runs out the best iterate is written and the exit status is 4") \
  X(int, threads, "solver.threads", 0, "", Range(0, limits::kMaxThreads), \
    "threads that evaluate the constraint blocks, 0 = number of cores (a server caps it at its per-job count); the plan is the same for every count (parallel_evaluation.h)") \
  X(std::string, sparse_library, "solver.sparse_library", "eigen", "", OneOf("eigen|suite_sparse"), \
    "sparse Cholesky (Eigen's measured ~1.7x faster per solve than CHOLMOD here)") \
  X(int, max_refinements, "solver.max_refinements", 4, "", Range(0, 10), \
    "rounds of mesh refinement after a solve that holds at its points but fails the dense check (see \"Mesh refinement\")") \
  X(double, output_rate, "output.rate", 100.0, "Hz", PositiveAtMost(limits::kMaxOutputRate), \
    "sample rate of trajectory.csv") \
  X(double, dense_rate, "dense_check.rate", 1000.0, "Hz", PositiveAtMost(10000.0), \
    "dense-check sample rate") \
  X(double, dense_tol_dynamics_linear, "dense_check.tolerance.dynamics_linear", 0.5, "m/s^2", Positive(), \
    "base linear-acceleration error of the TRBD dynamics") \
  X(double, dense_tol_dynamics_angular, "dense_check.tolerance.dynamics_angular", 1.0, "rad/s^2", Positive(), \
    "base angular-acceleration error") \
  X(double, dense_tol_force, "dense_check.tolerance.force", 0.5, "N", Positive(), \
    "`unilateral_force`, `friction` (the true cone), `max_normal_force`") \
  X(double, dense_tol_position, "dense_check.tolerance.position", 1e-3, "m", Positive(), \
    "`range_of_motion`, `terrain_stance`, `terrain_swing`, `stance_slip`, `base_height`, `foot_separation`") \
  X(double, dense_tol_angle, "dense_check.tolerance.angle", 1e-3, "rad", Positive(), \
    "`torso_position` (m for a prismatic joint), `base_attitude`, `terrain_slope`") \
  X(double, dense_tol_torso_velocity, "dense_check.tolerance.torso_velocity", 1e-2, "rad/s", Positive(), \
    "`torso_velocity` (m/s for a prismatic joint)") \
  X(double, dense_tol_torso_acceleration, "dense_check.tolerance.torso_acceleration", 0.1, "rad/s^2", Positive(), \
    "`torso_acceleration` (m/s^2 for a prismatic joint)")
// clang-format on

// A joint-limit option (VERTEBRA_JOINT_LIMIT_OPTIONS): a member of the
// JointLimitConfig that ProblemConfig::joint_limits holds.
template <class T>
struct JointLimitMember {
  T JointLimitConfig::*field;
};

// Where an option lives: a ProblemConfig member, or a joint_limits member.
using OptionMember = std::variant<bool ProblemConfig::*, int ProblemConfig::*, double ProblemConfig::*,
                                  std::string ProblemConfig::*, Vec3 ProblemConfig::*,
                                  std::optional<double> ProblemConfig::*, JointLimitMember<bool>,
                                  JointLimitMember<double>>;

struct OptionInfo {
  const char* path;    // problem-file key, dotted ("discretization.dynamics_dt")
  OptionMember member;
  const char* unit;    // "" for dimensionless, names, flags and counts
  OptionBounds bounds;
  const char* doc;
  const char* type_name;  // "number", "integer", "bool", "string", "[x, y, z]", "number (optional)"
};

// Every option, in the table's order: VERTEBRA_PROBLEM_OPTIONS, then
// VERTEBRA_JOINT_LIMIT_OPTIONS.
const std::vector<OptionInfo>& ProblemOptions();

// Calls f(value) with value = the member of `config` that option `o` names (a
// reference, const if `config` is const).
template <class Config, class F>
void VisitOption(const OptionInfo& o, Config& config, F&& f) {
  std::visit(
      [&](auto member) {
        if constexpr (std::is_same_v<decltype(member), JointLimitMember<bool>> ||
                      std::is_same_v<decltype(member), JointLimitMember<double>>)
          f(config.joint_limits.*(member.field));
        else
          f(config.*member);
      },
      o.member);
}

// Calls f(info, value) for every option (VisitOption). The one visitor every consumer uses.
template <class Config, class F>
void VisitOptions(Config& config, F&& f) {
  for (const OptionInfo& o : ProblemOptions()) VisitOption(o, config, [&](auto& value) { f(o, value); });
}

inline bool IsIntegerOption(const OptionInfo& o) { return std::holds_alternative<int ProblemConfig::*>(o.member); }

// The keys the problem file has besides the table (handled by hand).
// schema_version, description, goal.x, goal.y, terrain, reference.points.
const std::vector<std::string>& StructuredProblemKeys();

// The options table of config/problems/README.md (markdown, one row per option).
std::string OptionsMarkdownTable();

}  // namespace vertebra
