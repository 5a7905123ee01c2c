// Constraint residual blocks and their families.
//
// A Constraint is a ceres::CostFunction whose residual vector is the raw
// constraint value c(x), divided by the family's scale so that
// c * scale() is in the family's natural unit (m, rad, N, m/s^2, ...).
// Each row is an equality (c = 0) or an inequality (c <= 0). Constraints are
// wrapped by AugmentedLagrangianResidual before they enter the problem; their
// pure form is what the gradient tests probe.
#pragma once

#include <string>
#include <vector>

#include <ceres/cost_function.h>

#include "vertebra/problem/spline_access.h"

namespace vertebra {

enum class ConstraintFamily : int {
  kDynamics = 0,        // TRBD g_d as base-acceleration error [m/s^2, rad/s^2]
  kRangeOfMotion,       // foot inside its box in the segment frame [m]
  kTerrainStance,       // stance foot on the terrain [m]
  kTerrainSwing,        // swing foot above the terrain [m]
  kTerrainSlope,        // stance foot on ground no steeper than the bound [rad]
  kUnilateralForce,     // normal force >= 0 [N]
  kFriction,            // inside the friction pyramid [N]
  kMaxNormalForce,      // normal force <= max [N]
  kTorsoPosition,       // torso joint position limits [rad or m]
  kTorsoVelocity,       // torso joint velocity limits [rad/s or m/s]
  kTorsoAcceleration,   // torso joint acceleration limits [rad/s^2 or m/s^2]
  kBaseHeight,          // base height above the terrain within bounds [m]
  kBaseAttitude,        // |roll|, |pitch| within bounds [rad]
  kFootSeparation,      // front foot ahead of hind foot on each side [m]
  kLegJointPosition,    // leg joint position limits and reach, through the leg IK [rad | m]
  kLegJointVelocity,    // leg joint velocity limits [rad/s]
  kLegJointTorque,      // leg joint torque limits, massless legs [N m]
  kTorsoJointTorque,    // torso joint torque limits, Newton-Euler over the segments [N m | N]
  kCount
};
constexpr int kNumConstraintFamilies = static_cast<int>(ConstraintFamily::kCount);

const char* FamilyName(ConstraintFamily family);  // e.g. "dynamics"
const char* FamilyUnit(ConstraintFamily family);  // e.g. "m/s^2"

enum class RowType { kEquality, kInequality };  // inequality rows mean c <= 0

class Constraint : public ceres::CostFunction {
 public:
  Constraint(ConstraintFamily family, double time, double scale)
      : family_(family), time_(time), scale_(scale) {}

  ConstraintFamily family() const { return family_; }
  double time() const { return time_; }     // sample time [s] (or a phase's start)
  double scale() const { return scale_; }   // natural units per residual unit
  const std::vector<RowType>& row_types() const { return row_types_; }
  const ParameterList& parameters() const { return params_; }

  // Largest violation of this block, in natural units, at the given
  // parameter values (equalities |c|, inequalities max(0, c)).
  double Violation(double const* const* parameters) const;
  // The same at the current values of its own parameter blocks.
  double CurrentViolation() const { return Violation(params_.blocks().data()); }

 protected:
  // Call once the parameter list is complete: sets Ceres' block sizes.
  void Finalize(std::vector<RowType> row_types);
  ParameterList params_;

 private:
  ConstraintFamily family_;
  double time_;
  double scale_;
  std::vector<RowType> row_types_;
};

}  // namespace vertebra
