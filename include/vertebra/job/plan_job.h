// One planning request end to end: load the robot, build the problem, solve,
// re-check between constraint points, refine the mesh, assemble report.json
// and write the files. Used by vertebra-solve and by the DDS service, so both
// give the same answer. Orchestration above the solver (solver/) and the file
// formats (io/): job/ is the one layer that includes both.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "vertebra/io/problem_json.h"
#include "vertebra/io/report_json.h"
#include "vertebra/problem/planning_problem.h"
#include "vertebra/solver/dense_check.h"
#include "vertebra/solver/solver.h"

namespace vertebra {

// Exit codes of vertebra-solve (and status codes of the service).
enum PlanExitCode : int {
  kExitSuccess = 0,
  kExitBadInput = 2,
  kExitInfeasible = 3,
  kExitTimeLimit = 4,
  kExitCancelled = 6,
};

// RefinementRound: io/report_json.h.

struct PlanJobResult {
  int exit_code = kExitBadInput;
  std::string message;                        // names the field for bad input
  std::unique_ptr<PlanningProblem> problem;   // null when the request was rejected
  SolveResult solve;
  DenseCheck dense;                           // of the final plan
  std::vector<RefinementRound> refinements;
  double build_s = 0.0;                       // [s] problem assembly (every round)
  double dense_check_s = 0.0;                 // [s] dense checks (every round)
  nlohmann::json report;                      // report.json
  nlohmann::json problem_json;                // the problem as solved
  FamilyViolations warm_start_violations;     // of the shifted guess (with a warm start)
};

// A replan's warm start (PlanningProblem::WarmStartShifted): the previous plan shifted
// by `elapsed`. With `problem` (in process, or the server's cached plan) and
// `carry_multipliers` (the default), its multipliers and penalties (capped at 1e4) are
// carried over too; a plan read from plan.json has none (the file does not store them).
// Measured 2026-12-25 (vertebra-mpc, trot 3 m at 0.8 m/s, 1 s horizon, 50 ms period,
// spot_articulated, one thread): with the joint-space families off, the curves alone
// took a median of 207.5 inner iterations per warm replan (127 of 136 dense
// successes), the curves with the multipliers 124.5 (94 of 98); with the families on
// (the problem default) and a 30 s budget per replan, 269.5 (135 of 140; 141 replans
// to the goal) against 188.5 (95 of 98; 99 replans), and with the default 2 s budget
// the curves-only loop ran out of plan at t = 4.9 s in two of three runs (replans hit
// the budget) while the carried loop reached the goal. Capping the carried penalties
// lower (1 to 3000) was no better. (Before the augmented-Lagrangian restarts,
// solver.restart_after, the carried penalties stalled that loop: this was once off.)
struct PlanWarmStart {
  const Trajectory* trajectory = nullptr;     // the previous plan (owned by the caller)
  double elapsed = 0.0;                       // [s] time since the previous plan's start
  const PlanningProblem* problem = nullptr;   // the previous problem, in process
  std::string source;                         // report.json label: a path or "in-process"
  bool carry_multipliers = true;              // with `problem`: multipliers and penalties too
};

struct PlanJobOptions {
  RobotModelPtr model;                        // preloaded robot; else LoadRobot(config.robot)
  std::optional<PlanWarmStart> warm_start;
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(const OuterIteration&)> on_outer_iteration;
};

// ProblemConfigToJson (the problem as solved, in plan.json): io/problem_json.h.

PlanJobResult RunPlanJob(const ProblemConfig& config, const PlanJobOptions& options = {});

// Writes trajectory.csv, plan.json, report.json and dense.csv into `dir` (created).
Status WritePlanOutputs(const PlanJobResult& job, const std::string& dir);

// The same three files as text, byte for byte what WritePlanOutputs writes
// (both use TrajectoryCsvText, PlanJsonText and report.dump(2) + "\n").
// plan_json and trajectory_csv are empty when the job has no problem.
struct PlanOutputs {
  std::string report_json, plan_json, trajectory_csv, dense_csv;
};
// Without `with_csv`, trajectory_csv and dense_csv stay empty (a Plan request's omit_csv).
Result<PlanOutputs> SerializePlanOutputs(const PlanJobResult& job, bool with_csv = true);

// vertebra-solve's whole run: progress lines (one per outer iteration) and
// messages go to `log`; returns the exit code.
int RunSolveAndWrite(const ProblemConfig& config, const std::string& out_dir, std::ostream& log);
int RunSolveAndWrite(const ProblemConfig& config, const std::string& out_dir, std::ostream& log, PlanJobOptions options);

}  // namespace vertebra
