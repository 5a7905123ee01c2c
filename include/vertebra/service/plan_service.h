// The planner's DDS services (interfaces/vertebra_msgs/srv/Plan.srv, Cancel.srv): traits for ServiceServer /
// ServiceClient, the conversions between ProblemConfig and Plan_Request_, and
// the size limits a server enforces on requests.
//
//   vertebra/plan   Plan_Request_ -> Plan_Response_   (PlanService)
//   vertebra/cancel Cancel_Request_ -> Cancel_Response_ (CancelService)
//   rt/vertebra/plan_progress  PlanProgress_ (kPlanProgressTopic)
#pragma once

#include <string>

#include "vertebra_msgs/msg/PlanProgressPubSubTypes.h"
#include "vertebra_msgs/srv/CancelPubSubTypes.h"
#include "vertebra_msgs/srv/PlanPubSubTypes.h"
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
inline constexpr size_t kMaxIdLength = 256;             // request_id, robot, gait, terrain name, keys
inline constexpr size_t kMaxTerrainParams = 32;
inline constexpr size_t kMaxHeightMapSamples = 1 << 20; // rows * cols
inline constexpr size_t kMaxReferencePoints = 10000;
inline constexpr double kMaxDeadlineS = 3600.0;

// A request for `config` (every field explicit). Fails naming the field for
// what the wire cannot carry: a height map given by file that cannot be read
// (the file is read here and sent inline), or a gaits_file (servers use their
// built-in gait durations).
Result<PlanService::Request> MakePlanRequest(const ProblemConfig& config, double deadline_s = 0.0,
                                             const std::string& request_id = "");

// The server side: a ProblemConfig from a request, every field checked
// (finiteness, sizes, ranges, names, then ProblemConfig::Validate()).
// On failure, `*field` (if not null) gets the offending field's name as in
// the IDL ("options.tolerance", "reference[3].t", "terrain.params[0].key").
Result<ProblemConfig> PlanRequestToConfig(const PlanService::Request& request, std::string* field = nullptr);

}  // namespace vertebra::service
