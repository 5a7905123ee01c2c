// PlanServer: serves vertebra/plan, vertebra/cancel, vertebra/ik and
// vertebra/joint_trajectory on a Node, the ROS 2 action vertebra/plan
// (send_goal / get_result / cancel_goal, feedback and status topics; goals go
// through the same queue as plan requests, idl/README.md), and
// publishes rt/vertebra/plan_progress (used by tools/service/vertebra-server).
// A plan whose client's request writer leaves the domain is cancelled.
//
// Threads and flow:
//  - the Plan ServiceServer's dispatch thread validates each request
//    (PlanRequestToConfig plus the server's robots) and answers bad ones at
//    once (code 2, naming the field); a valid one goes into a bounded queue,
//    or is answered "busy" (code 5) when the queue is full or the server is
//    shutting down. The reply is sent later through the request's Responder.
//  - `workers` worker threads take queued requests and run RunPlanJob with a
//    cancel flag and a progress callback, then reply (plan.json,
//    report.json, trajectory.csv as vertebra-solve writes them).
//  - a watchdog sets the cancel flag of a running request at its deadline
//    (the reply is code 4 with the best iterate) and answers queued requests
//    whose deadline passed (code 4, no plan).
//  - the Cancel ServiceServer (synchronous) removes a queued request
//    (answered code 6) or sets a running one's cancel flag.
//  - the IK and JointTrajectory ServiceServers (synchronous) are never queued
//    behind plans: a single IK query takes microseconds and is answered on the
//    DDS thread that delivers it; a whole-plan conversion
//    (ConvertJointTrajectoryRequest, joint_trajectory_service.h) takes about
//    10 us per output sample, i.e. tens of milliseconds for a typical plan at
//    1 kHz and under a second at the reply-size limit, and runs on the
//    JointTrajectory server's own dispatch thread with threads_per_job
//    threads. Conversions run one at a time in arrival order and need no
//    queue, deadline or cancel; one log line each.
// Shutdown() stops accepting, cancels everything, waits for every reply.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vertebra/service/node.h"

namespace vertebra::service {

struct PlanServerConfig {
  std::string name = "vertebra";        // server name on the domain (ValidateServerName)
  int domain = 0;
  std::vector<std::string> robots = {"spot_articulated", "spot_rigid"};  // robot ids to load
  int workers = 0;                      // solver worker threads; 0: number of cores
  int queue_capacity = 16;              // requests waiting for a worker; more are "busy"
  double default_deadline_s = 300.0;    // deadline of a request that gives 0
  int threads_per_job = 1;              // solver threads of a job; caps options.threads (0 -> this)
  int announce_ms = 200;
  // Warm starts by id (Plan request warm_start_id): the last `warm_start_cache` solved
  // plans (problem, trajectory and multipliers) are kept per client (DDS participant)
  // and robot, for at most `warm_start_clients` client/robot pairs; the least recently
  // used plan (and pair) is dropped first, and a client's plans go when its request
  // writer leaves. 0: no cache (every warm_start_id is a cold start).
  int warm_start_cache = 4;
  int warm_start_clients = 16;
  std::string profiles_file;            // Fast DDS XML profiles; empty: DefaultProfilesFile()
  std::string participant_profile = "vertebra_loopback";
  // DDS Security (NodeOptions::security_dir / security_identity); empty: off.
  // YAML: `security: {dir: DIR, identity: NAME}`, DIR relative to the file.
  std::string security_dir;
  std::string security_identity;

  Status Validate() const;
  // YAML keys: the member names above (security: see there). Errors name the file and the key.
  static Result<PlanServerConfig> LoadYaml(const std::string& path);
};

struct PlanServerStats {
  uint64_t received = 0, bad_requests = 0, busy = 0, solved = 0, cancelled = 0, deadlines = 0;  // plans
  // (bad_requests also counts joint-trajectory requests answered with code 2)
  uint64_t joint_trajectories = 0;  // vertebra/joint_trajectory requests received
  uint64_t warm_starts = 0, warm_start_misses = 0;  // warm_start_id found / not found in the cache
};

class PlanServer {
 public:
  using Log = std::function<void(const std::string& line)>;
  // Loads the robots and starts serving on `node`. `log` gets one line per request.
  static Result<std::unique_ptr<PlanServer>> Create(std::shared_ptr<Node> node, const PlanServerConfig& config,
                                                    Log log = nullptr);
  ~PlanServer();  // Shutdown()
  PlanServer(const PlanServer&) = delete;
  PlanServer& operator=(const PlanServer&) = delete;

  // Stops accepting (new requests get code 5), answers queued requests with
  // code 6, cancels running solves (code 6 with their best iterate), waits
  // for every reply, and stops serving. Idempotent.
  void Shutdown();

  const std::string& instance() const;
  PlanServerStats stats() const;

  class Impl;

 private:
  explicit PlanServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace vertebra::service
