// The whole-plan IK service (idl/vertebra_msgs/srv/JointTrajectory.srv): plan.json -> joint
// trajectory, computed exactly as `vertebra-ik --plan` computes it
// (PlanToJoints, include/vertebra/ik/plan_to_joints.h).
//
//   vertebra/joint_trajectory  JointTrajectory_Request_ -> JointTrajectory_Response_  (JointTrajectoryService)
//
// Joint data in the reply is sample-major: q[k * J + j] is joint j
// (joint_names order) at sample k, contact[k * 4 + f] foot f at sample k.
#pragma once

#include <cstddef>
#include <map>
#include <string>

#include "vertebra_msgs/srv/JointTrajectoryPubSubTypes.h"
#include "vertebra/common/limits.h"
#include "vertebra/ik/plan_to_joints.h"
#include "vertebra/model/robot_model.h"
#include "vertebra/service/client.h"
#include "vertebra/service/server.h"

namespace vertebra::service {

struct JointTrajectoryService {
  using Request = vertebra_msgs::srv::JointTrajectory_Request;
  using Response = vertebra_msgs::srv::JointTrajectory_Response;
  using RequestPubSubType = vertebra_msgs::srv::JointTrajectory_RequestPubSubType;
  using ResponsePubSubType = vertebra_msgs::srv::JointTrajectory_ResponsePubSubType;
  static constexpr const char* kName = "vertebra/joint_trajectory";
};

// JointTrajectory_Response_.code uses the PlanCode values (plan_service.h):
// 0 ok, 1 internal, 2 bad request, 3 converted but beyond the robot's limits
// (some foot not reached at some sample: unreachable or held at a joint limit;
// or a joint position, velocity or full-body torque beyond its URDF limit:
// summary.joint_limits, the message is vertebra-ik's one-line verdict),
// 5 busy (shutting down).
// "success", "internal_error", "bad_request", "beyond_limits", "busy".
const char* JointTrajectoryCodeName(int32_t code);

// Defaults a 0 in the request selects (vertebra-ik's defaults).
inline constexpr double kDefaultJointTrajectoryRateHz = 1000.0;   // [Hz]
inline constexpr double kDefaultCollocationDt = 0.1;              // [s] when the plan names none
inline constexpr double kDefaultSingularSigmaMin = 0.04;          // [m/rad]
inline constexpr double kDefaultSingularCondition = 100.0;        // [-]

// Limits a server enforces (beyond them: code 2 naming the field).
//  - plan_json at most 16 MiB (a 60 s plan at the default discretization is
//    well under 1 MiB).
//  - rate_hz at most 10^5 Hz.
//  - collocation_dt, if given, at least 1 ms (the planner's own minimum).
//  - the reply: at most 2 * 10^5 samples, and at most 4 * 10^6 joint values
//    N * J * 4 (q, qd, qdd, tau), i.e. 32 MB of doubles; with t, contact and the
//    summary a reply stays below ~34 MB. For a 14-joint robot that is 71 s at
//    1 kHz (plans are at most 60 s long). A request beyond either is refused
//    with error_field "rate_hz" before anything is converted.
// The shared limits (vertebra-ik applies the same ones), plus the reply's own.
inline constexpr size_t kMaxPlanJsonBytes = limits::kMaxPlanJsonBytes;
inline constexpr double kMaxJointTrajectoryRateHz = limits::kMaxIkRate;
inline constexpr double kMinCollocationDt = limits::kMinCollocationDt;
inline constexpr size_t kMaxJointTrajectorySamples = static_cast<size_t>(limits::kMaxSamples);
inline constexpr size_t kMaxJointTrajectoryValues = 4000000;  // reply: samples * joints * 4

// A request for `plan_json` with vertebra-ik's defaults: rate_hz (default
// 1000 Hz), collocation_dt 0 (the plan's), sigma_min 0.04, condition_max 100,
// model_accuracy on, robot empty (the plan's). Set other fields on the result.
JointTrajectoryService::Request MakeJointTrajectoryRequest(std::string plan_json,
                                                           double rate_hz = kDefaultJointTrajectoryRateHz);

// The server side: validates every field of `request` (finiteness and ranges
// of the options, robot id, plan_json size, JSON syntax and every plan field,
// the plan's robot against `request.robot()` and the loaded `robots`, the
// reply size), converts with PlanToJoints and fills `response` (code,
// error_field, message always; joint data and summary_json for codes 0 and 3).
// Returns the reply header's status: Ok for codes 0 and 3, InvalidArgument for
// code 2, Internal for code 1. `*robot` (if not null) gets the robot id used
// (empty when the request was rejected before one was chosen). `threads`:
// PlanToJointsOptions::threads (the output is the same for any count).
Status ConvertJointTrajectoryRequest(const std::map<std::string, RobotModelPtr>& robots,
                                     const JointTrajectoryService::Request& request,
                                     JointTrajectoryService::Response* response, std::string* robot = nullptr,
                                     int threads = 1);

// The client side: the JointTrajectory of a code 0 / 3 reply (joint_names,
// leg_joint_feet, t, q, qd, qdd, tau, contact; summary parsed from
// summary_json). Errors name the reply field whose size or content is wrong.
Result<JointTrajectory> JointTrajectoryFromResponse(const JointTrajectoryService::Response& response);

}  // namespace vertebra::service
