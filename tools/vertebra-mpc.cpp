// vertebra-mpc: a receding-horizon loop around the planner (README, "Replanning").
//
// From a start state (default: standing at rest at the origin) it replans every
// --period seconds with a horizon of --horizon seconds toward a goal (--goal-x/--goal-y)
// or along a velocity command (--velocity), each replan warm-started from the previous
// plan shifted by the period (multipliers carried over, in process), and "executes" the
// first period of every plan: the robot follows the planned TRBD motion exactly, and
// the state at the end of the period is the next plan's initial_state. A replan that
// does not succeed is recorded and the robot goes on along the last plan that did
// (warm starts then come from that plan, shifted by the time since it started). --push-time T
// --push-velocity vx,vy adds a base velocity jump at the first replan at or after T.
//
// Each replan's goal: the final goal, planned to rest there (final_at_rest), from the
// first replan where a uniform stop fits in the horizon (distance <= |v| / 2 *
// (horizon - 0.3 s) + 2 cm, |v| at least 0.2 m/s) on; before that the point
// (|v| + --speed) / 2 * horizon ahead toward it (|v| the current speed, at most 1.5
// --speed), with the final velocity free. The gait's
// durations are used as they are (gait_cycle.rule: fixed), so the schedules of
// consecutive replans agree.
//
// Writes to --out: executed.csv (the executed motion at --rate), replans.csv and
// replans.json (per replan: time, wall-clock ms, inner and outer iterations, status,
// dense success, the shifted guess's worst violation), summary.json (goal reached?,
// final error, replan time statistics, the replans around the push). Exit codes: 0 the
// goal was reached, 3 not reached within --max-sim-time, 2 bad input, 1 internal error.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli_checks.h"
#include "vertebra/common/finite_json.h"
#include "vertebra/job/plan_job.h"
#include "vertebra/terrain/terrain_factory.h"

