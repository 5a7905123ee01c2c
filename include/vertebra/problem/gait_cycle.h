// Gait timing rules applied before a problem is assembled
// (config/problems/README.md, "Gait cycle rule" and "Feasibility"):
//
// Speed-adaptive cycle (config.cycle_rule == "speed_adaptive"): with
//   v    = D / (T - (T_is + T_fs) / 2)   cruise speed [m/s]; D the distance to
//        the goal [m], T the horizon, T_is / T_fs the initial / final stance [s],
//   T_st = the longest contiguous stance of any foot over two cycles [s],
//   L    = the shortest range-of-motion box length along x, 2 half_extents.x [m],
//   f    = config.cycle_box_fraction,
// every duration of the gait is multiplied by
//   s = max(kMinCycleScale, f L / (v T_st))   when v T_st > f L, else s = 1,
// so that a planted foot does not travel more than f L relative to the base.
// The stand gait and cycle_rule == "fixed" keep s = 1.
//
// Froude bound: a request whose average speed |goal - start|_xy / T exceeds
// sqrt(kMaxFroude g h0) (h0 the nominal base height) is infeasible.
#pragma once

#include <vector>

#include "vertebra/common/status.h"
#include "vertebra/model/robot_model.h"
#include "vertebra/problem/gait.h"
#include "vertebra/problem/problem_config.h"

namespace vertebra {

constexpr double kMinCycleScale = 0.3;  // floor of the speed-adaptive scale s
constexpr double kMaxFroude = 10.0;     // v^2 / (g h0); fast gallops of quadrupeds stay below it

// Longest contiguous stance [s] of any foot over two repetitions of `cycle`
// (a stance may wrap around the cycle's end).
double LongestStance(const std::vector<GaitSegment>& cycle);

// The scale s of the speed-adaptive rule above (1 when no scaling is needed).
// stance: T_st [s]; box_length: L [m]; speed: v [m/s]; box_fraction: f.
double SpeedAdaptiveCycleScale(double stance, double box_length, double speed, double box_fraction);

// Applies config.cycle_rule to `library` for `gait` (durations of that gait
// scaled by s) and returns s.
double ApplyCycleRule(const ProblemConfig& config, const RobotModel& model, GaitType gait, GaitLibrary* library);

// The Froude bound sqrt(kMaxFroude g h0) [m/s] for nominal base height h0 [m].
double FroudeSpeedLimit(double h0);

// FailedPrecondition ("infeasible: the average speed ...") when
// distance_xy / duration exceeds FroudeSpeedLimit(h0).
Status CheckFroudeBound(double distance_xy, double duration, double h0);

}  // namespace vertebra
