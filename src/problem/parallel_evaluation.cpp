#include "vertebra/problem/parallel_evaluation.h"

#include <atomic>
#include <thread>

#include "vertebra/problem/augmented_lagrangian.h"

namespace vertebra {

void ParallelConstraintEvaluator::ParallelFor(int n, const std::function<void(int)>& fn) const {
  constexpr int kChunk = 32;
  std::atomic<int> next{0};
  auto work = [&]() {
    for (;;) {
      const int begin = next.fetch_add(kChunk);
      if (begin >= n) return;
      const int end = begin + kChunk < n ? begin + kChunk : n;
      for (int i = begin; i < end; ++i) fn(i);
    }
  };
  const int extra = threads_ > 1 && n > kChunk ? threads_ - 1 : 0;
  std::vector<std::thread> pool;
  pool.reserve(extra);
  for (int k = 0; k < extra; ++k) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
}

void ParallelConstraintEvaluator::PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) {
  if (valid_ && !new_evaluation_point && (jacobians_cached_ || !evaluate_jacobians)) return;
  ++generation_;
  const std::vector<AugmentedLagrangianResidual*>& blocks = *blocks_;
  const std::uint64_t gen = generation_;
  ParallelFor(static_cast<int>(blocks.size()), [&](int i) { blocks[i]->FillCache(gen, evaluate_jacobians); });
  valid_ = true;
  jacobians_cached_ = evaluate_jacobians;
}

}  // namespace vertebra
