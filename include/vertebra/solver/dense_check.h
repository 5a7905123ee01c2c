// The dense check: every constraint family evaluated between the constraint
// points, in natural units, at `dense_check.rate` samples t_k = k / rate and
// on both sides of every base knot and phase switch (Side::kBefore and
// kAfter, common/time_grid.h). A plan succeeds only when every family is
// within its dense tolerance (ProblemConfig::dense_tol_*).
//
// Per family, the value at one sample (>= 0, 0 = satisfied):
//   dynamics_linear    |e_lin|, e = (A_G base columns)^-1 g_d   [m/s^2]
//   dynamics_angular   |e_ang|                                   [rad/s^2]
//   range_of_motion    box excess of the foot in its segment frame [m]
//   terrain_stance     |p_z - h(p_x, p_y)| of a stance foot      [m]
//   terrain_swing      max(0, h + clearance - p_z) of a swing foot [m]
//   terrain_slope      max(0, atan |grad h| - max_stance_slope)  [rad]
//   stance_slip        |p(t) - p(touch-down)| of a stance foot   [m]
//   unilateral_force   max(0, -f.n)                              [N]
//   friction           max(0, |f_t| - mu f.n), the true cone     [N]
//   max_normal_force   max(0, f.n - f_max)                       [N]
//   torso_position / _velocity / _acceleration   excess over the joint limit
//   base_height        excess of z - h outside [h_min, h_max]    [m]
//   base_attitude      excess of |roll|, |pitch| over the bounds [rad]
//   foot_separation    max(0, d_min - u . (p_front - p_hind))    [m]
//   leg_joint_position excess of the IK joint positions over their limits, and
//                      of the planar reach over its bounds (leg_joint_model.h) [rad | m]
//   leg_joint_velocity max(0, |qd_i| - limit), qd = J^-1 v_SF_S  [rad/s]
//   leg_joint_torque   max(0, |tau_i| - limit), tau = -J^T f_S   [N m]
//   torso_joint_torque max(0, |tau_j| - limit), Newton-Euler     [N m | N]
// (the leg families only for HAA-HFE-KFE legs; tolerances joint_limits.dense_tolerance)
// Each value is the worst over feet, joints and components at that sample.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "vertebra/problem/planning_problem.h"

namespace vertebra {

enum class DenseFamily : int {
  kDynamicsLinear = 0,
  kDynamicsAngular,
  kRangeOfMotion,
  kTerrainStance,
  kTerrainSwing,
  kTerrainSlope,
  kStanceSlip,
  kUnilateralForce,
  kFriction,
  kMaxNormalForce,
  kTorsoPosition,
  kTorsoVelocity,
  kTorsoAcceleration,
  kBaseHeight,
  kBaseAttitude,
  kFootSeparation,
  kLegJointPosition,
  kLegJointVelocity,
  kLegJointTorque,
  kTorsoJointTorque,
  kCount
};
constexpr int kNumDenseFamilies = static_cast<int>(DenseFamily::kCount);

const char* DenseFamilyName(DenseFamily f);  // e.g. "dynamics_linear"
const char* DenseFamilyUnit(DenseFamily f);  // e.g. "m/s^2"
// The family's dense tolerance in `config` (natural units).
double DenseTolerance(const ProblemConfig& config, DenseFamily f);

struct DenseFamilyResult {
  bool present = false;     // the problem has this family (e.g. no torso families on a rigid plan)
  double max = 0.0;         // largest value over the samples
  double rms = 0.0;         // RMS over the samples
  double worst_time = 0.0;  // [s] where max occurs
  bool worst_before = false;  // max is the left-hand limit at worst_time
  double tolerance = 0.0;
  bool passed() const { return !present || max <= tolerance; }
};

struct DenseSample {
  double t = 0.0;
  Side side = Side::kAfter;
};

// The largest |value| / limit of a joint quantity over the dense samples.
struct JointLimitRatio {
  bool present = false;
  double ratio = 0.0;    // |value| / limit
  double value = 0.0;    // signed, natural units
  double limit = 0.0;
  double t = 0.0;        // [s]
  std::string joint;     // URDF joint name
};
enum class JointRatioKind : int { kLegVelocity = 0, kLegTorque, kTorsoVelocity, kTorsoTorque, kCount };
const char* JointRatioName(JointRatioKind kind);  // e.g. "leg_torque"

struct DenseCheck {
  double rate_hz = 0.0;
  // Worst joint velocity and torque against their (scaled) limits.
  std::array<JointLimitRatio, static_cast<int>(JointRatioKind::kCount)> joint_ratios;
  std::vector<DenseSample> samples;                 // in time order
  std::array<DenseFamilyResult, kNumDenseFamilies> families;
  // values[k * kNumDenseFamilies + f]: family f at samples[k] (0 when absent).
  std::vector<double> values;

  bool passed() const;
  // The family with the largest max / tolerance ratio (the first one when all pass).
  DenseFamily worst() const;
  // "dense check: friction = 3.2 N at t = 1.2 s (before the switch), tolerance 0.5 N"
  std::string WorstMessage() const;
};

// The sample times: k / rate for k = 0 .. round(T rate) (canonical), and both sides of
// every base knot and phase switch strictly inside (0, T).
std::vector<DenseSample> DenseSampleTimes(const Trajectory& trajectory, double rate_hz);

DenseCheck CheckDense(const PlanningProblem& problem);

// dense.csv (the samples and values of a DenseCheck): io/dense_csv.h.

}  // namespace vertebra
