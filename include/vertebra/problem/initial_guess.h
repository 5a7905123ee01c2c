// The initial guess of a plan (config/problems/README.md, "Initial guess"):
//  - base: from rest at the start pose to rest at the goal; the base
//    accelerates uniformly during the initial all-feet stance, moves at
//    constant speed through the gait cycles and decelerates in the final
//    stance; height = terrain under the base + nominal height h0; level,
//    facing the heading (the last node takes goal.yaw if given).
//  - torso joints at their nominal positions, at rest.
//  - feet: each stance at the nominal foothold (nominal posture, rotated by
//    the heading) under the guessed base pose at the stance's mid time (the
//    first stance: under the start pose), moved along the heading by the
//    foothold search below, z on the terrain; swing nodes interpolate
//    linearly between the neighbouring stances with a parabolic lift of
//    kSwingLiftFraction h0.
//  - forces: the robot's weight shared among the feet in contact at t.
//
// Foothold search: from the nominal foothold, the nearest point along the
// heading, in steps of kFootholdSearchStep alternately behind and ahead, up
// to kFootholdSearchSteps steps, where the ground slope is below
// max_stance_slope / 2 and the ground is within the leg's range-of-motion
// half height of the ground under the base; the nominal foothold if none is.
#pragma once

#include <Eigen/Core>

#include "vertebra/common/spatial.h"
#include "vertebra/model/robot_model.h"
#include "vertebra/problem/gait.h"
#include "vertebra/problem/problem_config.h"
#include "vertebra/problem/trajectory.h"
#include "vertebra/terrain/terrain.h"

namespace vertebra {

constexpr double kSwingLiftFraction = 0.25;  // swing apex above the straight line, in units of h0
constexpr double kFootholdSearchStep = 0.01; // [m]
constexpr int kFootholdSearchSteps = 40;

// What the guess is made from (all owned by the caller, PlanningProblem::Build).
struct InitialGuessInputs {
  const RobotModel* model = nullptr;
  const ProblemConfig* config = nullptr;
  const Terrain* terrain = nullptr;
  const GaitSchedule* schedule = nullptr;
  Vec3 start = Vec3::Zero(), goal = Vec3::Zero();     // base positions [m] in I
  double heading = 0.0;                               // yaw [rad]
  Eigen::Vector2d forward_B = Eigen::Vector2d::UnitX();  // robot's forward axis in B (xy)
};

// The guessed base position r_IB(t) [m] (and its velocity [m/s] if not null).
Vec3 GuessBasePosition(const InitialGuessInputs& in, double t, Vec3* velocity);

// Sets every node of `trajectory` (boundary values included) to the guess.
void SetInitialGuess(const InitialGuessInputs& in, Trajectory* trajectory);

}  // namespace vertebra
