// The constraint families, registered once.
//
// kFamilies has one row per ConstraintFamily (a static_assert checks that it
// covers the enum, in enum order): its name (report.json `violations` key,
// progress line), natural unit, assembly group (PlanningProblem::Assemble runs
// one function per group), whether it is on by default, what its natural
// violation measures (Constraint::NaturalViolation) and the dense-check
// metrics that re-check it between the constraint points (kDenseFamilies).
// The report, the dense check, the progress line, the service reply (through
// report.json) and the family table of include/vertebra/io/schemas.md
// (generated; test problem.ConstraintFamilies.SchemasTableIsTheGeneratedOne)
// read these tables.
//
// Adding a family: a ConstraintFamily enumerator and a kFamilies row here; its
// Constraint class (problem/<name>_constraint.h/.cpp); one line in its group's
// function in planning_problem.cpp; its dense metric (a DenseFamily and a
// kDenseFamilies row here, the value in solver/dense_check.cpp); then
// VERTEBRA_UPDATE_DOCS=1 ctest -R Generated rewrites the docs tables.
#pragma once

#include <array>
#include <string>

#include "vertebra/problem/problem_config.h"

namespace vertebra {

enum class ConstraintFamily : int {
  kDynamics = 0,
  kRangeOfMotion,
  kTerrainStance,
  kTerrainSwing,
  kTerrainSlope,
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
  kLegSwingTorque,
  kCount
};
constexpr int kNumConstraintFamilies = static_cast<int>(ConstraintFamily::kCount);

// Dense-check metrics (solver/dense_check.h): the value of a family, in
// natural units, at one dense sample.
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
  kLegSwingTorque,
  kCount
};
constexpr int kNumDenseFamilies = static_cast<int>(DenseFamily::kCount);

// Groups of PlanningProblem::Assemble, in assembly order (the order of the
// residual blocks, which the plan depends on bit for bit).
enum class FamilyGroup : int { kDynamics = 0, kKinematics, kContact, kBounds, kJointLimits, kCount };
const char* FamilyGroupName(FamilyGroup group);  // e.g. "contact"

// When the outer loop updates a family's multipliers (solver.cpp). After each
// inner solve a family whose worst violation v did not fall below 1/4 of the
// previous one (and is above the tolerance) gets rho x 10 (up to 1e6); then
//   kAlways:     lambda <- lambda + rho c in every outer iteration;
//   kOnProgress: only when v fell (or is within tolerance), rho raised otherwise
//                (the bound-constrained Lagrangian rule, Nocedal & Wright 2006,
//                Framework 17.4), so an inner solve cut off at its iteration limit
//                far from the subproblem's optimum does not inflate lambda.
// kOnProgress is set where it was measured to help (leg_joint_torque: the
// headline bound 4 m / 3 s succeeds in 13 / 323 outer / inner iterations instead
// of ending infeasible at 40 / 1200; config/problems/README.md "Outer loop").
enum class MultiplierUpdate : int { kAlways = 0, kOnProgress };

struct FamilyInfo {
  ConstraintFamily family;
  const char* name;     // e.g. "range_of_motion"
  const char* unit;     // natural unit, e.g. "m"; "rad | m": revolute | prismatic joints
  FamilyGroup group;
  bool on_by_default;   // false: only when the problem file turns it on
  const char* violation;  // what NaturalViolation measures
  std::array<DenseFamily, 2> dense;  // its dense metrics (DenseFamily::kCount: none)
  MultiplierUpdate multipliers = MultiplierUpdate::kAlways;
};

struct DenseFamilyInfo {
  DenseFamily family;
  const char* name;     // e.g. "dynamics_linear"
  const char* unit;
  const char* value;    // the value at one sample (>= 0, 0 = satisfied)
  double (*tolerance)(const ProblemConfig& config);  // its dense tolerance
};

using DF = DenseFamily;
inline constexpr DenseFamily kNoDense = DenseFamily::kCount;

