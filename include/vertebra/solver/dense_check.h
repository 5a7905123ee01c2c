// Re-check of a plan between constraint points, at the output sample rate
// (reported, not part of success): dynamics as maximum and RMS base
// acceleration error (section 6-4), terrain penetration, the true friction
// cone, and the range of motion.
#pragma once

#include "vertebra/problem/planning_problem.h"

namespace vertebra {

struct DenseCheck {
  double rate_hz = 0.0;
  int samples = 0;
  double dynamics_linear_max = 0.0, dynamics_linear_rms = 0.0;    // [m/s^2]
  double dynamics_angular_max = 0.0, dynamics_angular_rms = 0.0;  // [rad/s^2]
  double terrain_penetration_max = 0.0;  // [m] swing foot below the terrain (>= 0)
  double stance_height_error_max = 0.0;  // [m] |p_z - h| in stance
  double friction_excess_max = 0.0;      // [N] max(|f_t| - mu f_n) over stance samples (<= 0 inside the cone)
  double normal_force_min = 0.0;         // [N] smallest f.n over stance samples
  double range_of_motion_max = 0.0;      // [m] largest box violation
};

DenseCheck CheckBetweenPoints(const PlanningProblem& problem, double rate_hz);

}  // namespace vertebra
