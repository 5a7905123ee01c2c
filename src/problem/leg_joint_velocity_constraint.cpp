#include "vertebra/problem/leg_joint_velocity_constraint.h"

#include <cmath>

namespace vertebra {

std::unique_ptr<LegJointVelocityConstraint> LegJointVelocityConstraint::Make(const RobotModel& model,
                                                                             std::shared_ptr<const LegJointModel> leg,
                                                                             Trajectory* traj, double t) {
  std::vector<LimitRow> rows = SymmetricLimitRows(leg->velocity, leg->n);
  if (rows.empty()) return nullptr;
  return std::unique_ptr<LegJointVelocityConstraint>(
      new LegJointVelocityConstraint(model, std::move(leg), std::move(rows), traj, t));
}

LegJointVelocityConstraint::LegJointVelocityConstraint(const RobotModel& model,
                                                       std::shared_ptr<const LegJointModel> leg,
                                                       std::vector<LimitRow> rows, Trajectory* traj, double t)
    : Constraint(ConstraintFamily::kLegJointVelocity, t, kScale),
      leg_(std::move(leg)),
      rows_(std::move(rows)),
      kin_(model, leg_->foot, traj, t, &params_, FootInSegment::kVelocity) {
  Finalize(std::vector<RowType>(rows_.size(), RowType::kInequality));
}

bool LegJointVelocityConstraint::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  kin_.Evaluate(p, jacobians != nullptr);
  leg_->Solve(kin_.r_SF_S(), &state_);
  const Vec3 qd = state_.J_inv * kin_.v_SF_S();
  const double s = 1.0 / kScale;
  const int nr = static_cast<int>(rows_.size());
  for (int k = 0; k < nr; ++k) residuals[k] = s * (rows_[k].sign * qd[rows_[k].index] + rows_[k].offset);
  if (jacobians == nullptr) return true;
  ZeroJacobians(nr, parameter_block_sizes(), jacobians);
  LegJacobian M;
  CalcJacobianRateMatrix(state_.frames, state_.J, qd, &M);
  const Mat3 Dr_q = -state_.J_inv * Mat3(M) * state_.dq_dr;  // dqd/dr
  double Dr[FootInSegment::kMaxRows * 3], Dv[FootInSegment::kMaxRows * 3];
  for (int k = 0; k < nr; ++k)
    for (int c = 0; c < 3; ++c) {
      Dr[3 * k + c] = s * rows_[k].sign * Dr_q(rows_[k].index, c);
      Dv[3 * k + c] = s * rows_[k].sign * state_.J_inv(rows_[k].index, c);
    }
  kin_.AddJacobian(nr, Dr, Dv, nullptr, jacobians);
  return true;
}

bool LegJointVelocityConstraint::InsideWorkspace(double const* const* p) const {
  kin_.Evaluate(p, false);
  leg_->Solve(kin_.r_SF_S(), &state_);
  return state_.exact;
}

}  // namespace vertebra
