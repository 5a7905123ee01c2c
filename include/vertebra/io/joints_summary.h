// The JSON summary of a joint trajectory (joints_schema.md next to
// include/vertebra/ik/plan_to_joints.h): the blocks computed from the stored
// trajectory and the robot's limits alone, and the verdict read back from a
// summary. The per-sample IK and model-accuracy statistics are gathered
// during the conversion (src/ik/plan_statistics.h) and added there.
#pragma once

#include <array>
#include <string>

#include <nlohmann/json.hpp>

#include "vertebra/io/joint_trajectory.h"
#include "vertebra/model/robot_model.h"

namespace vertebra {

// {"LF": a[0], "RF": a[1], ...}.
nlohmann::json PerFootJson(const std::array<int, kNumFeet>& a);

// max_joint_velocity, max_joint_acceleration, position_limits,
// velocity_limits, torque (full-body) and torque_quasi_static.
nlohmann::json JointTrajectoryChecks(const RobotModel& model, const JointTrajectory& joints);

// The feet the IK could not reach: how many samples, and the farthest target.
struct FootReach {
  int unreachable_samples = 0;
  int worst_foot = 0;
  double worst_distance = -1.0;  // [m] IK distance of the farthest target
  double worst_t = 0.0;          // [s]
};

// The "joint_limits" block: worst ratio to its limit per family, verdict and
// one-line message.
nlohmann::json JointLimitsJson(const RobotModel& model, const JointTrajectory& joints, const FootReach& reach);

// The verdict of a summary (its "joint_limits" block): within every joint
// position, velocity and effort limit (full-body torques) with every foot
// within its leg's reach, and otherwise the one-line message, e.g.
//   joint limit exceeded: lf_hfe torque -494.2 N m beyond effort 45 N m at t = 1.234 s
struct JointLimitVerdict {
  bool within = true;
  std::string message;
};
JointLimitVerdict JointLimitVerdictOf(const nlohmann::json& summary);

}  // namespace vertebra
