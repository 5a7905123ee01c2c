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
#include "vertebra/service/plan_service.h"

namespace vertebra::service {

struct PlanReply {
  int32_t code = kPlanInternal;   // PlanCode (also vertebra-client's exit code)
  std::string message;
  std::string error_field;        // code 2: the request field at fault
  std::string request_id;
  std::string server_name, server_instance;  // who answered
  bool has_plan = false;
  std::string plan_json, report_json, trajectory_csv;  // the files vertebra-solve writes
  uint32_t outer_iterations = 0;
  double worst_violation = 0.0, queue_time_s = 0.0, solve_time_s = 0.0;
};

// Writes report.json and, when the reply has a plan, plan.json and trajectory.csv into `dir` (created).
Status WritePlanReply(const PlanReply& reply, const std::string& dir);

struct CancelReply {
  bool found = false;             // some server had the request queued or running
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

  // Cancels request `request_id` of this client (plan_client_id empty: of any client) on every live server.
  std::future<Result<CancelReply>> Cancel(const std::string& request_id, const std::string& plan_client_id,
                                          std::chrono::milliseconds timeout = std::chrono::milliseconds(5000));
  std::future<Result<CancelReply>> Cancel(const std::string& request_id) { return Cancel(request_id, plan_client_id()); }

  // One IK query (see ik_service.h). Ok with the reply (check reply.code():
  // 0 reached, 2 bad request naming error_field(), 3 some foot not reached),
  // or kUnavailable / kDeadlineExceeded.
  std::future<Result<IkService::Response>> Ik(IkService::Request request, const std::string& target = kAnyServer,
                                              std::chrono::milliseconds timeout = std::chrono::milliseconds(5000));

  // Progress of this client's requests (callback on a DDS thread: keep it short, no blocking).
  using ProgressCallback = std::function<void(const PlanProgress&)>;
  Status SubscribeProgress(ProgressCallback callback);

  // Names of the live plan servers, sorted, unique.
  std::vector<std::string> PlanServers() const;
  // Waits until at least `count` plan servers are live.
  bool WaitForServers(size_t count, std::chrono::milliseconds timeout) const;

  ClientStats plan_stats() const;             // of the Plan ServiceClient (duplicates, unmatched replies, ...)
  ClientStats ik_stats() const;               // of the IK ServiceClient (replies_foreign: other clients' replies dropped)
  const std::string& plan_client_id() const;  // header.client_id of this client's Plan requests
  std::string NewRequestId();                 // unique on the domain

  class Impl;

 private:
  explicit VertebraClient(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace vertebra::service
