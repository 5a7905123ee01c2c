// Test helper, the one allocation counter of the tests: counts heap
// allocations so a test can assert that an evaluation path does not allocate.
// Include from exactly ONE translation unit per test binary (it replaces
// global allocation functions).
//
// - Normal builds interpose malloc / calloc / realloc (glibc: forwarding to
//   __libc_*), so every heap allocation in the process is seen: operator new,
//   Eigen's aligned_malloc, std containers, C libraries.
// - AddressSanitizer builds (tools/fuzz-and-sanitize.sh) own malloc; there
//   the global operator new / delete are replaced instead.
//
// Two ways to read it:
//   test::Allocations()          every thread's allocations so far;
//   test::AllocationCounter c;   allocations of this thread while `c` lives
//                                (c.count()), so idle library threads (Ceres'
//                                pool) do not count.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define VERTEBRA_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VERTEBRA_TEST_ASAN 1
#endif
#endif

namespace vertebra::test {

inline std::atomic<long> g_allocations{0};
inline thread_local bool t_window_open = false;
inline thread_local long t_window_allocations = 0;

inline void CountAllocation() {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (t_window_open) ++t_window_allocations;
}

inline long Allocations() { return g_allocations.load(); }

class AllocationCounter {
 public:
  AllocationCounter() {
    t_window_allocations = 0;
    t_window_open = true;
  }
  ~AllocationCounter() { t_window_open = false; }
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  long count() const { return t_window_allocations; }
};

}  // namespace vertebra::test

#ifdef VERTEBRA_TEST_ASAN
void* operator new(std::size_t n) {
  vertebra::test::CountAllocation();
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#else
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);

void* malloc(std::size_t size) {
  vertebra::test::CountAllocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  vertebra::test::CountAllocation();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  vertebra::test::CountAllocation();
  return __libc_realloc(p, size);
}
}
#endif