namespace {

using namespace vertebra;

struct ReplanRecord {
  int index = 0;
  double t = 0.0;         // [s] loop time at the plan's start
  double wall_ms = 0.0;   // [ms] build + solve + dense check + refinements
  int inner = 0, outer = 0, refinements = 0;
  std::string status;
  bool dense_success = false;
  bool warm = false;
  double guess_violation = NAN;
  double goal_x = 0.0, goal_y = 0.0;
  bool final_at_rest = false;
};

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = p * (v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

bool ParsePair(const std::string& text, double* a, double* b) {
  std::stringstream ss(text);
  std::string x, y, rest;
  if (!std::getline(ss, x, ',') || !std::getline(ss, y, ',') || std::getline(ss, rest, ',')) return false;
  try {
    size_t n1 = 0, n2 = 0;
    *a = std::stod(x, &n1);
    *b = std::stod(y, &n2);
    return n1 == x.size() && n2 == y.size() && std::isfinite(*a) && std::isfinite(*b);
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Receding-horizon replanning loop: replans every --period toward a goal, executing each plan's "
               "first period, and writes executed.csv, replans.csv, replans.json and summary.json to --out.\n"
               "Exit codes: 0 goal reached; 3 not reached within --max-sim-time; 2 bad input."};
  std::string config_file, robot = "spot_articulated", gait = "trot", out_dir, push_text;
  double period = 0.05, horizon = 1.0, goal_x = NAN, goal_y = 0.0, velocity = NAN, speed = 0.8;
  double push_time = NAN, max_sim_time = NAN, replan_time = 2.0, rate = 100.0, goal_tolerance = 0.05;
  bool cold = false, no_multipliers = false;
  app.add_option("--config", config_file, "YAML problem file for everything else (terrain, tolerances, ...)");
  app.add_option("--robot", robot, "robot id or role-file path (default spot_articulated)");
  app.add_option("--gait", gait, "gait (default trot)");
  app.add_option("--goal-x", goal_x, "goal base x [m] (default 1.5 unless --velocity)");
  app.add_option("--goal-y", goal_y, "goal base y [m] (default 0)");
  app.add_option("--velocity", velocity, "velocity command along +x [m/s] instead of a goal (runs --max-sim-time)");
  app.add_option("--speed", speed, "travel speed toward the goal [m/s] (default 0.8)");
  app.add_option("--period", period, "replan period [s] (default 0.05; on the 0.1 ms grid)");
  app.add_option("--horizon", horizon, "horizon of every replan [s] (default 1)");
  app.add_option("--push-time", push_time, "time of a base velocity jump [s]");
  app.add_option("--push-velocity", push_text, "the jump vx,vy [m/s] in I");
  app.add_option("--max-sim-time", max_sim_time, "loop time limit [s] (default: 2 * distance / speed + 3)");
  app.add_option("--replan-time", replan_time, "solver budget of one replan [s] (default 2)");
  app.add_option("--rate", rate, "executed.csv sample rate [Hz] (default 100)");
  app.add_option("--goal-tolerance", goal_tolerance, "goal reached: base within this [m] of the goal, at rest (default 0.05)");
  app.add_flag("--cold", cold, "no warm start: every replan from the cold initial guess (for comparison)");
  app.add_flag("--no-multipliers", no_multipliers,
               "warm start the curves only: multipliers restart at zero and penalties at 1 (for comparison)");
  app.add_option("--out", out_dir, "output directory")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  auto bad = [](const std::string& msg) {
    std::cerr << "vertebra-mpc: " << msg << "\n";
    return 2;
  };
  if (const std::string flag = cli::FirstEmptyValue(app); !flag.empty()) return bad(flag + ": must not be empty");
  for (auto [name, v] : {std::pair<const char*, double>{"--goal-x", goal_x}, {"--goal-y", goal_y},
                         {"--velocity", velocity}, {"--speed", speed}, {"--period", period}, {"--horizon", horizon},
                         {"--push-time", push_time}, {"--max-sim-time", max_sim_time},
                         {"--replan-time", replan_time}, {"--rate", rate}, {"--goal-tolerance", goal_tolerance}})
    if (app.count(name) && !std::isfinite(v)) return bad(std::string(name) + ": must be a finite number");
  if (!(period > 0.0) || !IsOnTickGrid(period)) return bad("--period: must be > 0 and on the 0.1 ms grid");
  if (!(horizon > period) || !IsOnTickGrid(horizon)) return bad("--horizon: must exceed --period, on the 0.1 ms grid");
  if (!(speed > 0.0)) return bad("--speed: must be > 0");
  if (!(replan_time > 0.0)) return bad("--replan-time: must be > 0");
  if (!(rate > 0.0) || rate > 10000.0) return bad("--rate: must be in (0, 10000] Hz");
  if (!(goal_tolerance > 0.0)) return bad("--goal-tolerance: must be > 0");
  if (app.count("--push-time") != (push_text.empty() ? 0u : 1u))
    return bad("--push-time and --push-velocity go together");
  Vec3 push = Vec3::Zero();
  if (!push_text.empty()) {
    double vx, vy;
    if (!ParsePair(push_text, &vx, &vy) || std::abs(vx) > 5.0 || std::abs(vy) > 5.0)
      return bad("--push-velocity: expected vx,vy [m/s], each finite and within 5 m/s, got '" + push_text + "'");
    push = Vec3(vx, vy, 0.0);
    if (push_time < 0.0) return bad("--push-time: must be >= 0");
  }
  const bool velocity_mode = !std::isnan(velocity);
  if (velocity_mode && app.count("--goal-x")) return bad("--velocity and --goal-x exclude each other");
  if (velocity_mode && !(std::abs(velocity) <= 5.0)) return bad("--velocity: must be within 5 m/s");
  if (!velocity_mode && std::isnan(goal_x)) goal_x = 1.5;

  try {
    ProblemConfig base;
    if (!config_file.empty()) {
      Status s = LoadProblemFile(config_file, &base);
      if (!s.ok()) return bad(s.message());
    }
    if (app.count("--robot") || config_file.empty()) base.robot = robot;
    if (app.count("--gait") || config_file.empty()) base.gait = gait;
    base.duration = horizon;
    base.cycle_rule = "fixed";
    base.max_time = replan_time;
    auto model = LoadRobot(base.robot);
    if (!model.ok()) return bad(model.status().message());
    auto terrain = MakeTerrain(base.terrain, base.terrain_params);
    if (!terrain.ok()) return bad("terrain: " + terrain.status().message());
    const double start_x = base.initial_position.x(), start_y = base.initial_position.y();
    const Vec2 goal(velocity_mode ? start_x : goal_x, velocity_mode ? start_y : goal_y);
    const double distance = (goal - Vec2(start_x, start_y)).norm();
    if (std::isnan(max_sim_time)) max_sim_time = velocity_mode ? 3.0 : 2.0 * distance / speed + 3.0;
    if (!(max_sim_time > 0.0) || max_sim_time > 600.0) return bad("--max-sim-time: must be in (0, 600] s");

    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    if (ec) return bad("--out: cannot create '" + out_dir + "': " + ec.message());
    std::ofstream exec(out_dir + "/executed.csv");
    if (!exec) return bad("--out: cannot write " + out_dir + "/executed.csv");
    exec << std::setprecision(10);
    exec << "t,x,y,z,roll,pitch,yaw,vx,vy,vz";
    for (int i = 0; i < kNumFeet; ++i)
      exec << "," << FootName(i) << "_x," << FootName(i) << "_y," << FootName(i) << "_z," << FootName(i) << "_contact";
    exec << ",replan\n";

    InitialState state = RestInitialState(**model, **terrain, start_x, start_y, base.initial_yaw);
    // The plan being executed: the last replan that succeeded at its constraint points
    // (a failed replan is reported, and the robot goes on along this one), and its start.
    PlanJobResult good;
    double good_start = 0.0;
    std::vector<ReplanRecord> records;
    bool reached = false, pushed = false, stopping = false;
    double reached_time = NAN;
    int push_replan = -1;
    std::string stop_reason;
    const int steps = static_cast<int>(std::ceil(max_sim_time / period - 1e-9));
    for (int k = 0; k < steps; ++k) {
      const double t = CanonicalTime(k * period);
      bool pushed_now = false;
      if (!pushed && !push_text.empty() && t >= push_time - 1e-9) {
        state.velocity += push;
        pushed = pushed_now = true;
        push_replan = k;
      }
      ProblemConfig cfg = base;
      const Vec2 here = state.position.head<2>();
      // Distance planned over the horizon: the mean of the current and the commanded speed.
      const double v_now = state.velocity.head<2>().norm();
      Vec2 target;
      if (velocity_mode) {
        target = here + Vec2(0.5 * (state.velocity.x() + velocity) * horizon, 0.0);
        cfg.final_at_rest = false;
      } else {
        const Vec2 to_goal = goal - here;
        // A uniform stop from the current speed within the horizon less the final
        // stance covers half the speed times that time; once stopping, keep stopping.
        const double reach = 0.5 * std::max(v_now, 0.2) * std::max(period, horizon - 0.3) + 0.02;
        stopping = stopping || to_goal.norm() <= reach;
        if (stopping) {
          target = goal;
          cfg.final_at_rest = true;
        } else {
          target = here + to_goal.normalized() * 0.5 * (std::min(v_now, 1.5 * speed) + speed) * horizon;
          cfg.final_at_rest = false;
        }
      }
      cfg.goal_xy = Eigen::Vector2d(target.x(), target.y());
      cfg.initial_state = state;
      PlanJobOptions opts;
      opts.model = *model;
      const double elapsed = CanonicalTime(t - good_start);
      if (good.problem && !cold)
        opts.warm_start = PlanWarmStart{&good.problem->trajectory(), elapsed, no_multipliers ? nullptr : good.problem.get(), "in-process"};
      const auto wall0 = std::chrono::steady_clock::now();
      PlanJobResult job = RunPlanJob(cfg, opts);
      const double wall_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall0).count();
      ReplanRecord rec;
      rec.index = k;
      rec.t = t;
      rec.wall_ms = wall_ms;
      rec.goal_x = target.x();
      rec.goal_y = target.y();
      rec.final_at_rest = cfg.final_at_rest;
      rec.warm = opts.warm_start.has_value();
      if (job.problem) {
        rec.inner = job.solve.inner_iterations;
        rec.outer = job.solve.outer_iterations;
        rec.refinements = static_cast<int>(job.refinements.size());
        rec.status = SolveStatusName(job.solve.status);
        rec.dense_success = job.dense.passed();
        if (rec.warm) rec.guess_violation = job.warm_start_violations.Worst();
      } else {
        rec.status = "rejected: " + job.message;
      }
      records.push_back(rec);
      // Right after a push no earlier plan starts at the robot's state: the replan's best
      // iterate (which does) is executed even if it did not converge.
      if (job.problem && (job.solve.status == SolveStatus::kSuccess || pushed_now)) {
        good = std::move(job);
        good_start = t;
      } else if (!good.problem) {
        stop_reason = "replan " + std::to_string(k) + " at t = " + std::to_string(t) + " s failed with nothing to fall back on: " +
                      (job.problem ? job.message : rec.status);
        std::cerr << "vertebra-mpc: " << stop_reason << "\n";
        break;
      }
      // Execute one period of the plan in force.
      const double from = CanonicalTime(t - good_start), to = CanonicalTime(from + period);
      const Trajectory& tr = good.problem->trajectory();
      if (to > tr.duration() + 1e-9) {
        stop_reason = "the last successful plan (from t = " + std::to_string(good_start) + " s) ran out";
        std::cerr << "vertebra-mpc: " << stop_reason << "\n";
        break;
      }
      const int rows = std::max(1, static_cast<int>(std::llround(period * rate)));
      for (int r = 0; r < rows; ++r) {
        const double tl = CanonicalTime(from + period * r / rows);
        TrajectorySample smp;
        tr.Sample(tl, &smp);
        exec << t + (tl - from) << "," << smp.r.x() << "," << smp.r.y() << "," << smp.r.z() << "," << smp.theta.x()
             << "," << smp.theta.y() << "," << smp.theta.z() << "," << smp.r_d.x() << "," << smp.r_d.y() << ","
             << smp.r_d.z();
        for (int i = 0; i < kNumFeet; ++i)
          exec << "," << smp.p[i].x() << "," << smp.p[i].y() << "," << smp.p[i].z() << "," << (smp.contact[i] ? 1 : 0);
        exec << "," << k << "\n";
      }
      state = InitialStateFromTrajectory(tr, good.problem->schedule().initial_phase_time(), to);
      std::cerr << "vertebra-mpc: t " << std::fixed << std::setprecision(2) << t << " s  x " << std::setprecision(3)
                << state.position.x() << " y " << state.position.y() << "  " << rec.status.substr(0, 60)
                << (rec.dense_success ? " dense" : " not-dense") << "  " << std::setprecision(1) << wall_ms
                << " ms  inner " << rec.inner << std::defaultfloat << "\n";
      if (!velocity_mode && (state.position.head<2>() - goal).norm() <= goal_tolerance &&
          state.velocity.norm() <= 0.1) {
        reached = true;
        reached_time = CanonicalTime((k + 1) * period);
        break;
      }
    }
    exec.close();

    // replans.csv / replans.json
    std::ofstream csv(out_dir + "/replans.csv");
    csv << "index,t,wall_ms,inner_iterations,outer_iterations,refinements,status,dense_success,warm,"
           "guess_worst_violation,goal_x,goal_y,final_at_rest\n";
    nlohmann::json list = nlohmann::json::array();
    std::vector<double> warm_ms, cold_ms;
    int failures = 0;
    for (const ReplanRecord& r : records) {
      csv << r.index << "," << r.t << "," << r.wall_ms << "," << r.inner << "," << r.outer << "," << r.refinements
          << ",\"" << r.status << "\"," << (r.dense_success ? 1 : 0) << "," << (r.warm ? 1 : 0) << ","
          << (std::isnan(r.guess_violation) ? std::string("") : std::to_string(r.guess_violation)) << "," << r.goal_x
          << "," << r.goal_y << "," << (r.final_at_rest ? 1 : 0) << "\n";
      nlohmann::json j = {{"index", r.index}, {"t", r.t}, {"wall_ms", r.wall_ms}, {"inner_iterations", r.inner},
                          {"outer_iterations", r.outer}, {"refinements", r.refinements}, {"status", r.status},
                          {"dense_success", r.dense_success}, {"warm", r.warm},
                          {"goal", {r.goal_x, r.goal_y}}, {"final_at_rest", r.final_at_rest}};
      if (!std::isnan(r.guess_violation)) j["guess_worst_violation"] = r.guess_violation;
      list.push_back(j);
      (r.warm ? warm_ms : cold_ms).push_back(r.wall_ms);
      if (r.status != "success" || !r.dense_success) ++failures;
    }
    std::ofstream(out_dir + "/replans.json") << list.dump(2) << "\n";
    nlohmann::json summary;
    summary["robot"] = base.robot;
    summary["gait"] = base.gait;
    summary["period_s"] = period;
    summary["horizon_s"] = horizon;
    summary["mode"] = velocity_mode ? "velocity" : "goal";
    if (velocity_mode) summary["velocity_command"] = velocity;
    else summary["goal"] = {goal.x(), goal.y()};
    summary["goal_reached"] = reached;
    if (reached) summary["reached_time_s"] = reached_time;
    summary["final_position"] = {state.position.x(), state.position.y(), state.position.z()};
    summary["final_velocity"] = {state.velocity.x(), state.velocity.y(), state.velocity.z()};
    if (!velocity_mode) summary["final_goal_error_m"] = (state.position.head<2>() - goal).norm();
    summary["replans"] = records.size();
    summary["replans_not_successful_or_not_dense"] = failures;
    if (!stop_reason.empty()) summary["stopped"] = stop_reason;
    summary["warm_start"] = !cold;
    summary["wall_ms"] = {{"median_warm", Percentile(warm_ms, 0.5)}, {"p99_warm", Percentile(warm_ms, 0.99)},
                          {"median_cold", Percentile(cold_ms, 0.5)}, {"max", Percentile(warm_ms.empty() ? cold_ms : warm_ms, 1.0)}};
    if (push_replan >= 0) {
      nlohmann::json around = nlohmann::json::array();
      for (const ReplanRecord& r : records)
        if (std::abs(r.index - push_replan) <= 3)
          around.push_back({{"index", r.index}, {"t", r.t}, {"wall_ms", r.wall_ms}, {"inner_iterations", r.inner},
                            {"status", r.status}, {"dense_success", r.dense_success}});
      summary["push"] = {{"time_s", push_time}, {"velocity", {push.x(), push.y()}}, {"replan", push_replan},
                         {"replans_around", around}};
    }
    // NaN statistics (no warm replans) become null.
    for (auto& [k, v] : summary["wall_ms"].items())
      if (v.is_number() && !std::isfinite(v.get<double>())) v = nullptr;
    std::ofstream(out_dir + "/summary.json") << summary.dump(2) << "\n";
    std::cout << summary.dump(2) << "\n";
    if (velocity_mode) return failures == 0 ? 0 : 3;
    return reached ? 0 : 3;
  } catch (const std::exception& e) {
    std::cerr << "vertebra-mpc: internal error: " << e.what() << "\n";
    return 1;
  }
}
