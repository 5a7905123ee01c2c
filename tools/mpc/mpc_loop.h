// The receding-horizon loop of vertebra-mpc (README, "Replanning"), shared with
// `vertebra-bench --replan`. The loop decides each replan's goal and initial state and
// "executes" the plan in force; a Replanner solves, in this process (LocalReplanner) or
// on a vertebra-server over DDS (tools/mpc/remote_replanner.h).
#pragma once

#include <array>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "vertebra/job/plan_job.h"

namespace vertebra::mpc {

// What a replan returned, as the loop records it.
struct ReplanOutcome {
  bool has_plan = false;        // a plan starting at the given state came back
  bool success = false;         // solver status success
  bool dense_success = false;
  bool warm = false;            // the solve was warm-started
  std::string status;           // "success", "infeasible", ..., or "rejected: ...", "no reply: ..."
  std::string message;
  std::string warm_note;        // over DDS: the reply's warm_start ("warm start from ...", "cold start: ...")
  int inner = 0, outer = 0, refinements = 0;
  double guess_violation = NAN;  // worst violation of the shifted guess (warm starts)
  double solve_ms = NAN;         // [ms] the server's solve time (over DDS); in process: NaN
};

// Solves replans and keeps the plan in force (the last one the loop accepted).
class Replanner {
 public:
  virtual ~Replanner() = default;
  // Solves `config` (its initial_state set). `warm`: warm-start from the plan in force
  // shifted by `elapsed` [s], when there is one.
  virtual ReplanOutcome Replan(const ProblemConfig& config, bool warm, double elapsed) = 0;
  // The last replan (which has a plan) becomes the plan in force.
  virtual void Accept() = 0;
  virtual bool has_plan_in_force() const = 0;
  virtual const Trajectory& plan_in_force() const = 0;
  // Each foot's phase time at the plan in force's start (GaitSchedule::initial_phase_time).
  virtual std::array<double, kNumFeet> plan_in_force_phase_time() const = 0;
};

// In this process: RunPlanJob warm-started from the previous plan's curves; with
// `carry_multipliers` also its multipliers and penalties (PlanWarmStart).
class LocalReplanner : public Replanner {
 public:
  LocalReplanner(RobotModelPtr model, bool carry_multipliers)
      : model_(std::move(model)), carry_multipliers_(carry_multipliers) {}
  ReplanOutcome Replan(const ProblemConfig& config, bool warm, double elapsed) override;
  void Accept() override { good_ = std::move(last_); }
  bool has_plan_in_force() const override { return good_.problem != nullptr; }
  const Trajectory& plan_in_force() const override { return good_.problem->trajectory(); }
  std::array<double, kNumFeet> plan_in_force_phase_time() const override {
    return good_.problem->schedule().initial_phase_time();
  }

 private:
  RobotModelPtr model_;
  bool carry_multipliers_ = false;
  PlanJobResult last_, good_;
};

struct LoopOptions {
  ProblemConfig base;            // everything else (terrain, tolerances, families); duration = horizon
  double period = 0.05, horizon = 1.0;  // [s]
  bool velocity_mode = false;
  double velocity = 0.0;         // [m/s] along +x (velocity mode)
  Vec2 goal = Vec2::Zero();      // [m] base x, y (goal mode)
  double speed = 0.8;            // [m/s]
  bool push = false;
  double push_time = 0.0;        // [s]
  Vec3 push_velocity = Vec3::Zero();  // [m/s] in I
  double max_sim_time = 10.0;    // [s]
  double rate = 100.0;           // [Hz] executed rows
  double goal_tolerance = 0.05;  // [m]
  bool cold = false;             // never warm-start
  std::ostream* executed = nullptr;  // executed.csv rows (header included), if given
  std::ostream* log = nullptr;       // one progress line per replan, if given
};

struct ReplanRecord {
  int index = 0;
  double t = 0.0;         // [s] loop time at the plan's start
  double wall_ms = 0.0;   // [ms] the whole replan as the loop sees it (over DDS: the round trip)
  double elapsed = 0.0;   // [s] shift of the warm start
  ReplanOutcome outcome;
  double goal_x = 0.0, goal_y = 0.0;
  bool final_at_rest = false;
  ProblemConfig config;   // the replan's problem (vertebra-bench re-solves it cold)
};

struct LoopResult {
  std::vector<ReplanRecord> records;
  bool reached = false;
  double reached_time = NAN;
  int push_replan = -1;
  std::string stop_reason;
  InitialState final_state;
};

// Runs the loop from `start`. Throws nothing the tools do not catch (std::exception).
LoopResult RunLoop(const LoopOptions& options, const InitialState& start, Replanner* replanner);

double Percentile(std::vector<double> v, double p);

}  // namespace vertebra::mpc
