// Heap settings for a process that plans (glibc malloc).
//
// Every augmented-Lagrangian outer iteration runs one ceres::Solve, which builds
// its program, Jacobian and factorization workspaces (megabytes each) and frees
// them on return. With glibc's defaults such blocks come from mmap or are
// trimmed off the heap when freed, so a fresh process faults them in again until
// malloc's adaptive mmap threshold has grown past them. TuneAllocatorForPlanning
// keeps them in the heap from the start:
//   M_MMAP_THRESHOLD 32 MiB   blocks below it come from the heap (not mmap);
//   M_TRIM_THRESHOLD 512 MiB  free memory at the heap top is returned above it;
//   M_TOP_PAD        64 MiB   extra heap requested per growth.
// The resident size stays the peak of the largest problem solved. Measured
// (config/problems/README.md, "The heap between outer iterations"): a one-shot
// vertebra-solve of the headline 0.913x the time, resident set 1.004x, the same
// plan; inside a long-running vertebra-bench no measurable change.
//
// Process-wide, so called by the tools' main() (vertebra-solve, -server, -bench,
// -mpc, -ik), not by the library; an embedding process (a ROS 2 node) can call
// it once at start. Returns false, changing nothing, without glibc malloc or
// under a sanitizer's allocator.
#pragma once

namespace vertebra {

bool TuneAllocatorForPlanning();

}  // namespace vertebra
