#include "vertebra/problem/foot_in_segment.h"

#include <cassert>

#include "vertebra/common/euler.h"
#include "vertebra/model/tree_kinematics.h"

namespace vertebra {

using RowMat3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor, FootInSegment::kMaxRows, 3>;
using ConstRowMap = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>;

FootInSegment::FootInSegment(const RobotModel& model, int foot, Trajectory* traj, double t, ParameterList* params,
                             int parts, Side side)
    : tree_(model.trbd_tree()),
      segment_(model.leg(foot).segment),
      parts_(parts | kPosition),
      data_(model.trbd_tree()),
      q_(model.nominal_torso_positions()),
      qd_(Eigen::VectorXd::Zero(model.trbd_tree().num_joints())) {
  pos_ = NodeSample::Make(traj->base_position(), t, params, side);
  eul_ = NodeSample::Make(traj->base_euler(), t, params, side);
  if (traj->torso() != nullptr) torso_ = NodeSample::Make(*traj->torso(), t, params, side);
  foot_ = PhaseSample::Make(traj->foot(foot), t, params, side);
  if (parts & kForce) force_ = PhaseSample::Make(traj->force(foot), t, params, side);
  const int nt = tree_.num_joints();
  P_q_.setZero(3, nt);
  V_q_.setZero(3, nt);
  F_q_.setZero(3, nt);
  work_q_.setZero(kMaxRows, nt);
  work_qd_.setZero(kMaxRows, nt);
  if (!torso_) {
    CalcTreeFrames(tree_, q_, &data_);
    CalcTreeFrameVelocities(tree_, qd_, &data_);
  }
}

void FootInSegment::Evaluate(double const* const* p, bool with_derivatives) const {
  const bool vel = parts_ & kVelocity;
  Vec3 r, rd, theta, thetad, pf, pfd;
  pos_.Eval(p, r.data(), vel ? rd.data() : nullptr, nullptr);
  eul_.Eval(p, theta.data(), vel ? thetad.data() : nullptr, nullptr);
  foot_.Eval(p, &pf, vel ? &pfd : nullptr, nullptr);
  if (torso_) {
    torso_->Eval(p, q_.data(), vel ? qd_.data() : nullptr, nullptr);
    CalcTreeFrames(tree_, q_, &data_);
    if (vel) CalcTreeFrameVelocities(tree_, qd_, &data_);
  }
  const EulerZyxTerms et(theta, with_derivatives);
  const Mat3& R = et.R;
  const Mat3& R_BS = data_.R_BS[segment_];
  const Mat3 Rt = R_BS.transpose() * R.transpose();  // R_SI
  const Vec3 d = pf - r;
  const Vec3 y = R.transpose() * d;
  r_SF_ = R_BS.transpose() * (y - data_.r_BS[segment_]);
  Vec3 omega = Vec3::Zero(), omega_BS = Vec3::Zero(), u = Vec3::Zero(), dd = Vec3::Zero();
  const Vec6& VS = data_.V_rel[segment_];
  if (vel) {
    omega = et.E * thetad;
    omega_BS = VS.head<3>();
    dd = pfd - rd;
    u = R.transpose() * dd - omega.cross(y) - (VS.tail<3>() + omega_BS.cross(y));
    v_SF_ = R_BS.transpose() * u;
  }
  Vec3 f = Vec3::Zero(), fB = Vec3::Zero();
  if (force_) {
    force_->Eval(p, &f, nullptr, nullptr);
    fB = R.transpose() * f;
    f_S_ = R_BS.transpose() * fB;
  }
  if (!with_derivatives) return;

  P_p_ = Rt;
  for (int k = 0; k < 3; ++k) P_th_.col(k) = R_BS.transpose() * (et.dR[k].transpose() * d);
  const int nt = tree_.num_joints();
  for (int j = 0; j < nt; ++j) {
    const int cj = tree_.body_of_joint(j);
    if (!tree_.IsAncestorOrSelf(cj, segment_)) {
      P_q_.col(j).setZero();
      V_q_.col(j).setZero();
      F_q_.col(j).setZero();
      continue;
    }
    const Vec6& S = data_.S[cj];
    P_q_.col(j) = -R_BS.transpose() * (S.head<3>().cross(y) + S.tail<3>());
    if (vel) {
      const Vec6 X = CrossMotionTimes(S, VS - data_.V_rel[cj]);
      V_q_.col(j) = -R_BS.transpose() * (S.head<3>().cross(u) + X.tail<3>() + X.head<3>().cross(y));
    }
    if (force_) F_q_.col(j) = -R_BS.transpose() * S.head<3>().cross(fB);
  }
  if (vel) {
    const Mat3 W = Skew(omega + omega_BS);
    V_pd_ = Rt;
    V_p_ = -R_BS.transpose() * W * R.transpose();
    V_thd_ = R_BS.transpose() * Skew(y) * et.E;
    for (int k = 0; k < 3; ++k) {
      const Vec3 dy = et.dR[k].transpose() * d;
      const Vec3 dw = et.dE[k] * thetad;
      V_th_.col(k) = R_BS.transpose() * (et.dR[k].transpose() * dd - dw.cross(y) - (omega + omega_BS).cross(dy));
    }
  }
  if (force_) {
    F_f_ = Rt;
    for (int k = 0; k < 3; ++k) F_th_.col(k) = R_BS.transpose() * (et.dR[k].transpose() * f);
  }
}

void FootInSegment::AddJacobian(int rows, const double* Dr_, const double* Dv_, const double* Df_,
                                double** jacobians) const {
  if (jacobians == nullptr) return;
  assert(rows <= kMaxRows);
  const bool vel = (parts_ & kVelocity) && Dv_ != nullptr;
  const bool frc = force_.has_value() && Df_ != nullptr;
  RowMat3 Dr(rows, 3), Dv(rows, 3), Df(rows, 3);
  Dr = Dr_ ? RowMat3(ConstRowMap(Dr_, rows, 3)) : RowMat3::Zero(rows, 3);
  if (vel) Dv = ConstRowMap(Dv_, rows, 3);
  if (frc) Df = ConstRowMap(Df_, rows, 3);

  RowMat3 a(rows, 3), b(rows, 3);
  // Foot position (and rate).
  a.noalias() = Dr * P_p_;
  if (vel) {
    a.noalias() += Dv * V_p_;
    b.noalias() = Dv * V_pd_;
  }
  AddPhaseJacobian(foot_, rows, a.data(), vel ? b.data() : nullptr, nullptr, jacobians);
  // Base position: d/dr = -d/dp for position and rate terms.
  a = -a;
  if (vel) b = -b;
  AddNodeJacobian(pos_, rows, a.data(), vel ? b.data() : nullptr, nullptr, jacobians);
  // Euler angles.
  a.noalias() = Dr * P_th_;
  if (vel) {
    a.noalias() += Dv * V_th_;
    b.noalias() = Dv * V_thd_;
  }
  if (frc) a.noalias() += Df * F_th_;
  AddNodeJacobian(eul_, rows, a.data(), vel ? b.data() : nullptr, nullptr, jacobians);
  if (frc) {
    a.noalias() = Df * F_f_;
    AddPhaseJacobian(*force_, rows, a.data(), nullptr, nullptr, jacobians);
  }
  if (torso_) {
    auto wq = work_q_.topRows(rows);
    auto wqd = work_qd_.topRows(rows);
    wq.noalias() = Dr * P_q_;
    if (vel) {
      wq.noalias() += Dv * V_q_;
      wqd.noalias() = Dv * P_q_;
    }
    if (frc) wq.noalias() += Df * F_q_;
    AddNodeJacobian(*torso_, rows, wq.data(), vel ? wqd.data() : nullptr, nullptr, jacobians);
  }
}

}  // namespace vertebra
