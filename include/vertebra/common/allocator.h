// Heap settings for a process that plans (glibc malloc).
//
// Every augmented-Lagrangian outer iteration runs one ceres::Solve, which builds
// its program, Jacobian and factorization workspaces (megabytes each) and frees
// them on return. With glibc's defaults such blocks come from mmap or are
// trimmed off the heap when freed, so the next outer iteration page-faults
// the same memory in again. TuneAllocatorForPlanning keeps them in the heap:
//   M_MMAP_THRESHOLD 32 MiB   blocks below it come from the heap (not mmap);
//   M_TRIM_THRESHOLD 512 MiB  free memory at the heap top is returned above it;
//   M_TOP_PAD        64 MiB   extra heap requested per growth.
// The resident size stays the peak of the largest problem solved (82 MB for the
// headline, unchanged). Measured (2026-12-25, AMD EPYC 2 vCPU, vertebra-solve of
// the headline bound 4 m / 3 s, one thread, five runs alternated with and
// without, the same plan): median solve 2.620 s against 2.827 s (-7.3 %).
//
// Process-wide, so called by the tools' main() (vertebra-solve, -server, -bench,
// -mpc, -ik), not by the library; an embedding process (a ROS 2 node) can call
// it once at start. Returns false, changing nothing, without glibc malloc or
// under a sanitizer's allocator.
#pragma once

namespace vertebra {

bool TuneAllocatorForPlanning();

}  // namespace vertebra
