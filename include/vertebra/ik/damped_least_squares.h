// Damped least squares with singular-direction filtering (Appendix A-4,
// Eq.) for the 3 x n foot Jacobian J of one leg.
//
// With the SVD J = sum_i sigma_i u_i v_i^T (u_i task-space [m], v_i joint-space),
// Eq. A-14, x = J^T (J J^T + lambda^2 I + sum_i beta_i^2 u_i u_i^T)^{-1} b, is
//     x = sum_i sigma_i / (sigma_i^2 + lambda^2 + beta_i^2) * v_i (u_i^T b),
// with the damping chosen from the singular values:
//     lambda^2  = (1 - (sigma_min / epsilon)^2) lambda_max^2  if sigma_min < epsilon, else 0
//     beta_i^2  = (1 - (sigma_i  / epsilon)^2) beta_max^2     if sigma_i  < epsilon, else 0
// (the filter acts only along task-space directions u_i whose sigma_i is small).
// Outside the singular region (sigma_min >= epsilon) this is the exact inverse.
// A leg with n < 3 joints has min(3, n) singular values; task directions beyond
// them are unreachable at first order and get zero gain (pseudo-inverse).
//
// No allocation: the SVD uses fixed-capacity storage (fixed 3 x 3 for 3-joint legs).
#pragma once

#include <Eigen/SVD>

#include "vertebra/common/status.h"
#include "vertebra/model/leg_chain.h"

namespace vertebra {

struct DlsOptions {
  double epsilon = 0.04;     // [m/rad] singular region: sigma_min < epsilon
  double lambda_max = 0.01;  // [m/rad] largest isotropic damping (Eq. A-13)
  double beta_max = 0.04;    // [m/rad] largest damping along singular directions (Eq. A-14)
  // Plain inverse (no damping, no filter): lambda_max = beta_max = 0.
  static DlsOptions Undamped() { return DlsOptions{0.04, 0.0, 0.0}; }
  Status Validate() const;
};

// Singularity measures of one Jacobian (Appendix A-4).
struct DlsReport {
  double sigma_min = 0.0;         // [m/rad] smallest of the min(3, n) singular values
  double sigma_max = 0.0;         // [m/rad]
  double manipulability = 0.0;    // sqrt(det(J J^T)) = product of the singular values (n >= 3)
  double condition_number = 0.0;  // sigma_max / sigma_min (+inf when sigma_min == 0)
  double lambda = 0.0;            // [m/rad] isotropic damping applied
  int num_filtered = 0;           // singular directions with sigma_i < epsilon
};

class DampedLeastSquares {
 public:
  explicit DampedLeastSquares(const DlsOptions& options = {});

  // Decomposes J (3 x n, n <= kMaxLegJoints) and fixes the damping.
  const DlsReport& Factorize(const LegJacobian& J);
  // x = DLS(J) b (Eq. A-14) for a task vector b (e.g. [m/s] -> [rad/s]).
  void Solve(const Vec3& b, LegVector* x) const;
  const DlsReport& report() const { return report_; }
  const DlsOptions& options() const { return options_; }

 private:
  DlsOptions options_;
  Eigen::JacobiSVD<LegJacobian> svd_;       // general n
  Eigen::JacobiSVD<Eigen::Matrix3d> svd3_;  // n == 3 near the singular region (fixed size)
  // n == 3 and clearly outside the singular region (sigma_min > 1.5 epsilon,
  // from the eigenvalues of J^T J): the exact inverse, no SVD.
  Eigen::Matrix3d J_inverse_ = Eigen::Matrix3d::Zero();
  enum class Path { kGeneral, kSquareSvd, kSquareInverse } path_ = Path::kGeneral;
  Eigen::Vector3d gain_ = Eigen::Vector3d::Zero();  // [rad/m] per singular direction
  int rank_ = 0;                                    // min(3, n)
  DlsReport report_;
};

}  // namespace vertebra
