// Numeric fallback of LegIk for chains the closed forms do not cover:
// min 0.5 |FK(q) - r_SF_S|^2 subject to lower <= q <= upper, solved with
// Ceres (Levenberg-Marquardt, joint limits as parameter bounds) from a few
// starts, then polished by the bounded refinement. Allocates inside Ceres.
#include <algorithm>
#include <cmath>

#include <ceres/ceres.h>

#include "bounded_refine.h"
#include "vertebra/ik/leg_ik.h"

namespace vertebra {

namespace {

// Residual e = FK(q) - target [m] in S; Jacobian row-major 3 x n.
class FootPositionResidual final : public ceres::CostFunction {
 public:
  FootPositionResidual(const LegKinematics& kin, const Vec3& target) : kin_(kin), target_(target) {
    set_num_residuals(3);
    mutable_parameter_block_sizes()->push_back(kin.num_joints());
  }
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    const int n = kin_.num_joints();
    const Eigen::Map<const Eigen::VectorXd> q(x[0], n);
    Vec3 r;
    LegJacobian J;
    kin_.CalcFootJacobian(q, &r, &J);
    Eigen::Map<Vec3> e(residuals);
    e = r - target_;
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>>(jacobians[0], 3, n) = J;
    }
    return true;
  }

 private:
  const LegKinematics& kin_;
  Vec3 target_;
};

}  // namespace

LegIkResult LegIk::SolveNumeric(const Vec3& r_SF_S, LegVector* q, const LegVector* seed) const {
  const int n = num_joints();
  const double tol = options_.reach_tolerance;
  // Starts: the seed (if any), then internal::RangeStart (nominal, middle of
  // the limits, box corners), in order until one reaches the target.
  const bool has_seed = seed != nullptr && seed->size() == n && seed->allFinite();
  const int num_starts = (has_seed ? 1 : 0) + internal::NumRangeStarts(n);

  FootPositionResidual residual(kin_, r_SF_S);
  ceres::Solver::Options opts;
  opts.linear_solver_type = ceres::DENSE_QR;
  opts.max_num_iterations = options_.max_numeric_iterations;
  opts.function_tolerance = 0.0;
  opts.gradient_tolerance = 0.0;
  opts.parameter_tolerance = 1e-15;
  opts.logging_type = ceres::SILENT;
  opts.minimizer_progress_to_stdout = false;
  opts.num_threads = 1;

  LegIkResult best;
  best.distance = std::numeric_limits<double>::infinity();
  LegVector best_q = nominal_, x(n);
  bool best_at_bound = false;
  for (int s = 0; s < num_starts; ++s) {
    if (has_seed && s == 0) {
      x = *seed;
    } else {
      internal::RangeStart(s - (has_seed ? 1 : 0), nominal_, lower_, upper_, &x);
    }
    for (int i = 0; i < n; ++i) x[i] = std::clamp(x[i], lower_[i], upper_[i]);
    ceres::Problem::Options popts;
    popts.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(popts);
    problem.AddResidualBlock(&residual, nullptr, x.data());
    for (int i = 0; i < n; ++i) {
      if (std::isfinite(lower_[i])) problem.SetParameterLowerBound(x.data(), i, lower_[i]);
      if (std::isfinite(upper_[i])) problem.SetParameterUpperBound(x.data(), i, upper_[i]);
    }
    ceres::Solver::Summary summary;
    ceres::Solve(opts, &problem, &summary);
    if (!x.allFinite()) continue;
    const internal::RefineReport rep = internal::RefineBounded(
        kin_, r_SF_S, lower_, upper_, options_.max_refine_iterations, tol, &x);
    if (rep.distance < best.distance) {
      best.distance = rep.distance;
      best_q = x;
      best_at_bound = rep.at_bound;
    }
    if (best.distance <= tol) break;
  }
  *q = best_q;
  if (!std::isfinite(best.distance)) best.distance = (kin_.CalcFootPosition(*q) - r_SF_S).norm();
  if (best.distance > tol) {
    best.limit_clamped = best_at_bound;
    best.unreachable = !best_at_bound;
  }
  return best;
}

}  // namespace vertebra
