#include "vertebra/problem/leg_joint_position_constraint.h"

#include <cmath>

namespace vertebra {

LegJointPositionConstraint::LegJointPositionConstraint(const RobotModel& model,
                                                       std::shared_ptr<const LegJointModel> leg, Trajectory* traj,
                                                       double t)
    : Constraint(ConstraintFamily::kLegJointPosition, t, kScale),
      leg_(std::move(leg)),
      kin_(model, leg_->foot, traj, t, &params_) {
  for (int i = 0; i < leg_->n; ++i) {
    if (std::isfinite(leg_->upper[i])) rows_.push_back({i, 1.0, -leg_->upper[i]});
    if (std::isfinite(leg_->lower[i])) rows_.push_back({i, -1.0, leg_->lower[i]});
  }
  rows_.push_back({-1, 1.0, -leg_->reach_max});
  rows_.push_back({-1, -1.0, leg_->reach_min});
  Finalize(std::vector<RowType>(rows_.size(), RowType::kInequality));
}

bool LegJointPositionConstraint::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  kin_.Evaluate(p, jacobians != nullptr);
  leg_->Solve(kin_.r_SF_S(), &state_);
  const double s = 1.0 / kScale;
  const int nr = static_cast<int>(rows_.size());
  for (int k = 0; k < nr; ++k) {
    const LimitRow& row = rows_[k];
    const double x = row.index >= 0 ? state_.q[row.index] : state_.reach.value;
    residuals[k] = s * (row.sign * x + row.offset);
  }
  if (jacobians == nullptr) return true;
  ZeroJacobians(nr, parameter_block_sizes(), jacobians);
  double D[FootInSegment::kMaxRows * 3];
  for (int k = 0; k < nr; ++k) {
    const LimitRow& row = rows_[k];
    const Eigen::RowVector3d d = row.index >= 0 ? Eigen::RowVector3d(state_.dq_dr.row(row.index)) : state_.reach.d_r;
    for (int c = 0; c < 3; ++c) D[3 * k + c] = s * row.sign * d[c];
  }
  kin_.AddJacobian(nr, D, nullptr, nullptr, jacobians);
  return true;
}

bool LegJointPositionConstraint::InsideWorkspace(double const* const* p) const {
  kin_.Evaluate(p, false);
  leg_->Solve(kin_.r_SF_S(), &state_);
  return state_.exact;
}

}  // namespace vertebra
