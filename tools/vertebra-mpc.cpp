// vertebra-mpc: a receding-horizon loop around the planner (README, "Replanning").
//
// From a start state (default: standing at rest at the origin) it replans every
// --period seconds with a horizon of --horizon seconds toward a goal (--goal-x/--goal-y)
// or along a velocity command (--velocity), each replan warm-started from the previous
// plan shifted by the period (its curves, multipliers and penalties: PlanWarmStart), and "executes" the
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
// --server NAME: every replan is a Plan request to vertebra-server NAME over DDS
// (--domain, --profiles, --profile-name as vertebra-client), warm-started from the
// server's cached plan in force by id (Plan request warm_start_id / warm_start_elapsed);
// a replan without a reply (server gone) counts as failed and the robot goes on along
// the plan in force, and a server without that plan (restarted) plans from a cold start
// (replans.csv: warm_note). --cold: both; --curves-only: in process only.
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
#include "mpc/mpc_loop.h"
#include "vertebra/common/allocator.h"
#include "vertebra/common/finite_json.h"
#include "vertebra/job/plan_job.h"
#include "vertebra/terrain/terrain_factory.h"
#ifdef VERTEBRA_MPC_WITH_SERVICE
#include "mpc/remote_replanner.h"
#endif

namespace {

using namespace vertebra;
using mpc::Percentile;
using mpc::ReplanRecord;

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
  vertebra::TuneAllocatorForPlanning();  // common/allocator.h
  CLI::App app{"Receding-horizon replanning loop: replans every --period toward a goal, executing each plan's "
               "first period, and writes executed.csv, replans.csv, replans.json and summary.json to --out.\n"
               "Exit codes: 0 goal reached; 3 not reached within --max-sim-time; 2 bad input."};
  std::string config_file, robot = "spot_articulated", gait = "trot", out_dir, push_text;
  double period = 0.05, horizon = 1.0, goal_x = NAN, goal_y = 0.0, velocity = NAN, speed = 0.8;
  double push_time = NAN, max_sim_time = NAN, replan_time = 2.0, rate = 100.0, goal_tolerance = 0.05;
  bool cold = false, carry_multipliers = false, curves_only = false;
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
  app.add_flag("--curves-only", curves_only,
               "warm start the curves only, the multipliers from zero and the penalties from 1 (for comparison; "
               "in process only)");
  app.add_flag("--carry-multipliers", carry_multipliers,
               "the default: warm start the curves, multipliers and penalties (kept for scripts that pass it)");
  std::string server, profiles, profile_name = "vertebra_loopback";
  int domain = 0;
  double discovery_s = 10.0;
  app.add_option("--server", server, "replan on this vertebra-server over DDS (warm starts by id from its cache)");
  app.add_option("--domain", domain, "--server: DDS domain id (default 0)")->check(CLI::Range(0, 232));
  app.add_option("--profiles", profiles, "--server: Fast DDS XML profiles file (default: the shipped file)");
  app.add_option("--profile-name", profile_name, "--server: participant profile (default vertebra_loopback)");
  app.add_option("--discovery-timeout", discovery_s, "--server: how long to wait for the server [s] (default 10)");
  app.add_option("--out", out_dir, "output directory")->required();
  if (const std::optional<int> exit_code = vertebra::cli::ParseOrExitCode(app, argc, argv)) return *exit_code;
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
  if (!server.empty() && curves_only) return bad("--curves-only: in process only (not with --server)");
  if (curves_only && carry_multipliers) return bad("--curves-only and --carry-multipliers exclude each other");
  if (!(discovery_s > 0.0 && discovery_s <= 600.0)) return bad("--discovery-timeout: must be in (0, 600] s");
#ifndef VERTEBRA_MPC_WITH_SERVICE
  if (!server.empty()) return bad("--server: this vertebra-mpc was built without the DDS service layer");
#endif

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
    mpc::LoopOptions lo;
    lo.base = base;
    lo.period = period;
    lo.horizon = horizon;
    lo.velocity_mode = velocity_mode;
    lo.velocity = velocity_mode ? velocity : 0.0;
    lo.goal = goal;
    lo.speed = speed;
    lo.push = !push_text.empty();
    lo.push_time = lo.push ? push_time : 0.0;
    lo.push_velocity = push;
    lo.max_sim_time = max_sim_time;
    lo.rate = rate;
    lo.goal_tolerance = goal_tolerance;
    lo.cold = cold;
    lo.executed = &exec;
    lo.log = &std::cerr;
    std::unique_ptr<mpc::Replanner> replanner;
    if (server.empty()) {
      replanner = std::make_unique<mpc::LocalReplanner>(*model, !curves_only);
    } else {
#ifdef VERTEBRA_MPC_WITH_SERVICE
      service::VertebraClientOptions co;
      co.node.domain_id = domain;
      co.node.profiles_file = profiles.empty() ? service::DefaultProfilesFile() : profiles;
      co.node.participant_profile = profile_name;
      co.discovery_timeout = std::chrono::milliseconds(static_cast<int64_t>(discovery_s * 1000));
      auto client = service::VertebraClient::Create(co);
      if (!client.ok()) return bad("--server: " + client.status().message());
      std::shared_ptr<service::VertebraClient> shared(std::move(client).value());
      if (!shared->WaitForServers(1, co.discovery_timeout)) {
        std::cerr << "vertebra-mpc: --server: no plan server on domain " << domain << " within " << discovery_s
                  << " s\n";
        return 7;
      }
      replanner = std::make_unique<mpc::RemoteReplanner>(shared, server, *model, replan_time + 5.0);
#endif
    }
    const InitialState start = RestInitialState(**model, **terrain, start_x, start_y, base.initial_yaw);
    mpc::LoopResult loop = mpc::RunLoop(lo, start, replanner.get());
    exec.close();
    const std::vector<ReplanRecord>& records = loop.records;
    const bool reached = loop.reached;
    const double reached_time = loop.reached_time;
    const int push_replan = loop.push_replan;
    const std::string& stop_reason = loop.stop_reason;
    const InitialState& state = loop.final_state;

