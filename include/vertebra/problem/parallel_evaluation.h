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

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include <ceres/evaluation_callback.h>

namespace vertebra {

class AugmentedLagrangianResidual;

class ParallelConstraintEvaluator final : public ceres::EvaluationCallback {
 public:
  // `blocks` is the problem's list; it may grow until the first evaluation.
  explicit ParallelConstraintEvaluator(const std::vector<AugmentedLagrangianResidual*>* blocks)
      : blocks_(blocks) {}
  ~ParallelConstraintEvaluator() override;
  ParallelConstraintEvaluator(const ParallelConstraintEvaluator&) = delete;
  ParallelConstraintEvaluator& operator=(const ParallelConstraintEvaluator&) = delete;
  // Workers are started on the first ParallelFor that needs them and kept
  // until the thread count changes or the evaluator is destroyed (a solve makes
  // thousands of parallel loops; starting threads for each cost about 10 % of
  // an iteration).
  void set_threads(int threads);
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
  // Not reentrant: one ParallelFor at a time per evaluator.
  void ParallelFor(int n, const std::function<void(int)>& fn) const;

 private:
  // A pool of threads() - 1 workers that join the calling thread on each ParallelFor.
  struct Pool {
    std::vector<std::thread> workers;
    std::mutex mutex;
    std::condition_variable wake, done;
    const std::function<void(int)>* fn = nullptr;  // the loop being run
    int n = 0;
    std::atomic<int> next{0};
    std::uint64_t job = 0;  // incremented per loop; workers run each job once
    int busy = 0;           // workers still inside the current job
    bool stop = false;
  };
  void StopPool() const;
  void RunChunks(const std::function<void(int)>& fn, int n) const;
  mutable Pool pool_;

  const std::vector<AugmentedLagrangianResidual*>* blocks_;
  int threads_ = 1;
  std::uint64_t generation_ = 0;
  bool valid_ = false;
  bool jacobians_cached_ = false;
};

}  // namespace vertebra
