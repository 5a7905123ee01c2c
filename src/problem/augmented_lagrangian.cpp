#include "vertebra/problem/augmented_lagrangian.h"

#include <algorithm>
#include <cmath>

#include "vertebra/problem/parallel_evaluation.h"

namespace vertebra {
namespace {
// The largest block whose rows may share slots (rows, and rows x parameters of its
// Jacobian); a larger block gets one slot per row.
constexpr int kMaxSlotRows = 64;
constexpr int kMaxSlotJacobian = 4096;
constexpr int kMaxSlotBlocks = 64;
}  // namespace

AugmentedLagrangianResidual::AugmentedLagrangianResidual(std::unique_ptr<Constraint> constraint,
                                                         const double* rho)
    : constraint_(std::move(constraint)), rho_(rho), lambda_(constraint_->num_residuals(), 0.0) {
  const int rows = constraint_->num_residuals();
  int columns = 0;
  for (int size : constraint_->parameter_block_sizes()) columns += size;
  // Rows share slots only if the block's own rows fit the stack buffers of Compute,
  // and only for a residual-first block (the slot path always evaluates the residual
  // first; a block that opts out keeps one slot per row and its own order).
  const bool fits = rows <= kMaxSlotRows && rows * columns <= kMaxSlotJacobian &&
                    constraint_->parameter_block_sizes().size() <= static_cast<std::size_t>(kMaxSlotBlocks) &&
                    constraint_->PreferResidualFirst();
  set_num_residuals(fits ? constraint_->AugmentedLagrangianSlots() : rows);
  *mutable_parameter_block_sizes() = constraint_->parameter_block_sizes();
}

void AugmentedLagrangianResidual::AttachEvaluator(const ParallelConstraintEvaluator* evaluator) {
  evaluator_ = evaluator;
  const auto& sizes = parameter_block_sizes();
  cache_residuals_.assign(num_residuals(), 0.0);
  cache_jacobians_.resize(sizes.size());
  cache_jacobian_ptrs_.resize(sizes.size());
  for (std::size_t b = 0; b < sizes.size(); ++b) {
    cache_jacobians_[b].assign(static_cast<std::size_t>(num_residuals()) * sizes[b], 0.0);
    cache_jacobian_ptrs_[b] = cache_jacobians_[b].data();
  }
}

void AugmentedLagrangianResidual::FillCache(std::uint64_t generation, bool with_jacobians, bool same_point) {
  // The residual-only fill just before, at this point, decided which rows are active.
  const bool known = same_point && with_jacobians && constraint_->PreferResidualFirst() && cache_generation_ != 0 &&
                     cache_generation_ + 1 == generation && !cache_has_jacobians_;
  if (known && !cache_activity_.any) {
    // No active row: the cached residuals are zeros and so is the Jacobian.
    cache_jacobian_zero_ = true;
    cache_generation_ = generation;
    cache_has_jacobians_ = true;
    return;
  }
  cache_jacobian_zero_ = false;
  cache_activity_.known = known;
  const bool ok = Compute(constraint_->parameters().blocks().data(), cache_residuals_.data(),
                          with_jacobians ? cache_jacobian_ptrs_.data() : nullptr, &cache_jacobian_zero_,
                          &cache_activity_);
  // A failed evaluation is not cached: Evaluate then computes (and fails) itself.
  cache_generation_ = ok ? generation : 0;
  cache_has_jacobians_ = with_jacobians;
}

bool AugmentedLagrangianResidual::Evaluate(double const* const* parameters, double* residuals,
                                           double** jacobians) const {
  if (evaluator_ != nullptr && evaluator_->valid() && cache_generation_ == evaluator_->generation() &&
      (jacobians == nullptr || cache_has_jacobians_)) {
    std::copy(cache_residuals_.begin(), cache_residuals_.end(), residuals);
    if (jacobians != nullptr)
      for (std::size_t b = 0; b < cache_jacobians_.size(); ++b) {
        if (jacobians[b] == nullptr) continue;
        if (cache_jacobian_zero_)
          std::fill(jacobians[b], jacobians[b] + cache_jacobians_[b].size(), 0.0);
        else
          std::copy(cache_jacobians_[b].begin(), cache_jacobians_[b].end(), jacobians[b]);
      }
    return true;
  }
  return Compute(parameters, residuals, jacobians);
}

bool AugmentedLagrangianResidual::Compute(double const* const* parameters, double* residuals,
                                          double** jacobians, bool* zero_jacobian, Activity* activity) const {
  const int rows = constraint_->num_residuals();
  const int slots = num_residuals();
  if (slots == rows) return ComputeRows(parameters, residuals, jacobians, zero_jacobian, activity);

  // Inequality-only block with fewer slots than rows (Constraint::AugmentedLagrangianSlots).
  const double rho = rho_[static_cast<int>(constraint_->family())];
  const double sr = std::sqrt(rho);
  const auto& sizes = parameter_block_sizes();
  // The constraint's own rows and their Jacobian (the constructor checked the sizes).
  double r[kMaxSlotRows];
  double jacobian_storage[kMaxSlotJacobian];
  double* row_jacobians[kMaxSlotBlocks];
  // Active rows, in row order, hold e_i = c_i + lambda_i / rho > 0 at the
  // residual-only evaluation (this one, or the caller's at the same point).
  int active[kMaxSlotRows];
  int num_active = 0;
  const bool known = activity != nullptr && activity->known && jacobians != nullptr;
  if (known) {
    for (int i = 0; i < rows; ++i)
      if ((activity->rows >> i) & 1u) active[num_active++] = i;
  } else {
    if (!constraint_->Evaluate(parameters, r, nullptr)) return false;
    std::uint64_t mask = 0;
    for (int i = 0; i < rows; ++i) {
      const double e = r[i] + lambda_[i] / rho;
      if (e > 0.0) {
        active[num_active++] = i;
        mask |= std::uint64_t{1} << i;
      }
    }
    if (activity != nullptr) {
      activity->any = num_active > 0;
      activity->rows = mask;
    }
  }
  std::fill(residuals, residuals + slots, 0.0);
  if (num_active == 0) {
    if (jacobians == nullptr) return true;
    if (zero_jacobian != nullptr) {
      *zero_jacobian = true;
      return true;
    }
    for (std::size_t b = 0; b < sizes.size(); ++b)
      if (jacobians[b] != nullptr) std::fill(jacobians[b], jacobians[b] + slots * sizes[b], 0.0);
    return true;
  }
  if (jacobians != nullptr) {
    int offset = 0;
    for (std::size_t b = 0; b < sizes.size(); ++b) {
      row_jacobians[b] = jacobians[b] != nullptr ? jacobian_storage + offset : nullptr;
      offset += rows * sizes[b];
    }
    if (!constraint_->Evaluate(parameters, r, row_jacobians)) return false;
  }
  // Slots 0 .. slots-2 take the first active rows; the last slot takes the rest,
  // merged as sqrt(sum e_i^2) with Jacobian sum (e_i / e) dc_i.
  const int direct = num_active <= slots ? num_active : slots - 1;
  for (int j = 0; j < direct; ++j) residuals[j] = sr * (r[active[j]] + lambda_[active[j]] / rho);
  double merged = 0.0;
  if (num_active > slots) {
    for (int j = direct; j < num_active; ++j) {
      const double e = r[active[j]] + lambda_[active[j]] / rho;
      merged += e * e;
    }
    merged = std::sqrt(merged);
    residuals[slots - 1] = sr * merged;
  }
  if (jacobians == nullptr) return true;
  for (std::size_t b = 0; b < sizes.size(); ++b) {
    if (jacobians[b] == nullptr) continue;
    const int n = sizes[b];
    double* out = jacobians[b];
    const double* in = row_jacobians[b];
    std::fill(out, out + slots * n, 0.0);
    for (int j = 0; j < direct; ++j)
      for (int c = 0; c < n; ++c) out[j * n + c] = sr * in[active[j] * n + c];
    if (num_active > slots)
      for (int j = direct; j < num_active; ++j) {
        const double wgt = sr * (r[active[j]] + lambda_[active[j]] / rho) / merged;
        for (int c = 0; c < n; ++c) out[(slots - 1) * n + c] += wgt * in[active[j] * n + c];
      }
  }
  return true;
}

bool AugmentedLagrangianResidual::ComputeRows(double const* const* parameters, double* residuals,
                                              double** jacobians, bool* zero_jacobian, Activity* activity) const {
  const double rho = rho_[static_cast<int>(constraint_->family())];
  const double sr = std::sqrt(rho);
  const auto& types = constraint_->row_types();
  const auto& sizes = parameter_block_sizes();
  // With a known active row (FillCache), the residual-first evaluation is skipped.
  const bool known = activity != nullptr && activity->known && jacobians != nullptr;
  if (jacobians != nullptr && constraint_->PreferResidualFirst() && !known) {
    // Residual first; with no active row the Jacobian below would be all zero.
    if (!constraint_->Evaluate(parameters, residuals, nullptr)) return false;
    bool any_active = false;
    for (int i = 0; i < num_residuals(); ++i)
      any_active |= types[i] == RowType::kEquality || residuals[i] + lambda_[i] / rho > 0.0;
    if (!any_active) {
      if (activity != nullptr) activity->any = false;
      for (int i = 0; i < num_residuals(); ++i) residuals[i] = 0.0;
      if (zero_jacobian != nullptr) {
        *zero_jacobian = true;
        return true;
      }
      for (std::size_t b = 0; b < sizes.size(); ++b)
        if (jacobians[b] != nullptr) std::fill(jacobians[b], jacobians[b] + num_residuals() * sizes[b], 0.0);
      return true;
    }
  }
  if (!constraint_->Evaluate(parameters, residuals, jacobians)) return false;
  bool any_active = false;
  for (int i = 0; i < num_residuals(); ++i) {
    const double s = residuals[i] + lambda_[i] / rho;
    const bool active = types[i] == RowType::kEquality || s > 0.0;
    any_active |= active;
    residuals[i] = active ? sr * s : 0.0;
    if (jacobians == nullptr) continue;
    for (std::size_t b = 0; b < sizes.size(); ++b) {
      if (jacobians[b] == nullptr) continue;
      double* row = jacobians[b] + i * sizes[b];
      for (int c = 0; c < sizes[b]; ++c) row[c] = active ? sr * row[c] : 0.0;
    }
  }
  if (activity != nullptr) activity->any = any_active;
  return true;
}

void AugmentedLagrangianResidual::UpdateMultipliers() {
  std::vector<double> c(constraint_->num_residuals());
  if (!constraint_->Evaluate(constraint_->parameters().blocks().data(), c.data(), nullptr)) return;
  const double rho = rho_[static_cast<int>(constraint_->family())];
  const auto& types = constraint_->row_types();
  for (int i = 0; i < constraint_->num_residuals(); ++i) {
    if (!std::isfinite(c[i])) continue;
    lambda_[i] += rho * c[i];
    if (types[i] == RowType::kInequality) lambda_[i] = std::max(0.0, lambda_[i]);
  }
}

void AugmentedLagrangianResidual::ResetMultipliers() { std::fill(lambda_.begin(), lambda_.end(), 0.0); }

}  // namespace vertebra
