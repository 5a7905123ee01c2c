// One run of the vertebra-bench sweep (a table row, a JSON entry), shared by
// the in-process sweep (sweep.cpp) and its DDS fan-out (sweep_remote.cpp), so
// that both solve the same problem and report it the same way.
#pragma once

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "vertebra/problem/problem_config.h"

namespace vertebra::bench {

struct SweepRun {
  std::string gait;
  double distance = 0.0;   // final distance along the heading [m]
  double duration = 0.0;   // horizon T [s]
  bool rigid = false;      // true: no torso-joint variables
  bool joint_limits = true;  // the four joint-space families on (their default) or off
  int exit_code = 0;       // vertebra-solve's exit code; remote: the reply's PlanCode (the same numbers, 5 busy),
                           // or 7 no_server / 8 no_reply / 1 client_error when no reply came (sweep_remote.h)
  std::string status;      // report.json "status" (success, infeasible, time_limit, cancelled,
                           // rejected_infeasible); without a report: rejected (in process), else PlanCodeName
                           // (bad_request, internal_error, ...), busy, no_server, no_reply, client_error
  std::string message;
  int outer = 0, inner = 0;    // augmented-Lagrangian outer iterations; Ceres iterations summed
  double solve_time_s = 0.0;   // the solve only (report.json "solve_time_s") [s]
  double wall_s = 0.0;         // local: RunPlanJob (build + solve + dense check);
                               // remote: the server's job time (reply solve_time_s: the same, plus writing the files) [s]
  double max_violation = NAN;  // worst family after the last outer iteration, natural units
  std::string worst_family;
  int variables = 0, residuals = 0;
  // In-process runs: where the job's time went [s] (report.json "timing"); NaN remote.
  double evaluation_s = NAN, linear_solver_s = NAN, preprocess_s = NAN, check_s = NAN;
  double build_s = NAN, dense_check_s = NAN;
  int refinement_rounds = 0;

  // Remote runs only (server empty for in-process runs).
  std::string server, server_instance;  // who answered (reply header)
  std::string request_id;               // the request that got the final answer
  int attempts = 0;                     // requests sent for this cell (busy replies are retried)
  double queue_time_s = 0.0;            // waiting in the server's queue [s]
  double round_trip_s = 0.0;            // client-side: sending the final request to its reply [s]
};

// The problem of one sweep cell on flat ground; the one definition used by the
// local and the remote sweep. `threads` 0: all cores (a server caps it at its
// threads_per_job).
ProblemConfig SweepProblem(const std::string& robot, const std::string& gait, double distance, double duration,
                           bool rigid, double max_time, int threads);

// Turns the four joint-space families (joint_limits.leg_position, leg_velocity,
// leg_torque, torso_torque) on or off in `config`.
void SetJointLimitFamilies(bool on, ProblemConfig* config);

// Fills the outcome fields of `run` (status, iterations, solve time, sizes,
// worst violation) from a report.json object as RunPlanJob assembles it. The
// worst family is chosen in ConstraintFamily order on ties, as in process.
void FillFromReport(const nlohmann::json& report, SweepRun* run);

}  // namespace vertebra::bench
