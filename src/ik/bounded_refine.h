// Internal: bounded least-squares polish of a leg IK answer.
#pragma once

#include "vertebra/model/leg_chain.h"

namespace vertebra {
namespace internal {

struct RefineReport {
  double distance = 0.0;  // [m] |FK(q) - target| at the returned q
  bool at_bound = false;  // some joint is held at a bound that blocks descent
  int iterations = 0;
};

// Minimises 0.5 |FK(q) - target_S|^2 over lower <= q <= upper by projected
// Levenberg-Marquardt with an active set, starting from q (clamped first).
// Stops when the distance is <= tolerance [m], the step or projected gradient
// vanishes, or after max_iterations. Fixed-capacity storage: no allocation.
RefineReport RefineBounded(const LegKinematics& kin, const Vec3& target_S, const LegVector& lower,
                           const LegVector& upper, int max_iterations, double tolerance,
                           LegVector* q);

// Deterministic start points for multi-start solves: s = 0 is the nominal
// posture, s = 1 the middle of the limits, s = 2 .. 2 + 2^min(n,4) - 1 the
// corners of the box at 1/4 and 3/4 of every joint range (nominal +- 0.5 rad
// where a range is infinite).
int NumRangeStarts(int n);
void RangeStart(int s, const LegVector& nominal, const LegVector& lower, const LegVector& upper,
                LegVector* x);

}  // namespace internal
}  // namespace vertebra
