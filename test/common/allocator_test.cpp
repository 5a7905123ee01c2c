// TuneAllocatorForPlanning (common/allocator.h): a freed block of a solver's size
// stays in the heap instead of going back to the kernel. ctest runs every test case
// in a process of its own (gtest_discover_tests), so the process starts on glibc's
// defaults, under which the same block would be mmapped and unmapped.
#include <cstring>
#include <memory>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <gtest/gtest.h>

#include "vertebra/common/allocator.h"

namespace vertebra {
namespace {

TEST(Allocator, FreedSolverSizedBlocksStayInTheHeap) {
  if (!TuneAllocatorForPlanning()) GTEST_SKIP() << "not glibc malloc (or a sanitizer's allocator)";
#if defined(__GLIBC__)
  constexpr std::size_t kBytes = 16u << 20;  // above glibc's default mmap threshold (128 KiB .. 32 MiB)
  const std::size_t mmapped_before = mallinfo2().hblkhd;
  {
    std::unique_ptr<char[]> block(new char[kBytes]);
    std::memset(block.get(), 1, kBytes);
    EXPECT_EQ(mallinfo2().hblkhd, mmapped_before) << "the block was mmapped, not taken from the heap";
  }
  EXPECT_GE(mallinfo2().fordblks, kBytes) << "the freed block left the heap (trimmed)";
#endif
}

}  // namespace
}  // namespace vertebra
