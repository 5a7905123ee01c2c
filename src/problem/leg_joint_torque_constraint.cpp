#include "vertebra/problem/leg_joint_torque_constraint.h"

#include <cmath>

namespace vertebra {

std::unique_ptr<LegJointTorqueConstraint> LegJointTorqueConstraint::Make(const RobotModel& model,
                                                                         std::shared_ptr<const LegJointModel> leg,
                                                                         Trajectory* traj, double t, Side side) {
  std::vector<LimitRow> rows = SymmetricLimitRows(leg->effort, leg->n);
  if (rows.empty()) return nullptr;
  return std::unique_ptr<LegJointTorqueConstraint>(
      new LegJointTorqueConstraint(model, std::move(leg), std::move(rows), traj, t, side));
}

LegJointTorqueConstraint::LegJointTorqueConstraint(const RobotModel& model, std::shared_ptr<const LegJointModel> leg,
                                                   std::vector<LimitRow> rows, Trajectory* traj, double t, Side side)
    : Constraint(ConstraintFamily::kLegJointTorque, t, JointTorqueScale(model)),
      leg_(std::move(leg)),
      rows_(std::move(rows)),
      kin_(model, leg_->foot, traj, t, &params_, FootInSegment::kForce, side) {
  Finalize(std::vector<RowType>(rows_.size(), RowType::kInequality));
}

bool LegJointTorqueConstraint::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  kin_.Evaluate(p, jacobians != nullptr);
  leg_->Solve(kin_.r_SF_S(), &state_);
  const Vec3& f = kin_.f_S();
  const Vec3 tau = -(state_.J.transpose() * f);
  const double s = 1.0 / scale();
  const int nr = static_cast<int>(rows_.size());
  for (int k = 0; k < nr; ++k) residuals[k] = s * (rows_[k].sign * tau[rows_[k].index] + rows_[k].offset);
  if (jacobians == nullptr) return true;
  ZeroJacobians(nr, parameter_block_sizes(), jacobians);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxLegJoints, kMaxLegJoints> N;
  CalcJacobianForceMatrix(state_.frames, state_.J, f, &N);
  const Mat3 dtau_dr = -Mat3(N) * state_.dq_dr;
  const Mat3 dtau_df = -Mat3(state_.J.transpose());
  double Dr[FootInSegment::kMaxRows * 3], Df[FootInSegment::kMaxRows * 3];
  for (int k = 0; k < nr; ++k)
    for (int c = 0; c < 3; ++c) {
      Dr[3 * k + c] = s * rows_[k].sign * dtau_dr(rows_[k].index, c);
      Df[3 * k + c] = s * rows_[k].sign * dtau_df(rows_[k].index, c);
    }
  kin_.AddJacobian(nr, Dr, nullptr, Df, jacobians);
  return true;
}

bool LegJointTorqueConstraint::InsideWorkspace(double const* const* p) const {
  kin_.Evaluate(p, false);
  leg_->Solve(kin_.r_SF_S(), &state_);
  return state_.exact;
}

}  // namespace vertebra
