#include "vertebra/problem/augmented_lagrangian.h"

#include <algorithm>
#include <cmath>

namespace vertebra {

AugmentedLagrangianResidual::AugmentedLagrangianResidual(std::unique_ptr<Constraint> constraint,
                                                         const double* rho)
    : constraint_(std::move(constraint)), rho_(rho), lambda_(constraint_->num_residuals(), 0.0) {
  set_num_residuals(constraint_->num_residuals());
  *mutable_parameter_block_sizes() = constraint_->parameter_block_sizes();
}

bool AugmentedLagrangianResidual::Evaluate(double const* const* parameters, double* residuals,
                                           double** jacobians) const {
  if (!constraint_->Evaluate(parameters, residuals, jacobians)) return false;
  const double rho = rho_[static_cast<int>(constraint_->family())];
  const double sr = std::sqrt(rho);
  const auto& types = constraint_->row_types();
  const auto& sizes = parameter_block_sizes();
  for (int i = 0; i < num_residuals(); ++i) {
    const double s = residuals[i] + lambda_[i] / rho;
    const bool active = types[i] == RowType::kEquality || s > 0.0;
    residuals[i] = active ? sr * s : 0.0;
    if (jacobians == nullptr) continue;
    for (std::size_t b = 0; b < sizes.size(); ++b) {
      if (jacobians[b] == nullptr) continue;
      double* row = jacobians[b] + i * sizes[b];
      for (int c = 0; c < sizes[b]; ++c) row[c] = active ? sr * row[c] : 0.0;
    }
  }
  return true;
}

void AugmentedLagrangianResidual::UpdateMultipliers() {
  std::vector<double> c(num_residuals());
  if (!constraint_->Evaluate(constraint_->parameters().blocks().data(), c.data(), nullptr)) return;
  const double rho = rho_[static_cast<int>(constraint_->family())];
  const auto& types = constraint_->row_types();
  for (int i = 0; i < num_residuals(); ++i) {
    if (!std::isfinite(c[i])) continue;
    lambda_[i] += rho * c[i];
    if (types[i] == RowType::kInequality) lambda_[i] = std::max(0.0, lambda_[i]);
  }
}

void AugmentedLagrangianResidual::ResetMultipliers() { std::fill(lambda_.begin(), lambda_.end(), 0.0); }

}  // namespace vertebra
