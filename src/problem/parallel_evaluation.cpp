#include "vertebra/problem/parallel_evaluation.h"

#include "vertebra/problem/augmented_lagrangian.h"

namespace vertebra {

namespace {
constexpr int kChunk = 32;
}  // namespace

ParallelConstraintEvaluator::~ParallelConstraintEvaluator() { StopPool(); }

void ParallelConstraintEvaluator::set_threads(int threads) {
  const int t = threads < 1 ? 1 : threads;
  if (t != threads_) StopPool();
  threads_ = t;
}

void ParallelConstraintEvaluator::StopPool() const {
  {
    std::lock_guard<std::mutex> lock(pool_.mutex);
    pool_.stop = true;
  }
  pool_.wake.notify_all();
  for (std::thread& t : pool_.workers) t.join();
  pool_.workers.clear();
  pool_.stop = false;
}

void ParallelConstraintEvaluator::RunChunks(const std::function<void(int)>& fn, int n) const {
  for (;;) {
    const int begin = pool_.next.fetch_add(kChunk);
    if (begin >= n) return;
    const int end = begin + kChunk < n ? begin + kChunk : n;
    for (int i = begin; i < end; ++i) fn(i);
  }
}

void ParallelConstraintEvaluator::ParallelFor(int n, const std::function<void(int)>& fn) const {
  if (threads_ <= 1 || n <= kChunk) {
    for (int i = 0; i < n; ++i) fn(i);
    return;
  }
  Pool& p = pool_;
  if (p.workers.empty()) {
    for (int k = 0; k + 1 < threads_; ++k) {
      p.workers.emplace_back([&p, this] {
        std::uint64_t seen = 0;
        for (;;) {
          std::unique_lock<std::mutex> lock(p.mutex);
          p.wake.wait(lock, [&] { return p.stop || p.job != seen; });
          if (p.stop) return;
          seen = p.job;
          const std::function<void(int)>* f = p.fn;
          const int count = p.n;
          lock.unlock();
          RunChunks(*f, count);
          lock.lock();
          if (--p.busy == 0) p.done.notify_one();
        }
      });
    }
  }
  {
    std::lock_guard<std::mutex> lock(p.mutex);
    p.fn = &fn;
    p.n = n;
    p.next.store(0);
    p.busy = static_cast<int>(p.workers.size());
    ++p.job;
  }
  p.wake.notify_all();
  RunChunks(fn, n);
  std::unique_lock<std::mutex> lock(p.mutex);
  p.done.wait(lock, [&] { return p.busy == 0; });
}

void ParallelConstraintEvaluator::PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) {
  if (valid_ && !new_evaluation_point && (jacobians_cached_ || !evaluate_jacobians)) return;
  // The Jacobian of the point whose residuals were just cached (an accepted step).
  const bool same_point = valid_ && !new_evaluation_point;
  ++generation_;
  const std::vector<AugmentedLagrangianResidual*>& blocks = *blocks_;
  const std::uint64_t gen = generation_;
  ParallelFor(static_cast<int>(blocks.size()),
              [&](int i) { blocks[i]->FillCache(gen, evaluate_jacobians, same_point); });
  valid_ = true;
  jacobians_cached_ = evaluate_jacobians;
}

}  // namespace vertebra
