#include "vertebra/problem/dynamics_constraint.h"

#include <cmath>
#include <limits>

#include "vertebra/common/euler.h"

namespace vertebra {

using Row63 = Eigen::Matrix<double, 6, 3, Eigen::RowMajor>;

DynamicsConstraint::DynamicsConstraint(const RigidBodyTree& tree, const Mat3& inertia_com_B,
                                       Trajectory* traj, double t, Side side)
    : Constraint(ConstraintFamily::kDynamics, t, kGravity),
      tree_(tree),
      W_ang_(inertia_com_B.inverse()),
      inv_mass_(1.0 / tree.total_mass()),
      data_(tree),
      jac_(tree.num_joints()) {
  const int nt = tree.num_joints();
  pos_ = NodeSample::Make(traj->base_position(), t, &params_, side);
  eul_ = NodeSample::Make(traj->base_euler(), t, &params_, side);
  if (nt > 0) torso_ = NodeSample::Make(*traj->torso(), t, &params_, side);
  for (int i = 0; i < kNumFeet; ++i) {
    if (!traj->phases(i).InContact(traj->phases(i).PhaseAt(t, side))) continue;
    force_[num_contacts_] = PhaseSample::Make(traj->force(i), t, &params_, side);
    foot_[num_contacts_] = PhaseSample::Make(traj->foot(i), t, &params_, side);
    ++num_contacts_;
  }
  q_.setZero(nt);
  q_d_.setZero(nt);
  q_dd_.setZero(nt);
  tmp_q_.resize(6, nt);
  tmp_qd_.resize(6, nt);
  tmp_qdd_.resize(6, nt);
  in_.num_feet = num_contacts_;
  Finalize(std::vector<RowType>(6, RowType::kEquality));
}

Vec6 DynamicsConstraint::Residual(double const* const* p, bool with_jacobians) const {
  pos_.Eval(p, in_.r.data(), in_.r_d.data(), in_.r_dd.data());
  eul_.Eval(p, in_.theta.data(), in_.theta_d.data(), in_.theta_dd.data());
  if (torso_) torso_->Eval(p, q_.data(), q_d_.data(), q_dd_.data());
  in_.q = q_.data();
  in_.q_d = q_d_.data();
  in_.q_dd = q_dd_.data();
  for (int k = 0; k < num_contacts_; ++k) {
    foot_[k].Eval(p, &in_.p[k], nullptr, nullptr);
    force_[k].Eval(p, &in_.f[k], nullptr, nullptr);
  }
  return CalcDynamicsResidual(tree_, in_, &data_, with_jacobians ? &jac_ : nullptr);
}

bool DynamicsConstraint::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  const Vec6 g = Residual(p, jacobians != nullptr);
  const Mat3& R = data_.R_IB;
  const double s = 1.0 / kGravity;
  Mat6 T = Mat6::Zero();
  T.topLeftCorner<3, 3>() = s * W_ang_ * R.transpose();
  T.bottomRightCorner<3, 3>() = s * inv_mass_ * R.transpose();
  Eigen::Map<Vec6> c(residuals);
  c = T * g;
  if (jacobians == nullptr) return true;
  ZeroJacobians(6, parameter_block_sizes(), jacobians);

  // Euler angles: through g_d and through the rotation into B.
  Row63 d_th = T * jac_.d_theta;
  const auto dR = RotationEulerDerivatives(in_.theta);
  for (int k = 0; k < 3; ++k) {
    d_th.block<3, 1>(0, k) += s * W_ang_ * dR[k].transpose() * g.head<3>();
    d_th.block<3, 1>(3, k) += s * inv_mass_ * dR[k].transpose() * g.tail<3>();
  }
  const Row63 d_thd = T * jac_.d_theta_d, d_thdd = T * jac_.d_theta_dd;
  AddNodeJacobian(eul_, 6, d_th.data(), d_thd.data(), d_thdd.data(), jacobians);
  const Row63 d_r = T * jac_.d_r, d_rd = T * jac_.d_r_d, d_rdd = T * jac_.d_r_dd;
  AddNodeJacobian(pos_, 6, d_r.data(), d_rd.data(), d_rdd.data(), jacobians);
  if (torso_) {
    tmp_q_.noalias() = T * jac_.d_q;
    tmp_qd_.noalias() = T * jac_.d_q_d;
    tmp_qdd_.noalias() = T * jac_.d_q_dd;
    AddNodeJacobian(*torso_, 6, tmp_q_.data(), tmp_qd_.data(), tmp_qdd_.data(), jacobians);
  }
  for (int k = 0; k < num_contacts_; ++k) {
    const Row63 d_p = T * jac_.d_p[k], d_f = T * jac_.d_f[k];
    AddPhaseJacobian(foot_[k], 6, d_p.data(), nullptr, nullptr, jacobians);
    AddPhaseJacobian(force_[k], 6, d_f.data(), nullptr, nullptr, jacobians);
  }
  return true;
}

Vec6 DynamicsConstraint::BaseAccelerationErrorAt(double const* const* p) const {
  const Vec6 g = Residual(p, false);
  return BaseAccelerationError(data_, g);
}

double DynamicsConstraint::NaturalViolation(double const* const* p) const {
  const double v = BaseAccelerationErrorAt(p).cwiseAbs().maxCoeff();
  return std::isfinite(v) ? v : std::numeric_limits<double>::infinity();
}

}  // namespace vertebra
