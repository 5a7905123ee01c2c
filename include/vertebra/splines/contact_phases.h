// The contact schedule of one foot: alternating stance (contact) and swing phases
// starting at t = 0 [s]. Phase i is in contact iff (i is even) == first_in_contact.
// Produced by the gait schedule (problem/gait.h), consumed by the phase-based splines.
#pragma once

#include <string>
#include <vector>

#include "vertebra/common/status.h"
#include "vertebra/common/time_grid.h"

namespace vertebra {

struct ContactPhases {
  bool first_in_contact = true;  // phase 0 is a stance phase
  std::vector<double> durations; // [s], each finite and > 0; they sum to the horizon T

  int num_phases() const { return static_cast<int>(durations.size()); }
  bool InContact(int phase) const { return first_in_contact == (phase % 2 == 0); }
  // Sum of the durations before `phase` [s], as a canonical time (time_grid.h): the
  // one value of that boundary that every spline, constraint and sample uses.
  double StartTime(int phase) const;
  double TotalDuration() const;        // sum of all durations [s], canonical

  // Phase containing t, t clamped to [0, T]. With Side::kAfter a boundary belongs to
  // the later phase, except t = T which belongs to the last phase; with kBefore it
  // belongs to the earlier phase, except t = 0 which belongs to phase 0.
  // O(num_phases), no allocation.
  int PhaseAt(double t, Side side = Side::kAfter) const;

  // Non-empty, every duration finite and > 0. Errors read "<context>.durations[i] = v, ...".
  Status Validate(const std::string& context) const;
};

}  // namespace vertebra
