// The contact schedule of one foot: alternating stance (contact) and swing phases
// starting at t = 0 [s]. Phase i is in contact iff (i is even) == first_in_contact.
// Produced by the gait schedule (problem/gait.h), consumed by the phase-based splines.
#pragma once

#include <string>
#include <vector>

#include "vertebra/common/status.h"

namespace vertebra {

struct ContactPhases {
  bool first_in_contact = true;  // phase 0 is a stance phase
  std::vector<double> durations; // [s], each finite and > 0; they sum to the horizon T

  int num_phases() const { return static_cast<int>(durations.size()); }
  bool InContact(int phase) const { return first_in_contact == (phase % 2 == 0); }
  double StartTime(int phase) const;   // sum of the durations before `phase` [s]
  double TotalDuration() const;        // sum of all durations [s]

  // Phase containing t, t clamped to [0, T]. A boundary belongs to the later phase,
  // except t = T which belongs to the last phase. O(num_phases), no allocation.
  int PhaseAt(double t) const;

  // Non-empty, every duration finite and > 0. Errors read "<context>.durations[i] = v, ...".
  Status Validate(const std::string& context) const;
};

}  // namespace vertebra
