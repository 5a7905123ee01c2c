// Test helper: counts global operator new calls so a test can assert that an evaluation
// path does not allocate. Include from exactly one translation unit per test binary.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

namespace vertebra::test {
inline std::atomic<long> g_allocations{0};
inline long Allocations() { return g_allocations.load(); }
}  // namespace vertebra::test

void* operator new(std::size_t n) {
  ++vertebra::test::g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
