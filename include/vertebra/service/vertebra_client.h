// VertebraClient: the C++ client of the planner services (vertebra-server).
//
//   VertebraClientOptions options;  options.node.domain_id = 7;
//   auto client = VertebraClient::Create(options);
//   ProblemConfig problem;  problem.gait = "trot";  problem.distance = 0.3;
//   PlanCallOptions call;  call.deadline_s = 30;
//   std::future<Result<PlanReply>> f = (*client)->Plan(problem, call);
//   Result<PlanReply> r = f.get();   // !ok(): no server (kUnavailable) or no reply in time (kDeadlineExceeded)
//   if (r.ok() && r->code == kPlanOk) WritePlanReply(*r, "out/");
//
// Whole-plan IK (the service form of `vertebra-ik --plan`):
//   auto r = (*client)->JointTrajectory(MakeJointTrajectoryRequest(plan_json_text)).get();
//   if (r.ok() && (r->code() == 0 || r->code() == 3))
//     WriteJointTrajectoryReply(*r, "out/joints.csv", "out/joints.summary.json", "out/plan.json");
//
// Every call is asynchronous and thread-safe; its future is always satisfied
// (at the latest at its timeout). Plan calls with target "any" go to the next
// live server round-robin, so a client spreads its requests over all servers.
#pragma once

#include <chrono>
#include <functional>
#include <future>
#include <memory>
#include <string>
#include <vector>

#include "vertebra/service/ik_service.h"
#include "vertebra/service/joint_trajectory_service.h"
#include "vertebra/service/plan_service.h"

namespace vertebra::service {

struct PlanReply {
  int32_t code = kPlanInternal;   // PlanCode (also vertebra-client's exit code)
  std::string message;
  std::string error_field;        // code 2: the request field at fault
  std::string request_id;
  std::string server_name, server_instance;  // who answered
  bool has_plan = false;
  std::string plan_json, report_json, trajectory_csv, dense_csv;  // the files vertebra-solve writes
  uint32_t outer_iterations = 0;
  double worst_violation = 0.0, queue_time_s = 0.0, solve_time_s = 0.0;
  // The start the server used (Plan_Response_.warm_start): "warm start from '<id>' ...",
  // "cold start: no cached plan '<id>' ..." or "cold start".
  std::string warm_start;
};

// Writes report.json and, when the reply has a plan, plan.json, trajectory.csv and dense.csv into `dir` (created).
Status WritePlanReply(const PlanReply& reply, const std::string& dir);

// Writes joints.csv and the summary JSON of a code 0 / 3 joint-trajectory
// reply byte for byte as `vertebra-ik --plan <source> --out <joints_csv_path>
// --summary <summary_path>` writes them: the JointTrajectory rebuilt from the
// reply (JointTrajectoryFromResponse) through WriteJointsCsv, and the summary
// with "source" = `source` (vertebra-ik's --plan argument; empty:
// "vertebra-server:<server name>") and "joints_csv" = `joints_csv_path`,
// dumped with 2-space indent and a final newline. Errors name the path.
Status WriteJointTrajectoryReply(const JointTrajectoryService::Response& reply, const std::string& joints_csv_path,
                                 const std::string& summary_path, const std::string& source = "");

struct CancelReply {
  bool found = false;             // some server had the request queued or running (and cancels it)
  // Some server has a request of that id from another participant and
  // refused to cancel it: only the client (participant) that sent a request
  // may cancel it. found is then false; message names the server.
  bool refused = false;
  std::string message;
  std::vector<std::string> servers_asked;
};

struct VertebraClientOptions {
  NodeOptions node;               // profiles_file empty: the built-in loopback QoS
  std::chrono::milliseconds discovery_timeout{5000};
};

struct PlanCallOptions {
  std::string target = kAnyServer;     // a server name or "any"
  double deadline_s = 0.0;             // server-side deadline from receipt; 0: the server's default
  // Whole call (discovery, queue, solve, reply); 0: deadline_s + 30 s, or 10 min without a deadline.
  std::chrono::milliseconds timeout{0};
  std::string request_id;              // empty: NewRequestId()
  // Warm start from the server's cached plan of an earlier call of this client
  // (its PlanReply::request_id, same robot), shifted by warm_start_elapsed [s].
  // The cache is per server: send the call to the server that answered that one
  // (target = its PlanReply::server_instance). Empty: cold start (or the request's own fields).
  std::string warm_start_id;
  double warm_start_elapsed = 0.0;
  // The reply without trajectory_csv and dense_csv (the request's omit_csv), for
  // replanning loops; WritePlanReply then writes report.json and plan.json only.
  // false leaves the request's own omit_csv as it is.
  bool omit_csv = false;
  // target "any": a server lost with the plan in flight -> the plan is resent
  // to another live server (at most this many times; CallOptions::max_resends),
  // on_resend called before each. 0: the call fails with "server lost:".
  int max_resends = 1;
  std::function<void(const std::string& lost, const std::string& next, int n, int max)> on_resend;
};

class VertebraClient {
 public:
  static Result<std::unique_ptr<VertebraClient>> Create(const VertebraClientOptions& options);
  // On an existing node (shared with other servers or clients).
  static Result<std::unique_ptr<VertebraClient>> Create(std::shared_ptr<Node> node,
                                                        std::chrono::milliseconds discovery_timeout);
  ~VertebraClient();