    // replans.csv / replans.json
    std::ofstream csv(out_dir + "/replans.csv");
    csv << "index,t,wall_ms,inner_iterations,outer_iterations,refinements,status,dense_success,warm,"
           "guess_worst_violation,goal_x,goal_y,final_at_rest,server_solve_ms,warm_note\n";
    nlohmann::json list = nlohmann::json::array();
    std::vector<double> warm_ms, cold_ms;
    int failures = 0;
    auto unquoted = [](std::string text) {
      std::replace(text.begin(), text.end(), '"', '\'');
      return text;
    };
    for (const ReplanRecord& r : records) {
      const mpc::ReplanOutcome& o = r.outcome;
      csv << r.index << "," << r.t << "," << r.wall_ms << "," << o.inner << "," << o.outer << "," << o.refinements
          << ",\"" << unquoted(o.status) << "\"," << (o.dense_success ? 1 : 0) << "," << (o.warm ? 1 : 0) << ","
          << (std::isnan(o.guess_violation) ? std::string("") : std::to_string(o.guess_violation)) << "," << r.goal_x
          << "," << r.goal_y << "," << (r.final_at_rest ? 1 : 0) << ","
          << (std::isnan(o.solve_ms) ? std::string("") : std::to_string(o.solve_ms)) << ",\"" << unquoted(o.warm_note)
          << "\"\n";
      nlohmann::json j = {{"index", r.index}, {"t", r.t}, {"wall_ms", r.wall_ms}, {"inner_iterations", o.inner},
                          {"outer_iterations", o.outer}, {"refinements", o.refinements}, {"status", o.status},
                          {"dense_success", o.dense_success}, {"warm", o.warm},
                          {"goal", {r.goal_x, r.goal_y}}, {"final_at_rest", r.final_at_rest}};
      if (!std::isnan(o.guess_violation)) j["guess_worst_violation"] = o.guess_violation;
      if (!std::isnan(o.solve_ms)) j["server_solve_ms"] = o.solve_ms;
      if (!o.warm_note.empty()) j["warm_note"] = o.warm_note;
      list.push_back(j);
      (o.warm ? warm_ms : cold_ms).push_back(r.wall_ms);
      if (o.status != "success" || !o.dense_success) ++failures;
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
    // Curves, multipliers and penalties (PlanWarmStart; the server does the same), or
    // the curves only (--curves-only).
    summary["warm_start_multipliers"] = !cold && !curves_only;
    summary["replanner"] = server.empty() ? "in-process" : "server '" + server + "' over DDS";
    summary["wall_ms"] = {{"median_warm", Percentile(warm_ms, 0.5)}, {"p99_warm", Percentile(warm_ms, 0.99)},
                          {"median_cold", Percentile(cold_ms, 0.5)}, {"max", Percentile(warm_ms.empty() ? cold_ms : warm_ms, 1.0)}};
    if (push_replan >= 0) {
      nlohmann::json around = nlohmann::json::array();
      for (const ReplanRecord& r : records)
        if (std::abs(r.index - push_replan) <= 3)
          around.push_back({{"index", r.index}, {"t", r.t}, {"wall_ms", r.wall_ms},
                            {"inner_iterations", r.outcome.inner}, {"status", r.outcome.status},
                            {"dense_success", r.outcome.dense_success}});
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
