#include "vertebra/problem/range_of_motion_constraint.h"

#include "vertebra/common/euler.h"
#include "vertebra/model/tree_kinematics.h"

namespace vertebra {

using Row63 = Eigen::Matrix<double, 6, 3, Eigen::RowMajor>;

RangeOfMotionConstraint::RangeOfMotionConstraint(const RobotModel& model, int foot, Trajectory* traj, double t)
    : Constraint(ConstraintFamily::kRangeOfMotion, t, kScale),
      tree_(model.trbd_tree()),
      segment_(model.leg(foot).segment),
      box_(model.leg(foot).rom),
      data_(model.trbd_tree()),
      q_(model.nominal_torso_positions()) {
  pos_ = NodeSample::Make(traj->base_position(), t, &params_);
  eul_ = NodeSample::Make(traj->base_euler(), t, &params_);
  if (traj->torso() != nullptr) torso_ = NodeSample::Make(*traj->torso(), t, &params_);
  foot_ = PhaseSample::Make(traj->foot(foot), t, &params_);
  d_q_.setZero(6, tree_.num_joints());
  Finalize(std::vector<RowType>(6, RowType::kInequality));
  if (!torso_) CalcTreePositions(tree_, q_, &data_);
}

bool RangeOfMotionConstraint::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  Vec3 r, theta, pf;
  pos_.Eval(p, r.data(), nullptr, nullptr);
  eul_.Eval(p, theta.data(), nullptr, nullptr);
  foot_.Eval(p, &pf, nullptr, nullptr);
  if (torso_) {
    torso_->Eval(p, q_.data(), nullptr, nullptr);
    CalcTreePositions(tree_, q_, &data_);
  }
  const Mat3 R = RotationFromEulerZyx(theta);
  const Mat3& R_BS = data_.R_BS[segment_];
  const Vec3 y = R.transpose() * (pf - r);           // foot in B
  const Vec3 r_SF = R_BS.transpose() * (y - data_.r_BS[segment_]);
  const Vec3 d = r_SF - box_.center;
  const double s = 1.0 / kScale;
  for (int i = 0; i < 3; ++i) {
    residuals[i] = s * (d[i] - box_.half_extents[i]);
    residuals[3 + i] = s * (-d[i] - box_.half_extents[i]);
  }
  if (jacobians == nullptr) return true;
  ZeroJacobians(6, parameter_block_sizes(), jacobians);
  // dc = s [I; -I] d r_SF.
  auto stack = [s](const Mat3& D) {
    Row63 out;
    out.topRows<3>() = s * D;
    out.bottomRows<3>() = -s * D;
    return out;
  };
  const Mat3 d_p = R_BS.transpose() * R.transpose();
  const Row63 Jp = stack(d_p), Jr = stack(-d_p);
  AddPhaseJacobian(foot_, 6, Jp.data(), nullptr, nullptr, jacobians);
  AddNodeJacobian(pos_, 6, Jr.data(), nullptr, nullptr, jacobians);
  const auto dR = RotationEulerDerivatives(theta);
  Mat3 d_theta;
  for (int k = 0; k < 3; ++k) d_theta.col(k) = R_BS.transpose() * dR[k].transpose() * (pf - r);
  const Row63 Jth = stack(d_theta);
  AddNodeJacobian(eul_, 6, Jth.data(), nullptr, nullptr, jacobians);
  if (torso_) {
    for (int j = 0; j < tree_.num_joints(); ++j) {
      const int cj = tree_.body_of_joint(j);
      Vec3 col = Vec3::Zero();
      if (tree_.IsAncestorOrSelf(cj, segment_)) {
        const Vec6& S = data_.S[cj];
        col = -R_BS.transpose() * (S.head<3>().cross(y) + S.tail<3>());
      }
      d_q_.block<3, 1>(0, j) = s * col;
      d_q_.block<3, 1>(3, j) = -s * col;
    }
    AddNodeJacobian(*torso_, 6, d_q_.data(), nullptr, nullptr, jacobians);
  }
  return true;
}

}  // namespace vertebra
