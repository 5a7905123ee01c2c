#include "bench/replan.h"

#include "../cli_checks.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "mpc/mpc_loop.h"
#include "vertebra/job/plan_job.h"
#include "vertebra/terrain/terrain_factory.h"
#ifdef VERTEBRA_BENCH_WITH_SERVICE
#include "mpc/remote_replanner.h"
#include "vertebra/service/node.h"
#include "vertebra/service/plan_server.h"
#endif

namespace vertebra::bench {
namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// "Model name" of lscpu (the machine model quoted with every timing).
std::string LscpuModel() {
  std::string model = "unknown";
  if (FILE* p = popen("lscpu 2>/dev/null", "r")) {
    char line[512];
    while (std::fgets(line, sizeof line, p)) {
      std::string l(line);
      if (l.rfind("Model name:", 0) != 0) continue;
      l = l.substr(11);
      const auto a = l.find_first_not_of(" \t"), b = l.find_last_not_of(" \t\r\n");
      if (a != std::string::npos) model = l.substr(a, b - a + 1);
      break;
    }
    pclose(p);
  }
  return model;
}

// One set of replan times [ms] with their outcomes.
struct Series {
  explicit Series(std::string n) : name(std::move(n)) {}
  std::string name;
  std::vector<double> ms;          // the time that is compared (in process: the job; DDS: the round trip)
  std::vector<double> server_ms;   // over DDS: the server's solve time
  std::vector<int> inner;
  int success = 0, dense = 0;
  void Add(double t, const mpc::ReplanOutcome& o) {
    ms.push_back(t);
    if (!std::isnan(o.solve_ms)) server_ms.push_back(o.solve_ms);
    inner.push_back(o.inner);
    success += o.success ? 1 : 0;
    dense += o.success && o.dense_success ? 1 : 0;
  }
  nlohmann::json Json() const {
    auto stat = [](const std::vector<double>& v) -> nlohmann::json {
      if (v.empty()) return nullptr;
      return {{"median", mpc::Percentile(v, 0.5)}, {"p99", mpc::Percentile(v, 0.99)},
              {"max", mpc::Percentile(v, 1.0)}, {"count", v.size()}};
    };
    std::vector<double> it(inner.begin(), inner.end());
    nlohmann::json j = {{"ms", stat(ms)}, {"inner_iterations", stat(it)}, {"success", success},
                        {"dense_success", dense}, {"replans", ms.size()}, {"per_replan_ms", ms}};
    if (!server_ms.empty()) j["server_solve_ms"] = stat(server_ms);
    return j;
  }
};

// Whether runs 3 and 4 (over DDS) take place in this build and with these flags.
bool HasDds(bool no_dds) {
#ifdef VERTEBRA_BENCH_WITH_SERVICE
  return !no_dds;
#else
  (void)no_dds;
  return false;
#endif
}

void PrintRow(const Series& s) {
  if (s.ms.empty()) return;
  std::printf("  %-29s %5zu  %9.1f  %9.1f  %9.1f  %6.0f  %4d/%-4d", s.name.c_str(), s.ms.size(),
              mpc::Percentile(s.ms, 0.5), mpc::Percentile(s.ms, 0.99), mpc::Percentile(s.ms, 1.0),
              mpc::Percentile(std::vector<double>(s.inner.begin(), s.inner.end()), 0.5), s.dense,
              static_cast<int>(s.ms.size()));
  if (!s.server_ms.empty()) std::printf("  server solve median %.1f ms", mpc::Percentile(s.server_ms, 0.5));
  std::printf("\n");
}

}  // namespace

