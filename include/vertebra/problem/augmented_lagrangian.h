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

#include <memory>
#include <vector>

#include <ceres/cost_function.h>

#include "vertebra/problem/constraint.h"

namespace vertebra {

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

 private:
  std::unique_ptr<Constraint> constraint_;
  const double* rho_;
  std::vector<double> lambda_;
};

}  // namespace vertebra
