// vertebra-bench --sweep --servers N: the grid solved by vertebra-server
// processes over DDS instead of in this process (sweep.h has the flags).
//
// Built only with the service layer (VERTEBRA_BUILD_SERVICE=ON and Fast DDS
// found; CMake then defines VERTEBRA_BENCH_WITH_SERVICE for vertebra-bench).
// This header uses no DDS types, so sweep.cpp compiles the same either way.
//
// Protocol, per sweep:
//  1. One VertebraClient on `domain` (shipped Fast DDS profiles file,
//     participant profile vertebra_loopback, as vertebra-client) waits up to
//     `server_timeout_s` until at least `servers` plan servers are live.
//  2. Every problem becomes one Plan request with target "any", so the client
//     hands them to the live servers round-robin. At most `in_flight` requests
//     are outstanding; the next is sent when a reply arrives.
//  3. A "busy" reply (code 5: the server's queue is full, or it is shutting
//     down) is not a result: the cell is sent again (a new request id) after a
//     back-off of 0.1 s doubling per busy reply of that cell, at most 2 s,
//     until the cell has been trying for longer than the request deadline;
//     then it is reported with status "busy".
//  4. Any other reply is the cell's result. No reply at all (no live server:
//     status "no_server", exit_code 7; the server went away or the call timed
//     out: "no_reply", 8; the client could not send it: "client_error", 1) is
//     not retried, since a server may still be solving it.
//
// Request deadline (server side, from receipt, so it includes queueing):
// in_flight x (max_time + 10 s) + 30 s, at most 3600 s: even if every
// outstanding request went to one single-worker server, each waits for at most
// in_flight - 1 solves of at most max_time (+ 10 s for building the problem,
// the dense check and the files). The call gives up 30 s after the deadline.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/sweep_run.h"

namespace vertebra::bench {

struct RemoteSweepOptions {
  int servers = 1;                // plan servers to wait for, >= 1
  int domain = 0;                 // DDS domain id, 0..232
  double server_timeout_s = 10;   // how long to wait for `servers` live servers [s]
  int in_flight = 0;              // requests outstanding at once; 0: 2 x servers
  double max_time = 30;           // solver budget of each request [s] (sets the deadline above)
};

// Exit codes of the remote grid (vertebra-client's numbering).
inline constexpr int kExitRemoteNoServer = 7;  // fewer than `servers` servers discovered in time
inline constexpr int kExitRemoteNoReply = 8;   // some cell got no final answer (busy, no_server, no_reply,
                                               // client_error)

class RemoteSweeper {
 public:
  // Creates the client and waits for the servers. On failure returns null,
  // with *exit_code 7 (not enough servers; *error says how many were found)
  // or 2 (the DDS participant could not be created; *error says why).
  static std::unique_ptr<RemoteSweeper> Connect(const RemoteSweepOptions& options, int* exit_code,
                                                std::string* error);
  ~RemoteSweeper();

  // Names of the live plan servers when Connect returned.
  const std::vector<std::string>& servers() const;

  // Solves every problem remotely. `on_row(i, run)` is called for i = 0, 1, ...
  // in problem order, as soon as run i and all before it are answered.
  // `runs` gets one SweepRun per problem (gait, distance, duration, rigid from
  // the problem). `info` gets the "remote" object of the results JSON: domain,
  // servers requested and discovered, in-flight bound, deadline, requests and
  // busy replies per server, wall time. Returns 0 when every cell was answered,
  // kExitRemoteNoReply otherwise.
  int Run(const std::vector<ProblemConfig>& problems, const std::function<void(size_t, const SweepRun&)>& on_row,
          std::vector<SweepRun>* runs, nlohmann::json* info);

  class Impl;

 private:
  explicit RemoteSweeper(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace vertebra::bench
