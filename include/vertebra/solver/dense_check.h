// The dense check: every constraint family evaluated between the constraint
// points, in natural units, at `dense_check.rate` samples t_k = k / rate and
// on both sides of every base knot and phase switch (Side::kBefore and
// kAfter, common/time_grid.h). A plan succeeds only when every family is
// within its dense tolerance (ProblemConfig::dense_tol_*).
//
// Per family (DenseFamily, kDenseFamilies in problem/constraint_families.h:
// name, unit, the value at one sample, tolerance), the value at one sample
// (>= 0, 0 = satisfied), e.g. dynamics_linear |e_lin|, e = (A_G base
// columns)^-1 g_d [m/s^2]; the leg families only for HAA-HFE-KFE legs.
// Each value is the worst over feet, joints and components at that sample.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "vertebra/problem/planning_problem.h"

namespace vertebra {

// DenseFamily, DenseFamilyName, DenseFamilyUnit: problem/constraint_families.h.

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
