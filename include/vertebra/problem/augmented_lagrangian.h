// Powell-Hestenes-Rockafellar augmented Lagrangian form of a Constraint.
//
//   equality   e = sqrt(rho) * (c + lambda / rho)
//   inequality e = sqrt(rho) * max(0, c + lambda / rho)
//
// so that 1/2 |e|^2 is the PHR term up to a constant. lambda (per row) lives
// in this object; rho (per family) is read from the solver's array, so one
// ceres::Problem serves every outer iteration. After each inner solve:
//   lambda <- lambda + rho c (equalities),  lambda <- max(0, lambda + rho c).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <ceres/cost_function.h>

#include "vertebra/problem/constraint.h"

namespace vertebra {

class ParallelConstraintEvaluator;

class AugmentedLagrangianResidual final : public ceres::CostFunction {
 public:
  // `rho` points to kNumConstraintFamilies penalty weights owned by the caller.
  AugmentedLagrangianResidual(std::unique_ptr<Constraint> constraint, const double* rho);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  const Constraint& constraint() const { return *constraint_; }
  // Multiplier update at the current parameter values.
  void UpdateMultipliers();
  void ResetMultipliers();
  // Multipliers carried over from another problem (warm start); ignored unless the
  // size matches.
  void SetMultipliers(const std::vector<double>& lambda) {
    if (lambda.size() == lambda_.size()) lambda_ = lambda;
  }
  const std::vector<double>& multipliers() const { return lambda_; }

  // Results computed ahead by a ParallelConstraintEvaluator (parallel_evaluation.h):
  // Evaluate copies them while the evaluator's generation matches.
  void AttachEvaluator(const ParallelConstraintEvaluator* evaluator);
  // Evaluates at the values of the constraint's own parameter blocks into the cache.
  void FillCache(std::uint64_t generation, bool with_jacobians);

 private:
  // With `zero_jacobian`, a block with no active row (residual first) leaves the
  // Jacobian untouched and sets *zero_jacobian instead of writing zeros.
  bool Compute(double const* const* parameters, double* residuals, double** jacobians,
               bool* zero_jacobian = nullptr) const;

  std::unique_ptr<Constraint> constraint_;
  const double* rho_;
  std::vector<double> lambda_;
  const ParallelConstraintEvaluator* evaluator_ = nullptr;
  std::uint64_t cache_generation_ = 0;
  bool cache_has_jacobians_ = false;
  bool cache_jacobian_zero_ = false;  // the cached Jacobian is all zero (not stored)
  std::vector<double> cache_residuals_;
  std::vector<std::vector<double>> cache_jacobians_;  // per parameter block, row-major
  std::vector<double*> cache_jacobian_ptrs_;
};

}  // namespace vertebra