inline constexpr FamilyInfo kFamilies[] = {
    {ConstraintFamily::kDynamics, "dynamics", "m/s^2 | rad/s^2", FamilyGroup::kDynamics, true,
     "base-acceleration error (A_G base columns)^-1 g_d (Eq. 4-8), max over its 6 components",
     {DF::kDynamicsLinear, DF::kDynamicsAngular}},
    {ConstraintFamily::kRangeOfMotion, "range_of_motion", "m", FamilyGroup::kKinematics, true,
     "excess of the foot over its range-of-motion box in its segment frame", {DF::kRangeOfMotion, kNoDense}},
    {ConstraintFamily::kTerrainStance, "terrain_stance", "m", FamilyGroup::kContact, true,
     "|p_z - h(p_x, p_y)| of a stance foot", {DF::kTerrainStance, DF::kStanceSlip}},
    {ConstraintFamily::kTerrainSwing, "terrain_swing", "m", FamilyGroup::kContact, true,
     "max(0, h + clearance - p_z) of a swing foot", {DF::kTerrainSwing, kNoDense}},
    {ConstraintFamily::kTerrainSlope, "terrain_slope", "rad", FamilyGroup::kContact, true,
     "max(0, atan |grad h| - max_stance_slope) under a stance foot", {DF::kTerrainSlope, kNoDense}},
    {ConstraintFamily::kUnilateralForce, "unilateral_force", "N", FamilyGroup::kContact, true,
     "max(0, -f.n)", {DF::kUnilateralForce, kNoDense}},
    {ConstraintFamily::kFriction, "friction", "N", FamilyGroup::kContact, true,
     "max(0, |f_t| - mu f.n) per pyramid face", {DF::kFriction, kNoDense}},
    {ConstraintFamily::kMaxNormalForce, "max_normal_force", "N", FamilyGroup::kContact, true,
     "max(0, f.n - f_max)", {DF::kMaxNormalForce, kNoDense}},
    {ConstraintFamily::kTorsoPosition, "torso_position", "rad | m", FamilyGroup::kBounds, true,
     "excess of a torso joint position over its limits", {DF::kTorsoPosition, kNoDense}},
    {ConstraintFamily::kTorsoVelocity, "torso_velocity", "rad/s | m/s", FamilyGroup::kBounds, true,
     "excess of a torso joint velocity over its limit", {DF::kTorsoVelocity, kNoDense}},
    {ConstraintFamily::kTorsoAcceleration, "torso_acceleration", "rad/s^2 | m/s^2", FamilyGroup::kBounds, true,
     "excess of a torso joint acceleration over its limit (when the robot gives one)",
     {DF::kTorsoAcceleration, kNoDense}},
    {ConstraintFamily::kBaseHeight, "base_height", "m", FamilyGroup::kBounds, true,
     "excess of z - h outside [h_min, h_max]", {DF::kBaseHeight, kNoDense}},
    {ConstraintFamily::kBaseAttitude, "base_attitude", "rad", FamilyGroup::kBounds, true,
     "excess of |roll|, |pitch| over the bounds", {DF::kBaseAttitude, kNoDense}},
    {ConstraintFamily::kFootSeparation, "foot_separation", "m", FamilyGroup::kBounds, true,
     "max(0, d_min - u . (p_front - p_hind)) per side", {DF::kFootSeparation, kNoDense}},
    {ConstraintFamily::kLegJointPosition, "leg_joint_position", "rad | m", FamilyGroup::kJointLimits, true,
     "excess of the leg IK joint positions over their limits and of the planar reach over its bounds",
     {DF::kLegJointPosition, kNoDense}},
    {ConstraintFamily::kLegJointVelocity, "leg_joint_velocity", "rad/s", FamilyGroup::kJointLimits, true,
     "max(0, |qd_i| - limit), qd = J^-1 v_SF_S", {DF::kLegJointVelocity, kNoDense}},
    {ConstraintFamily::kLegJointTorque, "leg_joint_torque", "N m", FamilyGroup::kJointLimits, true,
     "max(0, |tau_i| - limit), tau = -J^T f_S (massless legs, stance)", {DF::kLegJointTorque, kNoDense},
     MultiplierUpdate::kOnProgress},
    {ConstraintFamily::kTorsoJointTorque, "torso_joint_torque", "N m | N", FamilyGroup::kJointLimits, true,
     "max(0, |tau_j| - limit), Newton-Euler over the torso segments", {DF::kTorsoJointTorque, kNoDense}},
    {ConstraintFamily::kLegSwingTorque, "leg_swing_torque", "N m", FamilyGroup::kJointLimits, false,
     "max(0, |tau_i| - limit), Newton-Euler over the swing leg's links (their inertia, no contact force)",
     {DF::kLegSwingTorque, kNoDense}},
};

