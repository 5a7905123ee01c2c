// Powell-Hestenes-Rockafellar augmented Lagrangian form of a Constraint.
//
//   equality   e = sqrt(rho) * (c + lambda / rho)
//   inequality e = sqrt(rho) * max(0, c + lambda / rho)
//
// so that 1/2 |e|^2 is the PHR term up to a constant. lambda (per row) lives
// in this object; rho (per family) is read from the solver's array, so one
// ceres::Problem serves every outer iteration. After each inner solve:
//   lambda <- lambda + rho c (equalities),  lambda <- max(0, lambda + rho c).
//
// Slots: an inequality-only block of n rows hands Ceres fewer rows than it has
// (Constraint::AugmentedLagrangianSlots, ceil(n / 2)). Its active rows (e_i > 0)
// fill the slots in row order, the rest are zero; if more rows are active than
// there are slots, the last slot holds sqrt(sum of the remaining e_i^2) with
// Jacobian sum (e_i / that) de_i. 1/2 |e|^2 and its gradient are the PHR form's
// either way, and so is the Gauss-Newton matrix J^T J while at most as many rows
// as slots are active (at most one side of a lower/upper pair is). Ceres forms J^T J
// over every row of the structure, zero or not, so the inactive rows cost time
// there: with the slots the headline's problem has 13 107 rows instead of 22 558.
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
  // `same_point`: the previous fill (generation - 1) was at these very parameter
  // values, multipliers and penalties (Ceres asks for the Jacobian of a point whose
  // cost it has just evaluated: every accepted step). A residual-first block then
  // knows which rows are active from that fill: with none it has nothing to compute
  // (its cached residuals are the zeros it holds), otherwise it evaluates with the
  // Jacobian straight away. The result is the same, bit for bit, as evaluating afresh.
  void FillCache(std::uint64_t generation, bool with_jacobians, bool same_point = false);

 private:
  // With `zero_jacobian`, a block with no active row (residual first) leaves the
  // Jacobian untouched and sets *zero_jacobian instead of writing zeros.
  // `activity` (FillCache only): on input with known = true, the active rows of a
  // residual-only evaluation at the same point (the residual-first evaluation is then
  // skipped); on output, those of this evaluation.
  struct Activity {
    bool known = false;
    bool any = false;
    std::uint64_t rows = 0;  // bit i: row i active (slot path, at most 64 rows)
  };
  bool Compute(double const* const* parameters, double* residuals, double** jacobians,
               bool* zero_jacobian = nullptr, Activity* activity = nullptr) const;
  // One slot per row (equality or mixed blocks, or a block with as many slots as rows).
  bool ComputeRows(double const* const* parameters, double* residuals, double** jacobians,
                   bool* zero_jacobian, Activity* activity) const;

  std::unique_ptr<Constraint> constraint_;
  const double* rho_;
  std::vector<double> lambda_;
  const ParallelConstraintEvaluator* evaluator_ = nullptr;
  std::uint64_t cache_generation_ = 0;
  bool cache_has_jacobians_ = false;
  bool cache_jacobian_zero_ = false;  // the cached Jacobian is all zero (not stored)
  Activity cache_activity_;           // of the cached evaluation
  std::vector<double> cache_residuals_;
  std::vector<std::vector<double>> cache_jacobians_;  // per parameter block, row-major
  std::vector<double*> cache_jacobian_ptrs_;
};

}  // namespace vertebra
