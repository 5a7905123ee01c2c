#include "vertebra/problem/base_bounds_constraint.h"

namespace vertebra {

BaseHeightConstraint::BaseHeightConstraint(const Terrain& terrain, double h_min, double h_max, Trajectory* traj,
                                           double t)
    : Constraint(ConstraintFamily::kBaseHeight, t, kScale), terrain_(terrain), h_min_(h_min), h_max_(h_max) {
  pos_ = NodeSample::Make(traj->base_position(), t, &params_);
  Finalize({RowType::kInequality, RowType::kInequality});
}

bool BaseHeightConstraint::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  Vec3 r;
  pos_.Eval(p, r.data(), nullptr, nullptr);
  const HeightDerivatives h = terrain_.CalcHeightDerivatives(r.x(), r.y());
  const double dz = r.z() - h.h;
  residuals[0] = (h_min_ - dz) / kScale;
  residuals[1] = (dz - h_max_) / kScale;
  if (jacobians) {
    ZeroJacobians(2, parameter_block_sizes(), jacobians);
    const double s = 1.0 / kScale;
    const double J[6] = {s * h.grad.x(), s * h.grad.y(), -s, -s * h.grad.x(), -s * h.grad.y(), s};
    AddNodeJacobian(pos_, 2, J, nullptr, nullptr, jacobians);
  }
  return true;
}

BaseAttitudeConstraint::BaseAttitudeConstraint(double roll_max, double pitch_max, Trajectory* traj, double t)
    : Constraint(ConstraintFamily::kBaseAttitude, t, kScale), roll_max_(roll_max), pitch_max_(pitch_max) {
  eul_ = NodeSample::Make(traj->base_euler(), t, &params_);
  Finalize(std::vector<RowType>(4, RowType::kInequality));
}

bool BaseAttitudeConstraint::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  Vec3 th;
  eul_.Eval(p, th.data(), nullptr, nullptr);
  const double s = 1.0 / kScale;
  residuals[0] = s * (th.x() - roll_max_);
  residuals[1] = s * (-th.x() - roll_max_);
  residuals[2] = s * (th.y() - pitch_max_);
  residuals[3] = s * (-th.y() - pitch_max_);
  if (jacobians) {
    ZeroJacobians(4, parameter_block_sizes(), jacobians);
    const double J[12] = {s, 0, 0, -s, 0, 0, 0, s, 0, 0, -s, 0};
    AddNodeJacobian(eul_, 4, J, nullptr, nullptr, jacobians);
  }
  return true;
}

}  // namespace vertebra
