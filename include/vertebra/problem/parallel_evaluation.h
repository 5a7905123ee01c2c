// Thread-count-independent parallel evaluation of the constraint blocks.
//
// Ceres' own multi-threaded evaluator sums the cost and gradient in per-thread
// partial sums, so the last bits of the cost, and through the trust-region
// ratio the whole iterate sequence, depend on the number of threads. Instead,
// Ceres runs with one thread and this callback evaluates every constraint
// block (the augmented-Lagrangian residual, its value and Jacobian) on
// `threads` threads before each evaluation Ceres makes. Each block's result
// depends only on the block, never on which thread computed it, and Ceres then
// copies the cached results in a fixed order: the plan is the same, bit for
// bit, for any thread count.
//
// Ceres guarantees that the user's parameter blocks hold the evaluation point
// when PrepareForEvaluation is called; a residual block reads the cache only
// for the generation it was filled in (AugmentedLagrangianResidual::Evaluate),
// and evaluates directly otherwise (tests, multiplier updates, violations).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <ceres/evaluation_callback.h>

namespace vertebra {

class AugmentedLagrangianResidual;

class ParallelConstraintEvaluator final : public ceres::EvaluationCallback {
 public:
  // `blocks` is the problem's list; it may grow until the first evaluation.
  explicit ParallelConstraintEvaluator(const std::vector<AugmentedLagrangianResidual*>* blocks)
      : blocks_(blocks) {}
  void set_threads(int threads) { threads_ = threads < 1 ? 1 : threads; }
  int threads() const { return threads_; }
  // Drops every cached result (the penalties or multipliers changed, or the
  // parameters are about to be read or written outside a Ceres evaluation).
  void Invalidate() { valid_ = false; }
  // Cached results are valid for blocks filled in this generation.
  bool valid() const { return valid_; }
  std::uint64_t generation() const { return generation_; }

  void PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) override;

  // fn(i) for i in [0, n) on threads() threads, in chunks; fn must write only
  // to slots of its own i, so the result does not depend on the thread count.
  void ParallelFor(int n, const std::function<void(int)>& fn) const;

 private:
  const std::vector<AugmentedLagrangianResidual*>* blocks_;
  int threads_ = 1;
  std::uint64_t generation_ = 0;
  bool valid_ = false;
  bool jacobians_cached_ = false;
};

}  // namespace vertebra
