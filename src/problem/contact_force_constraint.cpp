#include "vertebra/problem/contact_force_constraint.h"

#include <cmath>

namespace vertebra {
namespace {

ConstraintFamily FamilyOf(ContactForceConstraint::Kind k) {
  switch (k) {
    case ContactForceConstraint::Kind::kUnilateral: return ConstraintFamily::kUnilateralForce;
    case ContactForceConstraint::Kind::kFriction: return ConstraintFamily::kFriction;
    case ContactForceConstraint::Kind::kMaxNormal: break;
  }
  return ConstraintFamily::kMaxNormalForce;
}

// [N] smoothing of the friction cone's apex.
constexpr double kConeEpsilon = 1.0;

}  // namespace

ContactForceConstraint::ContactForceConstraint(Kind kind, const Terrain& terrain, double weight, double mu,
                                               double max_normal_force, Trajectory* traj, int foot, double t,
                                               Side side, double rate_time)
    : Constraint(FamilyOf(kind), t, weight),
      kind_(kind),
      terrain_(terrain),
      inv_weight_(1.0 / weight),
      mu_(mu),
      f_max_(max_normal_force),
      rate_time_(rate_time) {
  force_ = PhaseSample::Make(traj->force(foot), t, &params_, side);
  foot_ = PhaseSample::Make(traj->foot(foot), t, &params_, side);
  Finalize({RowType::kInequality});
}

bool ContactForceConstraint::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  Vec3 pf, f, fd;
  foot_.Eval(p, &pf, nullptr, nullptr);
  force_.Eval(p, &f, &fd, nullptr);
  f += rate_time_ * fd;
  const HeightDerivatives h = terrain_.CalcHeightDerivatives(pf.x(), pf.y());
  Vec3 n;
  Mat32 dn;
  Terrain::CalcNormalFromDerivatives(h, &n, &dn);
  const double fn = f.dot(n);
  const Eigen::RowVector2d dfn_dxy = f.transpose() * dn;
  const int rows = num_residuals();
  // Rows of dc/df and dc/d(p_x, p_y), before the 1/(m g) scale.
  Eigen::Matrix<double, 4, 3, Eigen::RowMajor> Jf = Eigen::Matrix<double, 4, 3, Eigen::RowMajor>::Zero();
  Eigen::Matrix<double, 4, 3, Eigen::RowMajor> Jp = Eigen::Matrix<double, 4, 3, Eigen::RowMajor>::Zero();
  switch (kind_) {
    case Kind::kUnilateral:
      residuals[0] = -fn;
      Jf.row(0) = -n.transpose();
      Jp.block<1, 2>(0, 0) = -dfn_dxy;
      break;
    case Kind::kMaxNormal:
      residuals[0] = fn - f_max_;
      Jf.row(0) = n.transpose();
      Jp.block<1, 2>(0, 0) = dfn_dxy;
      break;
    case Kind::kFriction: {
      // Smooth cone: sqrt(|f_t|^2 + eps^2) - mu f.n <= 0 implies |f_t| < mu f.n.
      const Vec3 ft = f - fn * n;
      const double s = std::sqrt(ft.squaredNorm() + kConeEpsilon * kConeEpsilon);
      residuals[0] = s - mu_ * fn;
      Jf.row(0) = ft.transpose() / s - mu_ * n.transpose();
      const Eigen::RowVector3d dc_dn = -fn * f.transpose() / s - mu_ * f.transpose();
      Jp.block<1, 2>(0, 0) = dc_dn * dn;
      break;
    }
  }
  for (int i = 0; i < rows; ++i) residuals[i] *= inv_weight_;
  if (jacobians == nullptr) return true;
  ZeroJacobians(rows, parameter_block_sizes(), jacobians);
  Jf *= inv_weight_;
  Jp *= inv_weight_;
  const Eigen::Matrix<double, 4, 3, Eigen::RowMajor> Jfd = rate_time_ * Jf;
  AddPhaseJacobian(force_, rows, Jf.data(), rate_time_ != 0.0 ? Jfd.data() : nullptr, nullptr, jacobians);
  AddPhaseJacobian(foot_, rows, Jp.data(), nullptr, nullptr, jacobians);
  return true;
}

}  // namespace vertebra