  // Plans `problem` (converted with MakePlanRequest; its errors come back as the future's Status).
  std::future<Result<PlanReply>> Plan(const ProblemConfig& problem, const PlanCallOptions& options = {});
  // Sends `request` as is (request_id and deadline_s of `options` override the request's when set).
  std::future<Result<PlanReply>> Plan(PlanService::Request request, const PlanCallOptions& options = {});

  // Cancels plan request `request_id` on every live server. Only this
  // client's own requests (sent through this client's participant) are
  // cancelled; another participant's are refused (CancelReply::refused).
  std::future<Result<CancelReply>> Cancel(const std::string& request_id,
                                          std::chrono::milliseconds timeout = std::chrono::milliseconds(5000));

  // One IK query (see ik_service.h). Ok with the reply (check reply.code():
  // 0 reached, 2 bad request naming error_field(), 3 some foot not reached),
  // or kUnavailable / kDeadlineExceeded.
  std::future<Result<IkService::Response>> Ik(IkService::Request request, const std::string& target = kAnyServer,
                                              std::chrono::milliseconds timeout = std::chrono::milliseconds(5000));

  // Converts a whole plan to a joint trajectory (see joint_trajectory_service.h).
  // Ok with the reply (check reply.code(): 0 converted, every foot reached; 2 bad
  // request naming error_field(); 3 converted, some foot unreachable or held at a
  // joint limit at some sample; 1 internal; 5 busy), or kUnavailable (no server
  // within the discovery timeout) / kDeadlineExceeded (no reply within `timeout`).
  std::future<Result<JointTrajectoryService::Response>> JointTrajectory(
      JointTrajectoryService::Request request, const std::string& target = kAnyServer,
      std::chrono::milliseconds timeout = std::chrono::milliseconds(60000));

  // Progress of this client's requests (callback on a DDS thread: keep it short, no blocking).
  using ProgressCallback = std::function<void(const PlanProgress&)>;
  Status SubscribeProgress(ProgressCallback callback);

  // Names of the live plan servers, sorted, unique.
  std::vector<std::string> PlanServers() const;
  // Every live plan server instance with its announced load, by instance id.
  std::vector<ServerInfo> PlanServerInfos() const;
  // Waits until at least `count` plan servers are live.
  bool WaitForServers(size_t count, std::chrono::milliseconds timeout) const;

  ClientStats plan_stats() const;             // of the Plan ServiceClient (duplicates, unmatched replies, ...)
  ClientStats ik_stats() const;               // of the IK ServiceClient (replies_foreign: other clients' replies dropped)
  const std::string& plan_client_id() const;  // GUID of this client's plan request writer (PlanProgress.client_id)
  std::string NewRequestId();                 // unique on the domain

  class Impl;

 private:
  explicit VertebraClient(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace vertebra::service
