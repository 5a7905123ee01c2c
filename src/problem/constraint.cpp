#include "vertebra/problem/constraint.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vertebra {

const char* FamilyName(ConstraintFamily f) {
  switch (f) {
    case ConstraintFamily::kDynamics: return "dynamics";
    case ConstraintFamily::kRangeOfMotion: return "range_of_motion";
    case ConstraintFamily::kTerrainStance: return "terrain_stance";
    case ConstraintFamily::kTerrainSwing: return "terrain_swing";
    case ConstraintFamily::kTerrainSlope: return "terrain_slope";
    case ConstraintFamily::kUnilateralForce: return "unilateral_force";
    case ConstraintFamily::kFriction: return "friction";
    case ConstraintFamily::kMaxNormalForce: return "max_normal_force";
    case ConstraintFamily::kTorsoPosition: return "torso_position";
    case ConstraintFamily::kTorsoVelocity: return "torso_velocity";
    case ConstraintFamily::kTorsoAcceleration: return "torso_acceleration";
    case ConstraintFamily::kBaseHeight: return "base_height";
    case ConstraintFamily::kBaseAttitude: return "base_attitude";
    case ConstraintFamily::kFootSeparation: return "foot_separation";
    case ConstraintFamily::kLegJointPosition: return "leg_joint_position";
    case ConstraintFamily::kLegJointVelocity: return "leg_joint_velocity";
    case ConstraintFamily::kLegJointTorque: return "leg_joint_torque";
    case ConstraintFamily::kTorsoJointTorque: return "torso_joint_torque";
    case ConstraintFamily::kCount: break;
  }
  return "unknown";
}

const char* FamilyUnit(ConstraintFamily f) {
  switch (f) {
    case ConstraintFamily::kDynamics: return "m/s^2 | rad/s^2";
    case ConstraintFamily::kUnilateralForce:
    case ConstraintFamily::kFriction:
    case ConstraintFamily::kMaxNormalForce: return "N";
    case ConstraintFamily::kTorsoPosition: return "rad | m";
    case ConstraintFamily::kTorsoVelocity: return "rad/s | m/s";
    case ConstraintFamily::kTorsoAcceleration: return "rad/s^2 | m/s^2";
    case ConstraintFamily::kLegJointPosition: return "rad | m";
    case ConstraintFamily::kLegJointVelocity: return "rad/s";
    case ConstraintFamily::kLegJointTorque: return "N m";
    case ConstraintFamily::kTorsoJointTorque: return "N m | N";
    case ConstraintFamily::kBaseAttitude:
    case ConstraintFamily::kTerrainSlope: return "rad";
    default: return "m";
  }
}

void Constraint::Finalize(std::vector<RowType> row_types) {
  row_types_ = std::move(row_types);
  set_num_residuals(static_cast<int>(row_types_.size()));
  for (int s : params_.sizes()) mutable_parameter_block_sizes()->push_back(s);
}

double Constraint::Violation(double const* const* parameters) const {
  double c[64];
  const int n = num_residuals();
  if (n > 64 || !Evaluate(parameters, c, nullptr)) return std::numeric_limits<double>::infinity();
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(c[i])) return std::numeric_limits<double>::infinity();
    const double v = row_types_[i] == RowType::kEquality ? std::abs(c[i]) : std::max(0.0, c[i]);
    worst = std::max(worst, v * scale_);
  }
  return worst;
}

}  // namespace vertebra