inline constexpr DenseFamilyInfo kDenseFamilies[] = {
    {DF::kDynamicsLinear, "dynamics_linear", "m/s^2", "|e_lin|, e = (A_G base columns)^-1 g_d",
     [](const ProblemConfig& c) { return c.dense_tol_dynamics_linear; }},
    {DF::kDynamicsAngular, "dynamics_angular", "rad/s^2", "|e_ang|",
     [](const ProblemConfig& c) { return c.dense_tol_dynamics_angular; }},
    {DF::kRangeOfMotion, "range_of_motion", "m", "box excess of the foot in its segment frame",
     [](const ProblemConfig& c) { return c.dense_tol_position; }},
    {DF::kTerrainStance, "terrain_stance", "m", "|p_z - h(p_x, p_y)| of a stance foot",
     [](const ProblemConfig& c) { return c.dense_tol_position; }},
    {DF::kTerrainSwing, "terrain_swing", "m", "max(0, h + clearance - p_z) of a swing foot",
     [](const ProblemConfig& c) { return c.dense_tol_position; }},
    {DF::kTerrainSlope, "terrain_slope", "rad", "max(0, atan |grad h| - max_stance_slope)",
     [](const ProblemConfig& c) { return c.dense_tol_angle; }},
    {DF::kStanceSlip, "stance_slip", "m", "|p(t) - p(touch-down)| of a stance foot",
     [](const ProblemConfig& c) { return c.dense_tol_position; }},
    {DF::kUnilateralForce, "unilateral_force", "N", "max(0, -f.n)",
     [](const ProblemConfig& c) { return c.dense_tol_force; }},
    {DF::kFriction, "friction", "N", "max(0, |f_t| - mu f.n), the true cone",
     [](const ProblemConfig& c) { return c.dense_tol_force; }},
    {DF::kMaxNormalForce, "max_normal_force", "N", "max(0, f.n - f_max)",
     [](const ProblemConfig& c) { return c.dense_tol_force; }},
    {DF::kTorsoPosition, "torso_position", "rad | m", "excess over the joint limit",
     [](const ProblemConfig& c) { return c.dense_tol_angle; }},
    {DF::kTorsoVelocity, "torso_velocity", "rad/s | m/s", "excess over the joint limit",
     [](const ProblemConfig& c) { return c.dense_tol_torso_velocity; }},
    {DF::kTorsoAcceleration, "torso_acceleration", "rad/s^2 | m/s^2", "excess over the joint limit",
     [](const ProblemConfig& c) { return c.dense_tol_torso_acceleration; }},
    {DF::kBaseHeight, "base_height", "m", "excess of z - h outside [h_min, h_max]",
     [](const ProblemConfig& c) { return c.dense_tol_position; }},
    {DF::kBaseAttitude, "base_attitude", "rad", "excess of |roll|, |pitch| over the bounds",
     [](const ProblemConfig& c) { return c.dense_tol_angle; }},
    {DF::kFootSeparation, "foot_separation", "m", "max(0, d_min - u . (p_front - p_hind))",
     [](const ProblemConfig& c) { return c.dense_tol_position; }},
    {DF::kLegJointPosition, "leg_joint_position", "rad | m",
     "excess of the IK joint positions over their limits, and of the planar reach over its bounds",
     [](const ProblemConfig& c) { return c.joint_limits.dense_tol_position; }},
    {DF::kLegJointVelocity, "leg_joint_velocity", "rad/s", "max(0, |qd_i| - limit), qd = J^-1 v_SF_S",
     [](const ProblemConfig& c) { return c.joint_limits.dense_tol_velocity; }},
    {DF::kLegJointTorque, "leg_joint_torque", "N m", "max(0, |tau_i| - limit), tau = -J^T f_S",
     [](const ProblemConfig& c) { return c.joint_limits.dense_tol_torque; }},
    {DF::kTorsoJointTorque, "torso_joint_torque", "N m | N", "max(0, |tau_j| - limit), Newton-Euler",
     [](const ProblemConfig& c) { return c.joint_limits.dense_tol_torque; }},
    {DF::kLegSwingTorque, "leg_swing_torque", "N m", "max(0, |tau_i| - limit), swing-leg Newton-Euler",
     [](const ProblemConfig& c) { return c.joint_limits.dense_tol_torque; }},
};

namespace families_detail {
template <typename Table, typename Enum>
constexpr bool CoversInOrder(const Table& table, int count) {
  if (static_cast<int>(std::size(table)) != count) return false;
  for (int i = 0; i < count; ++i)
    if (static_cast<int>(table[i].family) != i) return false;
  return true;
}
}  // namespace families_detail
static_assert(families_detail::CoversInOrder<decltype(kFamilies), ConstraintFamily>(kFamilies, kNumConstraintFamilies),
              "kFamilies must have one row per ConstraintFamily, in enum order");
static_assert(families_detail::CoversInOrder<decltype(kDenseFamilies), DenseFamily>(kDenseFamilies, kNumDenseFamilies),
              "kDenseFamilies must have one row per DenseFamily, in enum order");

constexpr const FamilyInfo& Family(ConstraintFamily f) { return kFamilies[static_cast<int>(f)]; }
constexpr const DenseFamilyInfo& Dense(DenseFamily f) { return kDenseFamilies[static_cast<int>(f)]; }
constexpr const char* FamilyName(ConstraintFamily f) { return Family(f).name; }
constexpr const char* FamilyUnit(ConstraintFamily f) { return Family(f).unit; }
constexpr const char* DenseFamilyName(DenseFamily f) { return Dense(f).name; }
constexpr const char* DenseFamilyUnit(DenseFamily f) { return Dense(f).unit; }

// The Markdown table of both registries for include/vertebra/io/schemas.md.
std::string FamiliesMarkdownTable();

}  // namespace vertebra