int RunReplanBench(int argc, char** argv) {
  CLI::App app{"vertebra-bench --replan: replan times of the receding-horizon loop, warm versus cold, in process "
               "and over DDS (tools/bench/replan.h)."};
  bool replan_flag = false, joint_families = false, no_dds = false;
  double distance = 3.0, speed = 0.8, period = 0.05, horizon = 1.0, replan_time = 2.0, server_timeout = 15.0;
  std::string robot = "spot_articulated", server, out;
  int domain = 10 + static_cast<int>(::getpid() % 220);
  app.add_flag("--replan", replan_flag, "this mode");
  app.add_option("--distance", distance, "goal distance ahead [m] (default 3)");
  app.add_option("--speed", speed, "travel speed [m/s] (default 0.8)");
  app.add_option("--period", period, "replan period [s] (default 0.05)");
  app.add_option("--horizon", horizon, "horizon [s] (default 1)");
  app.add_option("--replan-time", replan_time, "solver budget per replan [s] (default 2)");
  app.add_option("--robot", robot, "robot id (default spot_articulated)");
  app.add_flag("--joint-families", joint_families, "keep the joint-space families on (default off)");
  app.add_flag("--no-dds", no_dds, "in process only");
  app.add_option("--server", server, "over DDS: this running vertebra-server instead of one in this process");
  app.add_option("--domain", domain, "DDS domain (default: from the process id; with --server: its domain)")
      ->check(CLI::Range(0, 232));
  app.add_option("--server-timeout", server_timeout, "how long to wait for the plan server [s] (default 15)");
  app.add_option("--out", out, "results JSON");
  if (const std::optional<int> exit_code = vertebra::cli::ParseOrExitCode(app, argc, argv)) return *exit_code;
  auto bad = [](const std::string& m) {
    std::fprintf(stderr, "vertebra-bench --replan: %s\n", m.c_str());
    return 2;
  };
  for (auto [name, v] : {std::pair<const char*, double>{"--distance", distance}, {"--speed", speed},
                         {"--period", period}, {"--horizon", horizon}, {"--replan-time", replan_time},
                         {"--server-timeout", server_timeout}})
    if (!std::isfinite(v) || v <= 0.0) return bad(std::string(name) + ": must be a finite number > 0");
  if (!IsOnTickGrid(period) || !IsOnTickGrid(horizon) || !(horizon > period))
    return bad("--period, --horizon: on the 0.1 ms grid, horizon > period");
  if (distance > 20.0) return bad("--distance: at most 20 m");
  if (server_timeout > 600.0) return bad("--server-timeout: at most 600 s");
#ifndef VERTEBRA_BENCH_WITH_SERVICE
  if (!no_dds) {
    std::fprintf(stderr, "vertebra-bench --replan: built without the DDS service layer: in process only\n");
    no_dds = true;
  }
#endif
  try {
    ProblemConfig base;
    base.robot = robot;
    base.gait = "trot";
    base.duration = horizon;
    base.cycle_rule = "fixed";
    base.max_time = replan_time;
    base.threads = 1;
    if (!joint_families) {
      base.joint_limits.leg_position = base.joint_limits.leg_velocity = false;
      base.joint_limits.leg_torque = base.joint_limits.torso_torque = false;
    }
    auto model = LoadRobot(robot);
    if (!model.ok()) return bad("--robot: " + model.status().message());
    auto terrain = MakeTerrain(base.terrain, base.terrain_params);
    if (!terrain.ok()) return bad(terrain.status().message());
    mpc::LoopOptions lo;
    lo.base = base;
    lo.period = period;
    lo.horizon = horizon;
    lo.goal = Vec2(distance, 0.0);
    lo.speed = speed;
    lo.max_sim_time = 2.0 * distance / speed + 3.0;
    const InitialState start = RestInitialState(**model, **terrain, 0.0, 0.0, 0.0);
    const std::string cpu = LscpuModel();
    nlohmann::json results = {{"mode", "replan"},
                              {"cpu_model", cpu},
                              {"hardware_threads", std::thread::hardware_concurrency()},
                              {"robot", robot},
                              {"gait", "trot"},
                              {"distance_m", distance},
                              {"speed_mps", speed},
                              {"period_s", period},
                              {"horizon_s", horizon},
                              {"replan_time_s", replan_time},
                              {"joint_families", joint_families},
                              {"solver_threads", 1}};

#ifdef VERTEBRA_BENCH_WITH_SERVICE
    // The DDS side first (a missing --server fails before any solve): the server's
    // participant (unless --server) and the client's, and discovery.
    std::shared_ptr<service::Node> server_node;
    std::unique_ptr<service::PlanServer> plan_server;
    std::shared_ptr<service::VertebraClient> shared;
    std::string target = server;
    const std::string profile = "vertebra_loopback";
    if (!no_dds) {
      if (server.empty()) {
        service::NodeOptions no;
        no.domain_id = domain;
        no.profiles_file = service::DefaultProfilesFile();
        no.participant_profile = profile;
        no.participant_name = "vertebra-bench-server";
        auto node = service::Node::Create(no);
        if (!node.ok()) return bad("--domain: cannot create the server participant: " + node.status().message());
        server_node = *node;
        service::PlanServerConfig sc;
        sc.name = "bench-replan-" + std::to_string(::getpid());
        sc.domain = domain;
        sc.robots = {robot};
        sc.workers = 1;
        sc.threads_per_job = 1;
        auto created = service::PlanServer::Create(server_node, sc);
        if (!created.ok()) return bad("cannot start the in-process server: " + created.status().message());
        plan_server = std::move(created).value();
        target = sc.name;
      }
      service::VertebraClientOptions co;
      co.node.domain_id = domain;
      co.node.profiles_file = service::DefaultProfilesFile();
      co.node.participant_profile = profile;
      co.node.participant_name = "vertebra-bench";
      co.discovery_timeout = std::chrono::milliseconds(static_cast<int64_t>(server_timeout * 1000.0));
      auto client = service::VertebraClient::Create(co);
      if (!client.ok()) return bad("cannot create the client participant: " + client.status().message());
      shared = std::move(client).value();
      bool found = false;
      const auto give_up = Clock::now() + co.discovery_timeout;
      while (!found && Clock::now() < give_up) {
        for (const auto& s : shared->PlanServerInfos()) found = found || (s.name == target && s.ready);
        if (!found) std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
      if (!found) {
        std::fprintf(stderr, "vertebra-bench --replan: no plan server '%s' on domain %d within %.3g s\n",
                     target.c_str(), domain, server_timeout);
        return 7;
      }
    }
#endif

    // 1. In process, warm.
    std::fprintf(stderr, "replan bench: in-process loop (warm)...\n");
    mpc::LocalReplanner local(*model, true);
    mpc::LoopResult loop = mpc::RunLoop(lo, start, &local);
    Series local_warm("in process, warm"), local_cold("in process, cold");
    for (const mpc::ReplanRecord& r : loop.records)
      if (r.outcome.warm) local_warm.Add(r.wall_ms, r.outcome);
    results["loop"] = {{"replans", loop.records.size()}, {"goal_reached", loop.reached},
                       {"stopped", loop.stop_reason}};
    // 1b. In process, warm from the curves only (multipliers from zero, penalties from 1):
    // what carrying the multipliers (the default, PlanWarmStart) is worth.
    std::fprintf(stderr, "replan bench: in-process loop (warm, curves only)...\n");
    mpc::LocalReplanner curves(*model, false);
    mpc::LoopResult curves_loop = mpc::RunLoop(lo, start, &curves);
    Series local_curves("in process, warm, curves only");
    for (const mpc::ReplanRecord& r : curves_loop.records)
      if (r.outcome.warm) local_curves.Add(r.wall_ms, r.outcome);
    results["loop_curves_only"] = {{"replans", curves_loop.records.size()},
                                   {"goal_reached", curves_loop.reached},
                                   {"stopped", curves_loop.stop_reason}};
    // 2. In process, cold: the same problems (with DDS, interleaved with run 4 below).
    auto solve_local_cold = [&](const mpc::ReplanRecord& r) {
      mpc::LocalReplanner cold(*model, false);
      const auto t0 = Clock::now();
      mpc::ReplanOutcome o = cold.Replan(r.config, false, 0.0);
      local_cold.Add(MsSince(t0), o);
    };
    const bool interleave_cold = HasDds(no_dds);
    if (!interleave_cold) {
      std::fprintf(stderr, "replan bench: the warm replans' problems cold in process...\n");
      for (const mpc::ReplanRecord& r : loop.records)
        if (r.outcome.warm) solve_local_cold(r);
    }
    std::vector<Series> all = {local_warm, local_curves};

#ifdef VERTEBRA_BENCH_WITH_SERVICE
    if (!no_dds) {
      // 3. Over DDS, warm.
      std::fprintf(stderr, "replan bench: loop over DDS (server '%s', domain %d)...\n", target.c_str(), domain);
      mpc::RemoteReplanner remote(shared, target, *model, replan_time + 10.0);
      mpc::LoopResult dds_loop = mpc::RunLoop(lo, start, &remote);
      Series dds_warm("DDS, warm"), dds_cold("DDS, cold");
      int differ = 0;
      for (size_t k = 0; k < dds_loop.records.size(); ++k) {
        const mpc::ReplanRecord& r = dds_loop.records[k];
        if (r.outcome.warm) dds_warm.Add(r.wall_ms, r.outcome);
        if (k >= loop.records.size() || loop.records[k].outcome.inner != r.outcome.inner) ++differ;
      }
      // 2 and 4. Run 1's problems cold, in process and over DDS in turns (which goes
      // first alternates), so that the machine's drift, which lasts seconds, falls on
      // both alike; the paired difference is what DDS adds to the same solve.
      std::fprintf(stderr, "replan bench: the warm replans' problems cold, in process and over DDS in turns...\n");
      std::vector<double> paired_extra;
      int turn = 0;
      for (const mpc::ReplanRecord& r : loop.records) {
        if (!r.outcome.warm) continue;
        auto solve_remote_cold = [&] {
          mpc::RemoteReplanner cold(shared, target, *model, replan_time + 10.0);
          const auto t0 = Clock::now();
          mpc::ReplanOutcome o = cold.Replan(r.config, false, 0.0);
          dds_cold.Add(MsSince(t0), o);
        };
        if (turn++ % 2 == 0) {
          solve_local_cold(r);
          solve_remote_cold();
        } else {
          solve_remote_cold();
          solve_local_cold(r);
        }
        // Only pairs that did the same work (the same inner iterations) are compared.
        if (local_cold.inner.back() == dds_cold.inner.back())
          paired_extra.push_back(dds_cold.ms.back() - local_cold.ms.back());
      }
      results["dds"] = {{"server", target},
                        {"in_process_server", server.empty()},
                        {"domain", domain},
                        {"profile", profile},
                        {"loop_replans", dds_loop.records.size()},
                        {"loop_goal_reached", dds_loop.reached},
                        {"replans_whose_iterations_differ_from_in_process", differ}};
      // Round trip minus the server's solve time, per warm replan.
      std::vector<double> overhead;
      for (size_t i = 0; i < dds_warm.ms.size() && i < dds_warm.server_ms.size(); ++i)
        overhead.push_back(dds_warm.ms[i] - dds_warm.server_ms[i]);
      if (!overhead.empty())
        results["dds"]["warm_round_trip_minus_server_solve_ms"] = {{"median", mpc::Percentile(overhead, 0.5)},
                                                                   {"p99", mpc::Percentile(overhead, 0.99)}};
      if (!paired_extra.empty())
        results["dds"]["cold_paired_extra_ms"] = {{"median", mpc::Percentile(paired_extra, 0.5)},
                                                  {"p99", mpc::Percentile(paired_extra, 0.99)},
                                                  {"pairs", paired_extra.size()}};
      all.push_back(local_cold);
      all.push_back(dds_warm);
      all.push_back(dds_cold);
      std::fprintf(stderr, "replan bench: %d of %zu DDS loop replans differ in iterations from the in-process loop\n",
                   differ, dds_loop.records.size());
      shared.reset();
      if (plan_server) plan_server->Shutdown();
    }
#endif
    if (!interleave_cold) all.push_back(local_cold);
    nlohmann::json series = nlohmann::json::object();
    for (const Series& s : all) series[s.name] = s.Json();
    results["series"] = series;
    std::printf("vertebra-bench --replan: %s, trot %.2f m at %.2f m/s, horizon %.3g s, period %.3g s, 1 solver thread, "
                "joint families %s; %s\n",
                robot.c_str(), distance, speed, horizon, period, joint_families ? "on" : "off", cpu.c_str());
    std::printf("  %-29s %5s  %9s  %9s  %9s  %6s  %s\n", "replans [ms]", "n", "median", "p99", "max", "inner",
                "dense ok");
    for (const Series& s : all) PrintRow(s);
    std::printf("  goal reached: warm %s (%zu replans), warm from the curves only %s (%zu replans)\n",
                loop.reached ? "yes" : "no", loop.records.size(), curves_loop.reached ? "yes" : "no",
                curves_loop.records.size());
    if (results.contains("dds") && results["dds"].contains("warm_round_trip_minus_server_solve_ms"))
      std::printf("  DDS round trip minus server solve (warm): median %.2f ms, p99 %.2f ms\n",
                  results["dds"]["warm_round_trip_minus_server_solve_ms"]["median"].get<double>(),
                  results["dds"]["warm_round_trip_minus_server_solve_ms"]["p99"].get<double>());
    if (results.contains("dds") && results["dds"].contains("cold_paired_extra_ms"))
      std::printf("  DDS minus in process, the same cold problem solved in turns: median %.2f ms, p99 %.2f ms "
                  "(%zu pairs with equal iterations)\n",
                  results["dds"]["cold_paired_extra_ms"]["median"].get<double>(),
                  results["dds"]["cold_paired_extra_ms"]["p99"].get<double>(),
                  results["dds"]["cold_paired_extra_ms"]["pairs"].get<std::size_t>());
    if (!out.empty()) {
      std::ofstream f(out);
      if (!f) return bad("--out: cannot write '" + out + "'");
      f << results.dump(2) << "\n";
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vertebra-bench --replan: internal error: %s\n", e.what());
    return 1;
  }
}

}  // namespace vertebra::bench
