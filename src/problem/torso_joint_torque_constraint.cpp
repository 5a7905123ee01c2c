#include "vertebra/problem/torso_joint_torque_constraint.h"

#include <cmath>

#include "vertebra/common/euler.h"
#include "vertebra/model/tree_kinematics.h"

namespace vertebra {

std::unique_ptr<TorsoJointTorqueConstraint> TorsoJointTorqueConstraint::Make(const RobotModel& model,
                                                                             const JointLimitConfig& cfg,
                                                                             Trajectory* traj, double t, Side side) {
  if (traj->torso() == nullptr) return nullptr;
  std::vector<int> joints;
  std::vector<double> effort;
  for (int j = 0; j < model.num_torso_joints(); ++j) {
    const double e = model.joint(j).limits.effort * cfg.effort_scale;
    if (!std::isfinite(e)) continue;
    joints.push_back(j);
    effort.push_back(e);
  }
  if (joints.empty()) return nullptr;
  return std::unique_ptr<TorsoJointTorqueConstraint>(
      new TorsoJointTorqueConstraint(model, std::move(joints), std::move(effort), traj, t, side));
}

TorsoJointTorqueConstraint::TorsoJointTorqueConstraint(const RobotModel& model, std::vector<int> joints,
                                                       std::vector<double> effort, Trajectory* traj, double t,
                                                       Side side)
    : Constraint(ConstraintFamily::kTorsoJointTorque, t, JointTorqueScale(model)),
      tree_(model.trbd_tree()),
      joint_(std::move(joints)),
      effort_(std::move(effort)),
      data_(model.trbd_tree()),
      der_(model.trbd_tree().num_joints()) {
  const int nt = tree_.num_joints();
  pos_ = NodeSample::Make(traj->base_position(), t, &params_, side);
  eul_ = NodeSample::Make(traj->base_euler(), t, &params_, side);
  torso_ = NodeSample::Make(*traj->torso(), t, &params_, side);
  for (int i = 0; i < kNumFeet; ++i) {
    if (!traj->phases(i).InContact(traj->phases(i).PhaseAt(t, side))) continue;
    foot_[num_contacts_] = PhaseSample::Make(traj->foot(i), t, &params_, side);
    force_[num_contacts_] = PhaseSample::Make(traj->force(i), t, &params_, side);
    segment_[num_contacts_] = model.leg(i).segment;
    ++num_contacts_;
  }
  q_.setZero(nt);
  qd_.setZero(nt);
  qdd_.setZero(nt);
  tau_.setZero(nt);
  W_.assign(tree_.num_bodies(), Vec6::Zero());
  const int rows = 2 * static_cast<int>(joint_.size());
  for (RowMajorMatrix* m : {&w3a_, &w3b_, &w3c_, &dp_, &df_}) m->setZero(rows, 3);
  for (RowMajorMatrix* m : {&wqa_, &wqb_, &wqc_}) m->setZero(rows, nt);
  Finalize(std::vector<RowType>(rows, RowType::kInequality));
}

bool TorsoJointTorqueConstraint::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  const bool jac = jacobians != nullptr;
  pos_.Eval(p, in_.r.data(), in_.r_d.data(), in_.r_dd.data());
  eul_.Eval(p, in_.theta.data(), in_.theta_d.data(), in_.theta_dd.data());
  torso_.Eval(p, q_.data(), qd_.data(), qdd_.data());
  std::array<Vec3, kMaxFeet> pf, f;
  for (int k = 0; k < num_contacts_; ++k) {
    foot_[k].Eval(p, &pf[k], nullptr, nullptr);
    force_[k].Eval(p, &f[k], nullptr, nullptr);
  }
  CalcTreePositions(tree_, q_, &data_);
  const BaseMotion bm = CalcBaseMotion(in_, jac);
  CalcBaseWrench(tree_, &data_, bm.V, bm.A, qd_, qdd_, nullptr);
  const EulerZyxTerms et(in_.theta, jac);
  const Mat3& R = et.R;
  std::fill(W_.begin(), W_.end(), Vec6::Zero());
  std::array<Vec3, kMaxFeet> y, fB;
  for (int k = 0; k < num_contacts_; ++k) {
    y[k] = R.transpose() * (pf[k] - in_.r);
    fB[k] = R.transpose() * f[k];
    W_[segment_[k]].head<3>() += y[k].cross(fB[k]);
    W_[segment_[k]].tail<3>() += fB[k];
  }
  CalcJointTorques(tree_, data_, bm.V, &W_, tau_, jac ? &der_ : nullptr);
  const double s = 1.0 / scale();
  const int np = static_cast<int>(joint_.size());
  for (int r = 0; r < np; ++r) {
    residuals[2 * r] = s * (tau_[joint_[r]] - effort_[r]);
    residuals[2 * r + 1] = s * (-tau_[joint_[r]] - effort_[r]);
  }
  if (!jac) return true;
  const int rows = 2 * np;
  ZeroJacobians(rows, parameter_block_sizes(), jacobians);
  // Row (r, sign) = sign * s * d tau_j.
  auto row_of = [&](int row) { return std::pair<int, double>(joint_[row / 2], (row % 2 == 0 ? s : -s)); };
  // Base rates and accelerations, Euler angles/rates/accelerations, torso: through V_B, A0, q.
  for (int row = 0; row < rows; ++row) {
    const auto [j, w] = row_of(row);
    const auto dV = der_.d_V.row(j), dA = der_.d_A.row(j);
    w3a_.row(row) = w * (dV * bm.dV_theta + dA * bm.dA_theta);
    w3b_.row(row) = w * (dV * bm.dV_theta_d + dA * bm.dA_theta_d);
    w3c_.row(row) = w * (dA * bm.dA_theta_dd);
    wqa_.row(row) = w * der_.d_q.row(j);
    wqb_.row(row) = w * der_.d_qd.row(j);
    wqc_.row(row) = w * der_.d_qdd.row(j);
  }
  // Contact wrenches: d tau_j / d W_s = -S_j^T for s carried by joint j.
  for (int k = 0; k < num_contacts_; ++k) {
    Eigen::Matrix<double, 6, 3> dW_dth;
    for (int c = 0; c < 3; ++c) {
      const Vec3 dy = et.dR[c].transpose() * (pf[k] - in_.r);
      const Vec3 dfB = et.dR[c].transpose() * f[k];
      dW_dth.col(c) << dy.cross(fB[k]) + y[k].cross(dfB), dfB;
    }
    for (int row = 0; row < rows; ++row) {
      const auto [j, w] = row_of(row);
      const int cj = tree_.body_of_joint(j);
      if (!tree_.IsAncestorOrSelf(cj, segment_[k])) continue;
      w3a_.row(row) -= w * data_.S[cj].transpose() * dW_dth;
    }
  }
  AddNodeJacobian(eul_, rows, w3a_.data(), w3b_.data(), w3c_.data(), jacobians);
  AddNodeJacobian(torso_, rows, wqa_.data(), wqb_.data(), wqc_.data(), jacobians);
  // Base position: rate and acceleration through V_B/A0, position through the contact wrenches.
  for (int row = 0; row < rows; ++row) {
    const auto [j, w] = row_of(row);
    const auto dV = der_.d_V.row(j), dA = der_.d_A.row(j);
    w3a_.row(row).setZero();
    w3b_.row(row) = w * (dV * bm.dV_r_d + dA * bm.dA_r_d);
    w3c_.row(row) = w * (dA * bm.dA_r_dd);
  }
  const Mat3 Rt = R.transpose();
  double* Dp = dp_.data();
  double* Df = df_.data();
  for (int k = 0; k < num_contacts_; ++k) {
    Eigen::Matrix<double, 6, 3> dW_dp, dW_df;
    dW_dp << -Skew(fB[k]) * Rt, Mat3::Zero();
    dW_df << Skew(y[k]) * Rt, Rt;
    for (int row = 0; row < rows; ++row) {
      const auto [j, w] = row_of(row);
      const int cj = tree_.body_of_joint(j);
      Eigen::RowVector3d gp = Eigen::RowVector3d::Zero(), gf = Eigen::RowVector3d::Zero();
      if (tree_.IsAncestorOrSelf(cj, segment_[k])) {
        gp = -w * data_.S[cj].transpose() * dW_dp;
        gf = -w * data_.S[cj].transpose() * dW_df;
      }
      w3a_.row(row) -= gp;  // dW/dr = -dW/dp
      for (int c = 0; c < 3; ++c) {
        Dp[3 * row + c] = gp[c];
        Df[3 * row + c] = gf[c];
      }
    }
    AddPhaseJacobian(foot_[k], rows, Dp, nullptr, nullptr, jacobians);
    AddPhaseJacobian(force_[k], rows, Df, nullptr, nullptr, jacobians);
  }
  AddNodeJacobian(pos_, rows, w3a_.data(), w3b_.data(), w3c_.data(), jacobians);
  return true;
}

}  // namespace vertebra
