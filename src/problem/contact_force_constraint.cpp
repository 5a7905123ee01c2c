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

// u / |u| for u = e + a e_z and d/da of it.
void UnitTangent(const Vec3& e, double a, Vec3* t, Vec3* dt_da) {
  const Vec3 u = e + a * Vec3::UnitZ();
  const double n = u.norm();
  *t = u / n;
  *dt_da = (Vec3::UnitZ() - *t * t->z()) / n;
}

}  // namespace

ContactForceConstraint::ContactForceConstraint(Kind kind, const Terrain& terrain, double weight, double mu,
                                               double max_normal_force, Trajectory* traj, int foot, double t)
    : Constraint(FamilyOf(kind), t, weight),
      kind_(kind),
      terrain_(terrain),
      inv_weight_(1.0 / weight),
      mu_(mu / std::sqrt(2.0)),
      f_max_(max_normal_force) {
  force_ = PhaseSample::Make(traj->force(foot), t, &params_);
  foot_ = PhaseSample::Make(traj->foot(foot), t, &params_);
  Finalize(std::vector<RowType>(kind == Kind::kFriction ? 4 : 1, RowType::kInequality));
}

bool ContactForceConstraint::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  Vec3 pf, f;
  foot_.Eval(p, &pf, nullptr, nullptr);
  force_.Eval(p, &f, nullptr, nullptr);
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
      Vec3 t1, t2, dt1, dt2;
      UnitTangent(Vec3::UnitX(), h.grad.x(), &t1, &dt1);
      UnitTangent(Vec3::UnitY(), h.grad.y(), &t2, &dt2);
      // d t1 / d(x, y) = dt1 * (h_xx, h_xy); d t2 / d(x, y) = dt2 * (h_xy, h_yy).
      const Eigen::RowVector2d dft1(f.dot(dt1) * h.hess(0, 0), f.dot(dt1) * h.hess(0, 1));
      const Eigen::RowVector2d dft2(f.dot(dt2) * h.hess(0, 1), f.dot(dt2) * h.hess(1, 1));
      const double ft[2] = {f.dot(t1), f.dot(t2)};
      const Vec3* tk[2] = {&t1, &t2};
      const Eigen::RowVector2d* dftk[2] = {&dft1, &dft2};
      for (int k = 0; k < 2; ++k)
        for (int sgn = 0; sgn < 2; ++sgn) {
          const double s = sgn == 0 ? 1.0 : -1.0;
          const int row = 2 * k + sgn;
          residuals[row] = s * ft[k] - mu_ * fn;
          Jf.row(row) = s * tk[k]->transpose() - mu_ * n.transpose();
          Jp.block<1, 2>(row, 0) = s * *dftk[k] - mu_ * dfn_dxy;
        }
      break;
    }
  }
  for (int i = 0; i < rows; ++i) residuals[i] *= inv_weight_;
  if (jacobians == nullptr) return true;
  ZeroJacobians(rows, parameter_block_sizes(), jacobians);
  Jf *= inv_weight_;
  Jp *= inv_weight_;
  AddPhaseJacobian(force_, rows, Jf.data(), nullptr, nullptr, jacobians);
  AddPhaseJacobian(foot_, rows, Jp.data(), nullptr, nullptr, jacobians);
  return true;
}

}  // namespace vertebra
