#include "vertebra/problem/constraint.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vertebra {

void Constraint::Finalize(std::vector<RowType> row_types) {
  row_types_ = std::move(row_types);
  inequality_only_ = !row_types_.empty();
  for (RowType t : row_types_) inequality_only_ = inequality_only_ && t == RowType::kInequality;
  set_num_residuals(static_cast<int>(row_types_.size()));
  for (int s : params_.sizes()) mutable_parameter_block_sizes()->push_back(s);
}

double Constraint::Violation(double const* const* parameters) const {
  double c[64];
  const int n = num_residuals();
  if (n > 64 || !Evaluate(parameters, c, nullptr)) return std::numeric_limits<double>::infinity();
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(c[i])) return std::numeric_limits<double>::infinity();
    const double v = row_types_[i] == RowType::kEquality ? std::abs(c[i]) : std::max(0.0, c[i]);
    worst = std::max(worst, v * scale_);
  }
  return worst;
}

}  // namespace vertebra
