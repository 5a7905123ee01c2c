#include "vertebra/problem/costs.h"

#include "vertebra/model/dynamics_residual.h"

namespace vertebra {

bool ForceRateCost::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  for (int i = 0; i < 3; ++i) residuals[i] = k_ * (p[1][i] - p[0][i]);
  for (int j = 0; j < 2; ++j)
    if (jacobians && jacobians[j]) {
      std::fill(jacobians[j], jacobians[j] + 9, 0.0);
      for (int i = 0; i < 3; ++i) jacobians[j][i * 3 + i] = j == 0 ? -k_ : k_;
    }
  return true;
}

BaseAccelerationCost::BaseAccelerationCost(double weight, double nominal_height, Trajectory* traj, double t)
    : k_lin_(weight / kGravity), k_ang_(weight * nominal_height / kGravity) {
  pos_ = NodeSample::Make(traj->base_position(), t, &params_);
  eul_ = NodeSample::Make(traj->base_euler(), t, &params_);
  set_num_residuals(6);
  for (int s : params_.sizes()) mutable_parameter_block_sizes()->push_back(s);
}

bool BaseAccelerationCost::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  Vec3 rdd, thdd;
  pos_.Eval(p, nullptr, nullptr, rdd.data());
  eul_.Eval(p, nullptr, nullptr, thdd.data());
  for (int i = 0; i < 3; ++i) {
    residuals[i] = k_lin_ * rdd[i];
    residuals[3 + i] = k_ang_ * thdd[i];
  }
  if (jacobians) {
    ZeroJacobians(6, parameter_block_sizes(), jacobians);
    Eigen::Matrix<double, 6, 3, Eigen::RowMajor> Jr = Eigen::Matrix<double, 6, 3, Eigen::RowMajor>::Zero(), Jt = Jr;
    Jr.topRows<3>() = k_lin_ * Mat3::Identity();
    Jt.bottomRows<3>() = k_ang_ * Mat3::Identity();
    AddNodeJacobian(pos_, 6, nullptr, nullptr, Jr.data(), jacobians);
    AddNodeJacobian(eul_, 6, nullptr, nullptr, Jt.data(), jacobians);
  }
  return true;
}

ReferenceTrackingCost::ReferenceTrackingCost(double position_weight, double orientation_weight, const Vec3& r_ref,
                                             const std::optional<Vec3>& theta_ref, Trajectory* traj, double t)
    : w_p_(position_weight), w_th_(orientation_weight), r_ref_(r_ref), theta_ref_(theta_ref) {
  pos_ = NodeSample::Make(traj->base_position(), t, &params_);
  eul_ = NodeSample::Make(traj->base_euler(), t, &params_);
  set_num_residuals(6);
  for (int s : params_.sizes()) mutable_parameter_block_sizes()->push_back(s);
}

bool ReferenceTrackingCost::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  Vec3 r, th;
  pos_.Eval(p, r.data(), nullptr, nullptr);
  eul_.Eval(p, th.data(), nullptr, nullptr);
  const double wth = theta_ref_ ? w_th_ : 0.0;
  for (int i = 0; i < 3; ++i) {
    residuals[i] = w_p_ * (r[i] - r_ref_[i]);
    residuals[3 + i] = theta_ref_ ? wth * (th[i] - (*theta_ref_)[i]) : 0.0;
  }
  if (jacobians) {
    ZeroJacobians(6, parameter_block_sizes(), jacobians);
    Eigen::Matrix<double, 6, 3, Eigen::RowMajor> Jr = Eigen::Matrix<double, 6, 3, Eigen::RowMajor>::Zero(), Jt = Jr;
    Jr.topRows<3>() = w_p_ * Mat3::Identity();
    Jt.bottomRows<3>() = wth * Mat3::Identity();
    AddNodeJacobian(pos_, 6, Jr.data(), nullptr, nullptr, jacobians);
    AddNodeJacobian(eul_, 6, Jt.data(), nullptr, nullptr, jacobians);
  }
  return true;
}

}  // namespace vertebra

namespace vertebra {

AccelerationJumpCost::AccelerationJumpCost(double weight, double scale, NodeSpline* spline, int node)
    : k_(weight * scale) {
  const double t = spline->node_time(node);
  right_ = NodeSample::Make(*spline, t, &params_);
  left_ = NodeSample::Make(*spline, t - 1e-9, &params_);
  set_num_residuals(spline->dim());
  for (int s : params_.sizes()) mutable_parameter_block_sizes()->push_back(s);
}

bool AccelerationJumpCost::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  const int d = right_.dim;
  double a[16], b[16];
  right_.Eval(p, nullptr, nullptr, a);
  left_.Eval(p, nullptr, nullptr, b);
  for (int i = 0; i < d; ++i) residuals[i] = k_ * (a[i] - b[i]);
  if (jacobians) {
    ZeroJacobians(d, parameter_block_sizes(), jacobians);
    double J[256] = {0.0}, Jm[256] = {0.0};
    for (int i = 0; i < d; ++i) {
      J[i * d + i] = k_;
      Jm[i * d + i] = -k_;
    }
    AddNodeJacobian(right_, d, nullptr, nullptr, J, jacobians);
    AddNodeJacobian(left_, d, nullptr, nullptr, Jm, jacobians);
  }
  return true;
}

}  // namespace vertebra

namespace vertebra {

SwingFootAccelerationCost::SwingFootAccelerationCost(double weight, Trajectory* traj, int foot, double t)
    : k_(weight / kGravity) {
  foot_ = PhaseSample::Make(traj->foot(foot), t, &params_);
  set_num_residuals(3);
  for (int s : params_.sizes()) mutable_parameter_block_sizes()->push_back(s);
}

bool SwingFootAccelerationCost::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  Vec3 a;
  foot_.Eval(p, nullptr, nullptr, &a);
  for (int i = 0; i < 3; ++i) residuals[i] = k_ * a[i];
  if (jacobians) {
    ZeroJacobians(3, parameter_block_sizes(), jacobians);
    const double J[9] = {k_, 0, 0, 0, k_, 0, 0, 0, k_};
    AddPhaseJacobian(foot_, 3, nullptr, nullptr, J, jacobians);
  }
  return true;
}

}  // namespace vertebra
