#include "vertebra/ik/damped_least_squares.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Eigenvalues>

namespace vertebra {

Status DlsOptions::Validate() const {
  if (!(epsilon > 0.0) || !std::isfinite(epsilon) || !(lambda_max >= 0.0) ||
      !std::isfinite(lambda_max) || !(beta_max >= 0.0) || !std::isfinite(beta_max)) {
    std::ostringstream m;
    m << "DlsOptions: epsilon " << epsilon << " must be > 0, lambda_max " << lambda_max
      << " and beta_max " << beta_max << " must be finite and >= 0";
    return InvalidArgument(m.str());
  }
  return Status::Ok();
}

DampedLeastSquares::DampedLeastSquares(const DlsOptions& options)
    : options_(options) {}  // SVD workspaces are fixed-capacity: compute() never heap-allocates

const DlsReport& DampedLeastSquares::Factorize(const LegJacobian& J) {
  DlsReport& rep = report_;
  const double eps = options_.epsilon;
  if (J.cols() == 3) {
    // Fast path: singular values from the eigenvalues of J^T J (closed form);
    // their absolute error is about 1e-16 sigma_max^2 / sigma_min, far below
    // the margin kept to epsilon. Outside the singular region Eq. A-14 is the
    // exact inverse.
    const Eigen::Matrix3d J3 = J;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(J3.transpose() * J3, Eigen::EigenvaluesOnly);
    const Eigen::Vector3d ev = eig.eigenvalues();  // ascending
    const double smin = std::sqrt(std::max(ev[0], 0.0));
    if (smin > 1.5 * eps && std::isfinite(smin)) {
      path_ = Path::kSquareInverse;
      rank_ = 3;
      rep = DlsReport();
      rep.sigma_max = std::sqrt(std::max(ev[2], 0.0));
      rep.sigma_min = smin;
      rep.manipulability = std::abs(J3.determinant());
      rep.condition_number = rep.sigma_max / rep.sigma_min;
      J_inverse_ = J3.inverse();
      return rep;
    }
    path_ = Path::kSquareSvd;
    svd3_.compute(J3, Eigen::ComputeFullU | Eigen::ComputeFullV);
  } else {
    path_ = Path::kGeneral;
    svd_.compute(J, Eigen::ComputeFullU | Eigen::ComputeThinV);
  }
  const Eigen::Ref<const Eigen::VectorXd> s =
      path_ == Path::kSquareSvd ? Eigen::Ref<const Eigen::VectorXd>(svd3_.singularValues())
                                : Eigen::Ref<const Eigen::VectorXd>(svd_.singularValues());
  rank_ = static_cast<int>(s.size());     // min(3, n); descending values
  rep = DlsReport();
  rep.sigma_max = rank_ > 0 ? s[0] : 0.0;
  rep.sigma_min = rank_ > 0 ? s[rank_ - 1] : 0.0;
  rep.manipulability = 1.0;
  for (int i = 0; i < rank_; ++i) rep.manipulability *= s[i];
  rep.condition_number = rep.sigma_min > 0.0 ? rep.sigma_max / rep.sigma_min
                                             : std::numeric_limits<double>::infinity();
  double lambda2 = 0.0;
  if (rep.sigma_min < eps) {
    const double r = rep.sigma_min / eps;
    lambda2 = (1.0 - r * r) * options_.lambda_max * options_.lambda_max;  // Eq. A-13 damping
  }
  rep.lambda = std::sqrt(lambda2);
  gain_.setZero();
  for (int i = 0; i < rank_; ++i) {
    double beta2 = 0.0;
    if (s[i] < eps) {
      const double r = s[i] / eps;
      beta2 = (1.0 - r * r) * options_.beta_max * options_.beta_max;  // Eq. A-14 filter
      ++rep.num_filtered;
    }
    const double denom = s[i] * s[i] + lambda2 + beta2;
    gain_[i] = denom > 0.0 ? s[i] / denom : 0.0;
  }
  return rep;
}

void DampedLeastSquares::Solve(const Vec3& b, LegVector* x) const {
  if (path_ == Path::kSquareInverse) {
    x->noalias() = J_inverse_ * b;
    return;
  }
  if (path_ == Path::kSquareSvd) {
    const Eigen::Matrix3d& U = svd3_.matrixU();
    const Eigen::Matrix3d& V = svd3_.matrixV();
    x->noalias() = V * (gain_.cwiseProduct(U.transpose() * b));
    return;
  }
  const auto& U = svd_.matrixU();  // 3 x 3, task-space singular vectors u_i
  const auto& V = svd_.matrixV();  // n x rank, joint-space singular vectors v_i
  x->setZero(V.rows());
  for (int i = 0; i < rank_; ++i) x->noalias() += (gain_[i] * U.col(i).dot(b)) * V.col(i);
}

}  // namespace vertebra
