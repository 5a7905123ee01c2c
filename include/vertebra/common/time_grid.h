// The one definition of time instants in a plan.
//
// Every time a plan uses (spline knots, phase boundaries, collocation and
// force points, output rows, dense-check samples) is a canonical time: a
// double that is either off the tick grid or exactly n / kTicksPerSecond
// (correctly rounded division of two integers). Two computations of the same
// instant, e.g. 3 * 0.1 = 0.30000000000000004, 30 / 100.0 = 0.3 and the
// cumulative sum 0.1 + 0.1 + 0.1, all canonicalize to the same double, so a
// knot, a phase switch and a CSV row at "0.3 s" compare equal.
//
// Gait phase boundaries are rounded to the tick grid when a schedule is made
// (gait.h), so every phase switch is on the grid.
//
// Side: at a time where a piecewise function (spline piece, contact phase)
// switches, kAfter selects the later piece (the right-hand limit; the
// default everywhere) and kBefore the earlier one (the left-hand limit).
// Away from switches the two agree.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace vertebra {

constexpr std::int64_t kTicksPerSecond = 10000;  // tick = 0.1 ms
constexpr double kTickSeconds = 1.0 / kTicksPerSecond;
// A time closer than this to a tick is that tick [s].
constexpr double kTickSnap = 1e-9;

enum class Side { kAfter, kBefore };

// n ticks as seconds, correctly rounded.
inline double TickTime(std::int64_t n) { return static_cast<double>(n) / static_cast<double>(kTicksPerSecond); }

// Nearest tick of t [s] (t finite and |t| < 9e14 s).
inline std::int64_t NearestTick(double t) { return std::llround(t * static_cast<double>(kTicksPerSecond)); }

// Whether t is within kTickSnap of a tick.
inline bool IsOnTickGrid(double t) { return std::abs(t - TickTime(NearestTick(t))) < kTickSnap; }

// t itself, or the exact tick time when t is within kTickSnap of a tick.
inline double CanonicalTime(double t) {
  if (!std::isfinite(t) || std::abs(t) > 1e12) return t;
  const double g = TickTime(NearestTick(t));
  return std::abs(t - g) < kTickSnap ? g : t;
}

// Sample times 0, dt, 2 dt, ... and T itself (a multiple closer than 1e-9 s
// to T is replaced by T), canonical.
inline std::vector<double> UniformSampleTimes(double dt, double T) {
  std::vector<double> t;
  for (int k = 0;; ++k) {
    const double tk = CanonicalTime(k * dt);
    if (tk > T - 1e-9) break;
    t.push_back(tk);
  }
  t.push_back(CanonicalTime(T));
  return t;
}

}  // namespace vertebra
