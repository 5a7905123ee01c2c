// The planner's DDS services (idl/vertebra_msgs/srv/Plan.srv, Cancel.srv): traits for ServiceServer /
// ServiceClient, the conversions between ProblemConfig and Plan_Request_, and
// the size limits a server enforces on requests.
//
//   vertebra/plan   Plan_Request_ -> Plan_Response_   (PlanService)
//   vertebra/cancel Cancel_Request_ -> Cancel_Response_ (CancelService)
//   rt/vertebra/plan_progress  PlanProgress_ (kPlanProgressTopic)
#pragma once

#include <array>
#include <string>

#include "vertebra_msgs/msg/PlanProgressPubSubTypes.h"
#include "vertebra_msgs/srv/CancelPubSubTypes.h"
#include "vertebra_msgs/srv/PlanPubSubTypes.h"
#include "vertebra_msgs/action/PlanPubSubTypes.h"
#include "action_msgs/srv/CancelGoalPubSubTypes.h"
#include "action_msgs/msg/GoalStatusArrayPubSubTypes.h"
#include "vertebra/common/limits.h"
#include "vertebra/problem/problem_config.h"
#include "vertebra/service/client.h"
#include "vertebra/service/server.h"

namespace vertebra::service {

struct PlanService {
  using Request = vertebra_msgs::srv::Plan_Request;
  using Response = vertebra_msgs::srv::Plan_Response;
  using RequestPubSubType = vertebra_msgs::srv::Plan_RequestPubSubType;
  using ResponsePubSubType = vertebra_msgs::srv::Plan_ResponsePubSubType;
  static constexpr const char* kName = "vertebra/plan";
};
struct CancelService {
  using Request = vertebra_msgs::srv::Cancel_Request;
  using Response = vertebra_msgs::srv::Cancel_Response;
  using RequestPubSubType = vertebra_msgs::srv::Cancel_RequestPubSubType;
  using ResponsePubSubType = vertebra_msgs::srv::Cancel_ResponsePubSubType;
  static constexpr const char* kName = "vertebra/cancel";
};
using PlanProgress = vertebra_msgs::msg::PlanProgress;

// Planning as a ROS 2 action "vertebra/plan" (action/Plan.action), as
// rcl_action maps it onto DDS: three services under vertebra/plan/_action/
// and two topics. Goal ids are UUIDs; GoalStatus values as action_msgs.
struct PlanSendGoalService {
  using Request = vertebra_msgs::action::Plan_SendGoal_Request;
  using Response = vertebra_msgs::action::Plan_SendGoal_Response;
  using RequestPubSubType = vertebra_msgs::action::Plan_SendGoal_RequestPubSubType;
  using ResponsePubSubType = vertebra_msgs::action::Plan_SendGoal_ResponsePubSubType;
  static constexpr const char* kName = "vertebra/plan/_action/send_goal";
};
struct PlanGetResultService {
  using Request = vertebra_msgs::action::Plan_GetResult_Request;
  using Response = vertebra_msgs::action::Plan_GetResult_Response;
  using RequestPubSubType = vertebra_msgs::action::Plan_GetResult_RequestPubSubType;
  using ResponsePubSubType = vertebra_msgs::action::Plan_GetResult_ResponsePubSubType;
  static constexpr const char* kName = "vertebra/plan/_action/get_result";
};
struct PlanCancelGoalService {
  using Request = action_msgs::srv::CancelGoal_Request;
  using Response = action_msgs::srv::CancelGoal_Response;
  using RequestPubSubType = action_msgs::srv::CancelGoal_RequestPubSubType;
  using ResponsePubSubType = action_msgs::srv::CancelGoal_ResponsePubSubType;
  static constexpr const char* kName = "vertebra/plan/_action/cancel_goal";
};
inline constexpr const char* kPlanFeedbackTopic = "rt/vertebra/plan/_action/feedback";
inline constexpr const char* kPlanStatusTopic = "rt/vertebra/plan/_action/status";
// action_msgs/GoalStatus values.
enum GoalStatusCode : int8_t {
  kGoalUnknown = 0, kGoalAccepted = 1, kGoalExecuting = 2, kGoalCanceling = 3,
  kGoalSucceeded = 4, kGoalCanceled = 5, kGoalAborted = 6,
};
// 32 lowercase hex digits of a goal id (the plan's request_id for an action goal).
std::string GoalIdHex(const std::array<uint8_t, 16>& uuid);
// The plan request of an action goal (the same fields; request_id = `request_id`).
PlanService::Request PlanRequestFromGoal(const vertebra_msgs::action::Plan_Goal& goal, const std::string& request_id);
inline constexpr const char* kPlanProgressTopic = "rt/vertebra/plan_progress";

// Plan_Response_.code. 0..4 and 6 are vertebra-solve's exit codes
// (PlanExitCode); vertebra-client exits with the code.
enum PlanCode : int32_t {
  kPlanOk = 0,
  kPlanInternal = 1,
  kPlanBadRequest = 2,
  kPlanInfeasible = 3,
  kPlanTimeLimit = 4,   // solver budget or request deadline reached; best iterate when has_plan
  kPlanBusy = 5,        // the server's queue is full, or it is shutting down
  kPlanCancelled = 6,
};
const char* PlanCodeName(int32_t code);

enum PlanState : uint32_t { kPlanQueued = 1, kPlanRunning = 2, kPlanDone = 3 };

// Limits a server enforces (a request beyond them gets kPlanBadRequest naming the field).
// The shared limits (include/vertebra/common/limits.h) where the CLIs have the same one.
inline constexpr size_t kMaxIdLength = limits::kMaxNameLength;  // request_id, robot, gait, terrain name, keys
inline constexpr double kMaxDeadlineS = limits::kMaxSolverTime;
inline constexpr size_t kMaxProblemYamlBytes = limits::kMaxProblemFileBytes;  // Plan request's problem_yaml (as a problem file)
// warm_start_elapsed [s] (a plan lasts at most limits::kMaxDuration; checked against the cached plan's horizon too).
inline constexpr double kMaxWarmStartElapsedS = limits::kMaxDuration;

// A request for `config`: robot = config.robot, problem_yaml =
// ProblemConfigToYaml(config) (every option explicit). Fails naming the field
// for what the wire cannot carry: a height map given by file that cannot be
// read (the file is read here and sent inline as terrain.grid), a gaits_file
// (servers use their built-in gait durations), a problem over
// kMaxProblemYamlBytes.
Result<PlanService::Request> MakePlanRequest(const ProblemConfig& config, double deadline_s = 0.0,
                                             const std::string& request_id = "");

// The server side: a ProblemConfig from a request. problem_yaml (empty: "{}")
// is parsed by ParseProblemYaml, the loader of `vertebra-solve --config`, on
// top of the defaults (robot = the request's robot when given); then the gait
// and terrain are checked. On failure, `*field` (if not null) gets the
// offending field: "problem_yaml.<file key>" ("problem_yaml.solver.tolerance",
// "problem_yaml.reference.points[3].t"), "robot", "request_id", "deadline_s",
// "warm_start_id", "warm_start_elapsed" (negative, NaN, or given without an id).
// Whether warm_start_id names a cached plan is the worker's business (an unknown
// id is a cold start, not an error).
Result<ProblemConfig> PlanRequestToConfig(const PlanService::Request& request, std::string* field = nullptr);

}  // namespace vertebra::service
