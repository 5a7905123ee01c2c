#include "vertebra/problem/foot_separation_constraint.h"

#include <cmath>

namespace vertebra {

FootSeparationConstraint::FootSeparationConstraint(const Eigen::Vector2d& forward_B, double d_min, int front,
                                                   int hind, Trajectory* traj, double t)
    : Constraint(ConstraintFamily::kFootSeparation, t, kScale), forward_(forward_B), d_min_(d_min) {
  eul_ = NodeSample::Make(traj->base_euler(), t, &params_);
  front_ = PhaseSample::Make(traj->foot(front), t, &params_);
  hind_ = PhaseSample::Make(traj->foot(hind), t, &params_);
  Finalize({RowType::kInequality});
}

bool FootSeparationConstraint::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  Vec3 th, pf, ph;
  eul_.Eval(p, th.data(), nullptr, nullptr);
  front_.Eval(p, &pf, nullptr, nullptr);
  hind_.Eval(p, &ph, nullptr, nullptr);
  const double c = std::cos(th.z()), s = std::sin(th.z());
  const Eigen::Vector2d u(c * forward_.x() - s * forward_.y(), s * forward_.x() + c * forward_.y());
  const Eigen::Vector2d du(-s * forward_.x() - c * forward_.y(), c * forward_.x() - s * forward_.y());
  const Eigen::Vector2d d = (pf - ph).head<2>();
  residuals[0] = (d_min_ - u.dot(d)) / kScale;
  if (jacobians) {
    ZeroJacobians(1, parameter_block_sizes(), jacobians);
    const double k = 1.0 / kScale;
    const double J_th[3] = {0.0, 0.0, -k * du.dot(d)};
    const double J_f[3] = {-k * u.x(), -k * u.y(), 0.0};
    const double J_h[3] = {k * u.x(), k * u.y(), 0.0};
    AddNodeJacobian(eul_, 1, J_th, nullptr, nullptr, jacobians);
    AddPhaseJacobian(front_, 1, J_f, nullptr, nullptr, jacobians);
    AddPhaseJacobian(hind_, 1, J_h, nullptr, nullptr, jacobians);
  }
  return true;
}

}  // namespace vertebra
