// vertebra-bench --sweep (thesis Figure 5-2); see sweep.h.
#include "sweep.h"

#include "../cli_checks.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench/sweep_run.h"
#include "vertebra/problem/gait.h"
#include "vertebra/job/plan_job.h"
#ifdef VERTEBRA_BENCH_WITH_SERVICE
#include "bench/sweep_remote.h"
#endif

namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;
using vertebra::ProblemConfig;

std::string Trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

// "Model name" from lscpu, else "model name" from /proc/cpuinfo.
std::string CpuModel() {
  if (FILE* p = popen("lscpu 2>/dev/null", "r")) {
    char line[512];
    std::string model;
    while (std::fgets(line, sizeof line, p)) {
      const std::string l(line);
      if (l.rfind("Model name:", 0) == 0 && model.empty()) model = Trim(l.substr(11));
    }
    pclose(p);
    if (!model.empty()) return model;
  }
  std::ifstream in("/proc/cpuinfo");
  for (std::string l; std::getline(in, l);)
    if (l.rfind("model name", 0) == 0) {
      const auto c = l.find(':');
      if (c != std::string::npos) return Trim(l.substr(c + 1));
    }
  return "unknown";
}

std::string Now() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S%z", std::localtime(&t));
  return buf;
}

using Run = vertebra::bench::SweepRun;

Run Solve(const vertebra::RobotModelPtr& model, const std::string& robot, const std::string& gait, double distance,
          double duration, bool rigid, double max_time, int threads, bool joint_limits) {
  ProblemConfig c = vertebra::bench::SweepProblem(robot, gait, distance, duration, rigid, max_time, threads);
  vertebra::bench::SetJointLimitFamilies(joint_limits, &c);
  vertebra::PlanJobOptions o;
  o.model = model;
  Run r;
  r.gait = gait;
  r.distance = distance;
  r.duration = duration;
  r.rigid = rigid;
  r.joint_limits = joint_limits;
  const auto t0 = Clock::now();
  vertebra::PlanJobResult job = vertebra::RunPlanJob(c, o);
  r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  r.exit_code = job.exit_code;
  r.message = job.message;
  // report is null for input rejected before a problem was built (json::value would throw on null).
  r.status = job.report.is_object() ? job.report.value("status", std::string(job.problem ? "unknown" : "rejected"))
                                    : std::string("rejected");
  if (job.problem) {
    r.outer = job.solve.outer_iterations;
    r.inner = job.solve.inner_iterations;
    r.solve_time_s = job.solve.solve_time_s;
    r.variables = job.solve.num_parameters;
    r.residuals = job.solve.num_residuals;
    r.evaluation_s = job.solve.timing.evaluation_s;
    r.linear_solver_s = job.solve.timing.linear_solver_s;
    r.preprocess_s = job.solve.timing.preprocess_s;
    r.check_s = job.solve.timing.violation_check_s;
    r.build_s = job.build_s;
    r.dense_check_s = job.dense_check_s;
    r.refinement_rounds = static_cast<int>(job.refinements.size());
    int worst = -1;
    for (int f = 0; f < vertebra::kNumConstraintFamilies; ++f)
      if (job.solve.violations.count[f] > 0 && (worst < 0 || job.solve.violations.max[f] > job.solve.violations.max[worst]))
        worst = f;
    if (worst >= 0) {
      r.max_violation = job.solve.violations.max[worst];
      r.worst_family = vertebra::FamilyName(static_cast<vertebra::ConstraintFamily>(worst));
    }
  }
  return r;
}

json ToJson(const Run& r) {
  json j = {{"gait", r.gait},
            {"distance_m", r.distance},
            {"duration_s", r.duration},
            {"mode", r.rigid ? "rigid" : "articulated"},
            {"joint_limits", r.joint_limits},
            {"exit_code", r.exit_code},
            {"status", r.status},
            {"success", r.exit_code == vertebra::kExitSuccess},
            {"message", r.message},
            {"outer_iterations", r.outer},
            {"inner_iterations", r.inner},
            {"solve_time_s", r.solve_time_s},
            {"wall_time_s", r.wall_s},
            {"variables", r.variables},
            {"residuals", r.residuals}};
  if (std::isfinite(r.evaluation_s)) {
    j["timing"] = {{"evaluation_s", r.evaluation_s}, {"linear_solver_s", r.linear_solver_s},
                   {"preprocess_s", r.preprocess_s}, {"violation_check_s", r.check_s},
                   {"build_s", r.build_s},           {"dense_check_s", r.dense_check_s},
                   {"ms_per_inner_iteration", r.inner > 0 ? 1e3 * r.solve_time_s / r.inner : 0.0}};
    j["refinement_rounds"] = r.refinement_rounds;
  }
  if (std::isfinite(r.max_violation)) {
    j["max_violation"] = r.max_violation;
    j["worst_family"] = r.worst_family;
  } else {
    j["max_violation"] = nullptr;
  }
  if (r.attempts > 0) {  // solved by a server (--servers)
    j["server"] = r.server;
    j["server_instance"] = r.server_instance;
    j["request_id"] = r.request_id;
    j["attempts"] = r.attempts;
    j["queue_time_s"] = r.queue_time_s;
    j["round_trip_s"] = r.round_trip_s;
  }
  return j;
}

// The last column of a row: the worst family, and with `remote` (--servers)
// the server that answered, after the family padded to its longest name.
std::string LastColumns(const std::string& family, bool remote, const std::string& server) {
  if (!remote) return family;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-18s  %s", family.c_str(), server.c_str());
  return buf;
}

// ms/it: solve time per inner iteration; eval% / LA% / pre%: shares of the solve time
// in residual+Jacobian evaluation, linear algebra and Ceres' per-solve setup; ref: mesh
// refinement rounds.
void PrintHeader(bool remote = false) {
  std::printf("%-7s %8s %6s %-12s %-20s %5s %6s %9s %9s %6s %5s %5s %5s %3s %11s  %s\n", "gait", "dist[m]", "T[s]",
              "mode", "status", "outer", "inner", "solve[s]", "wall[s]", "ms/it", "eval%", "LA%", "pre%", "ref",
              "max_viol", LastColumns("worst family", remote, "server").c_str());
  std::fflush(stdout);
}

void PrintRow(const Run& r, bool remote = false) {
  char viol[32];
  if (std::isfinite(r.max_violation))
    std::snprintf(viol, sizeof viol, "%.3g", r.max_violation);
  else
    std::snprintf(viol, sizeof viol, "-");
  char split[64] = "     -     -     -     -   -";
  if (std::isfinite(r.evaluation_s) && r.solve_time_s > 0.0 && r.inner > 0) {
    const double pct = 100.0 / r.solve_time_s;
    std::snprintf(split, sizeof split, "%6.2f %5.0f %5.0f %5.0f %3d", 1e3 * r.solve_time_s / r.inner,
                  pct * r.evaluation_s, pct * r.linear_solver_s, pct * r.preprocess_s, r.refinement_rounds);
  }
  std::printf("%-7s %8.2f %6.2f %-12s %-20s %5d %6d %9.3f %9.3f %s %11s  %s\n", r.gait.c_str(), r.distance,
              r.duration, r.rigid ? "rigid" : "articulated", r.status.c_str(), r.outer, r.inner, r.solve_time_s,
              r.wall_s, split, viol, LastColumns(r.worst_family, remote, r.server).c_str());
  std::fflush(stdout);
}

// Whole-string integer in [lo, hi]; "1.5", "2x", "" and values outside fail.
bool ParseInt(const std::string& text, long lo, long hi, int* out) {
  const std::string t = Trim(text);
  if (t.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(t.c_str(), &end, 10);
  if (errno != 0 || end != t.c_str() + t.size() || v < lo || v > hi) return false;
  *out = static_cast<int>(v);
  return true;
}

// Whole-string finite number.
bool ParseDouble(const std::string& text, double* out) {
  const std::string t = Trim(text);
  if (t.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(t.c_str(), &end);
  if (errno != 0 || end != t.c_str() + t.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int RunSweep(int argc, char** argv) {
  CLI::App app{"vertebra-bench --sweep: feasibility sweep of thesis Figure 5-2 (gaits x final distances, "
               "T = 3 s, flat ground, rigid and articulated torso), the headline case (articulated bound, "
               "4 m in 3 s) timed alone, and optionally the horizon scaling of a 0.8 m/s trot.\n"
               "With --servers N the grid is solved by N (or more) vertebra-server processes on a DDS domain "
               "(Plan requests to \"any\" server, round-robin; busy replies retried); the headline and "
               "horizon-scaling runs are timings and stay in this process.\n"
               "Exit codes: 0 every run completed (whatever the solve statuses); 2 bad input; with --servers "
               "also 7 fewer than N servers discovered within --server-timeout, 8 some grid cell got no answer."};
  app.allow_windows_style_options(false);
  bool sweep_flag = false, horizon_scaling = false, no_grid = false;
  std::string out = "results.json", robot = "spot_articulated";
  std::vector<std::string> gaits = {"walk", "trot", "pace", "bound", "gallop"};
  std::vector<double> distances = {1, 2, 3, 4, 5, 6, 7};
  double duration = 3.0, max_time = 30.0;
  int headline_runs = 5, threads = 0;
  app.add_flag("--sweep", sweep_flag, "run the sweep (the dispatch flag of vertebra-bench)");
  app.add_option("--out", out, "JSON results file")->capture_default_str();
  app.add_option("--gaits", gaits, "comma-separated gaits")->delimiter(',')->capture_default_str();
  app.add_option("--distances", distances, "comma-separated final distances [m]")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--duration", duration, "horizon T of the grid [s]")->capture_default_str();
  app.add_option("--max-time", max_time, "wall-clock budget per solve [s]")->capture_default_str();
  app.add_option("--headline-runs", headline_runs, "runs of the headline case (median reported); 0 skips it")
      ->capture_default_str();
  std::string joint_limits = "on";
  app.add_option("--joint-limits", joint_limits,
                 "the four joint-space families (joint_limits.leg_position, leg_velocity, leg_torque, torso_torque): "
                 "on (their default) or off in every solve, or both: the headline alternates runs with them on and "
                 "off and reports both medians and their ratio (the grid and horizon runs then have them on)")
      ->capture_default_str();
  app.add_flag("--horizon-scaling", horizon_scaling, "also run trot at 0.8 m/s for T = 1.5, 3, 6, 12 s");
  app.add_flag("--no-grid", no_grid, "skip the gait x distance grid");
  bool profile = false;
  app.add_flag("--profile", profile,
               "print where the headline's time goes (evaluation, linear algebra, Ceres setup, violation checks, "
               "problem builds, dense checks, per refinement round) for its median run");
  app.add_option("--robot", robot, "robot id; the rigid mode is the same robot with --rigid")->capture_default_str();
  app.add_option("--threads", threads, "Ceres threads per solve (0: number of cores; with --servers the server "
                 "caps it at its threads_per_job, and 0 means that)")
      ->capture_default_str();
  // --servers and its companions are parsed here (strings), so that every bad value names its flag.
  std::string servers_arg, domain_arg, server_timeout_arg, in_flight_arg;
  app.add_option("--servers", servers_arg,
                 "solve the grid on at least N vertebra-server processes over DDS instead of in this process "
                 "(needs the service layer: VERTEBRA_BUILD_SERVICE)")
      ->type_name("N");
  app.add_option("--domain", domain_arg,
                 "with --servers: DDS domain id 0..232 (default 0, as vertebra-client and config/server.yaml)")
      ->type_name("D");
  app.add_option("--server-timeout", server_timeout_arg,
                 "with --servers: how long to wait for N live servers [s] (default 10)")
      ->type_name("S");
  app.add_option("--in-flight", in_flight_arg,
                 "with --servers: requests outstanding at once (default 2 x N: one solving and one queued per "
                 "single-worker server; raise it for servers with more workers)")
      ->type_name("K");
  if (const std::optional<int> exit_code = vertebra::cli::ParseOrExitCode(app, argc, argv)) return *exit_code;
  auto bad = [](const std::string& m) {
    std::cerr << "vertebra-bench --sweep: " << m << "\n";
    return 2;
  };
  for (const std::string& g : gaits) {
    auto t = vertebra::GaitTypeFromName(g);
    if (!t.ok()) return bad("--gaits: " + t.status().message());
  }
  for (double d : distances)
    if (!std::isfinite(d) || d < 0.0 || d > 100.0) return bad("--distances: each must be in [0, 100] m");
  if (!std::isfinite(duration) || !(duration > 0.0) || duration > 60.0)
    return bad("--duration: must be in (0, 60] s");
  if (!std::isfinite(max_time) || !(max_time > 0.0)) return bad("--max-time: must be a finite number > 0");
  if (headline_runs < 0 || headline_runs > 1000) return bad("--headline-runs: must be in 0..1000");
  if (threads < 0 || threads > 256) return bad("--threads: must be in 0..256");
  if (joint_limits != "on" && joint_limits != "off" && joint_limits != "both")
    return bad("--joint-limits: must be on, off or both, got '" + joint_limits + "'");
  const bool families = joint_limits != "off";
  const bool remote = app.count("--servers") > 0;
  int servers = 0, domain = 0, in_flight = 0;
  double server_timeout_s = 10.0;
  if (remote) {
    if (!ParseInt(servers_arg, 1, 1024, &servers))
      return bad("--servers: must be an integer in 1..1024, got '" + servers_arg + "'");
    if (app.count("--domain") && !ParseInt(domain_arg, 0, 232, &domain))
      return bad("--domain: must be an integer in 0..232, got '" + domain_arg + "'");
    if (app.count("--server-timeout") &&
        (!ParseDouble(server_timeout_arg, &server_timeout_s) || !(server_timeout_s > 0.0) || server_timeout_s > 3600.0))
      return bad("--server-timeout: must be a number of seconds in (0, 3600], got '" + server_timeout_arg + "'");
    if (app.count("--in-flight") && !ParseInt(in_flight_arg, 1, 100000, &in_flight))
      return bad("--in-flight: must be an integer in 1..100000, got '" + in_flight_arg + "'");
    if (no_grid) return bad("--servers: nothing to send with --no-grid (headline and horizon-scaling runs stay local)");
#ifndef VERTEBRA_BENCH_WITH_SERVICE
    return bad("--servers: this vertebra-bench was built without the DDS service layer (VERTEBRA_BUILD_SERVICE=OFF, "
               "or Fast DDS / fastddsgen not found); rebuild with -DVERTEBRA_BUILD_SERVICE=ON to use it");
#endif
  } else {
    for (const char* flag : {"--domain", "--server-timeout", "--in-flight"})
      if (app.count(flag)) return bad(std::string(flag) + ": only with --servers");
  }
  {
    std::ofstream probe(out, std::ios::app);
    if (!probe) return bad("--out: cannot write '" + out + "'");
  }
  auto model = vertebra::LoadRobot(robot);
  if (!model.ok()) return bad("--robot: " + model.status().message());

  const std::string cpu = CpuModel();
  std::printf("CPU: %s (%u hardware threads)\n", cpu.c_str(), std::thread::hardware_concurrency());
  std::printf("robot %s, flat ground, max_time %.1f s per solve, threads %d (0 = all), started %s\n",
              robot.c_str(), max_time, threads, Now().c_str());
  std::fflush(stdout);

  json results;
  results["schema_version"] = 1;
  results["cpu_model"] = cpu;
  results["hardware_threads"] = std::thread::hardware_concurrency();
  results["started"] = Now();
  results["robot"] = robot;
  results["model_hash"] = (*model)->hash();
  results["terrain"] = "flat";
  results["max_time_s"] = max_time;
  results["threads"] = threads;
  auto write = [&]() -> bool {
    std::ofstream f(out);
    if (!f) return false;
    f << results.dump(2) << "\n";
    return static_cast<bool>(f);
  };

  // Grid (Figure 5-2): for each gait and distance, rigid then articulated.
  int grid_exit = 0;
  if (!no_grid) {
    json grid = json::array();
    if (!remote) {
      std::printf("\n== Figure 5-2 grid: T = %.2f s, gaits x distances, rigid and articulated\n", duration);
      PrintHeader();
      for (const std::string& g : gaits)
        for (double d : distances)
          for (bool rigid : {true, false}) {
            const Run r = Solve(*model, robot, g, d, duration, rigid, max_time, threads, families);
            PrintRow(r);
            grid.push_back(ToJson(r));
            results["grid"] = grid;
            if (!write()) return bad("--out: cannot write '" + out + "'");
          }
    } else {
#ifdef VERTEBRA_BENCH_WITH_SERVICE
      // The same cells, in the same order, as the in-process grid.
      std::vector<ProblemConfig> problems;
      for (const std::string& g : gaits)
        for (double d : distances)
          for (bool rigid : {true, false}) {
            problems.push_back(vertebra::bench::SweepProblem(robot, g, d, duration, rigid, max_time, threads));
            vertebra::bench::SetJointLimitFamilies(families, &problems.back());
          }
      vertebra::bench::RemoteSweepOptions ro;
      ro.servers = servers;
      ro.domain = domain;
      ro.server_timeout_s = server_timeout_s;
      ro.in_flight = in_flight > 0 ? in_flight : 2 * servers;
      ro.max_time = max_time;
      std::printf("DDS domain %d: waiting up to %.1f s for %d plan server(s)\n", domain, server_timeout_s, servers);
      std::fflush(stdout);
      int connect_exit = 0;
      std::string error;
      auto sweeper = vertebra::bench::RemoteSweeper::Connect(ro, &connect_exit, &error);
      if (!sweeper) {
        std::cerr << "vertebra-bench --sweep: " << error << "\n";
        return connect_exit;
      }
      std::string names;
      for (const std::string& s : sweeper->servers()) names += (names.empty() ? "" : ", ") + s;
      std::printf("servers: %s; %zu requests, at most %d in flight\n", names.c_str(), problems.size(), ro.in_flight);
      std::printf("\n== Figure 5-2 grid: T = %.2f s, gaits x distances, rigid and articulated, on %zu server(s)\n",
                  duration, sweeper->servers().size());
      PrintHeader(true);
      bool write_failed = false;
      std::vector<Run> runs;
      json remote_info;
      grid_exit = sweeper->Run(
          problems,
          [&](size_t, const Run& r) {
            PrintRow(r, true);
            grid.push_back(ToJson(r));
            results["grid"] = grid;
            write_failed = write_failed || !write();
          },
          &runs, &remote_info);
      results["remote"] = remote_info;
      if (write_failed || !write()) return bad("--out: cannot write '" + out + "'");
      std::string per_server;
      for (const auto& [name, count] : remote_info["requests_per_server"].items())
        per_server += (per_server.empty() ? "" : ", ") + name + " " + std::to_string(count.get<int>());
      std::printf("requests per server: %s; busy replies retried: %d; %d/%zu cells answered; wall %.3f s\n",
                  per_server.empty() ? "none" : per_server.c_str(), remote_info["busy_replies"].get<int>(),
                  remote_info["answered"].get<int>(), problems.size(), remote_info["wall_time_s"].get<double>());
      if (grid_exit != 0)
        std::cerr << "vertebra-bench --sweep: " << (problems.size() - remote_info["answered"].get<size_t>())
                  << " grid cell(s) got no answer from a server (status busy, no_server, no_reply or client_error in "
                  << out << ")\n";
#endif
    }
    // Summary: the largest distance solved per gait and mode.
    std::printf("\nlargest distance solved (success) per gait:\n%-7s %12s %12s\n", "gait", "rigid", "articulated");
    json summary = json::object();
    for (const std::string& g : gaits) {
      double best[2] = {NAN, NAN};
      for (const json& j : grid)
        if (j["gait"] == g && j["success"].get<bool>()) {
          const int m = j["mode"] == "rigid" ? 0 : 1;
          const double d = j["distance_m"].get<double>();
          if (!(d <= best[m])) best[m] = d;
        }
      auto cell = [](double v) { return std::isfinite(v) ? std::to_string(v).substr(0, 4) + " m" : std::string("none"); };
      std::printf("%-7s %12s %12s\n", g.c_str(), cell(best[0]).c_str(), cell(best[1]).c_str());
      summary[g] = {{"rigid", std::isfinite(best[0]) ? json(best[0]) : json(nullptr)},
                    {"articulated", std::isfinite(best[1]) ? json(best[1]) : json(nullptr)}};
    }
    results["largest_distance_solved_m"] = summary;
    std::fflush(stdout);
  }

  // Headline case alone: articulated bound, 4 m in 3 s. With --joint-limits both,
  // runs with the joint-space families on and off alternate (on, off, on, ...), so
  // that both see the same machine load.
  if (headline_runs > 0) {
    std::vector<bool> modes = {families};
    if (joint_limits == "both") modes = {true, false};
    std::printf("\n== headline: articulated bound, 4 m in 3 s, %d runs%s, joint-space families %s\n", headline_runs,
                remote ? " (in this process: a timing)" : "",
                modes.size() == 2 ? "on and off, alternating" : (families ? "on" : "off"));
    PrintHeader();
    std::vector<std::vector<Run>> by_mode(modes.size());
    for (int i = 0; i < headline_runs; ++i)
      for (std::size_t k = 0; k < modes.size(); ++k) {
        const Run r = Solve(*model, robot, "bound", 4.0, 3.0, false, max_time, threads, modes[k]);
        PrintRow(r);
        by_mode[k].push_back(r);
      }
    std::vector<double> medians;
    for (std::size_t k = 0; k < modes.size(); ++k) {
      const std::vector<Run>& headline = by_mode[k];
      json runs = json::array();
      std::vector<double> solve_times, wall_times;
      int successes = 0;
      for (const Run& r : headline) {
        runs.push_back(ToJson(r));
        solve_times.push_back(r.solve_time_s);
        wall_times.push_back(r.wall_s);
        successes += r.exit_code == vertebra::kExitSuccess ? 1 : 0;
      }
      const double med = Median(solve_times), med_wall = Median(wall_times);
      medians.push_back(med);
      const char* label = modes[k] ? "joint-space families on" : "joint-space families off";
      if (profile && !headline.empty()) {
        // The run whose solve time is closest to the median.
        const Run* m = &headline[0];
        for (const Run& r : headline)
          if (std::abs(r.solve_time_s - med) < std::abs(m->solve_time_s - med)) m = &r;
        const double other = m->solve_time_s - m->evaluation_s - m->linear_solver_s - m->preprocess_s - m->check_s;
        auto line = [&](const char* what, double sec) {
          std::printf("  %-44s %8.3f s %6.1f %%\n", what, sec, 100.0 * sec / m->wall_s);
        };
        std::printf("profile of the median headline run, %s (%d outer, %d inner iterations, %d refinement rounds, "
                    "%.2f ms per inner iteration):\n",
                    label, m->outer, m->inner, m->refinement_rounds, 1e3 * m->solve_time_s / std::max(1, m->inner));
        line("residual + Jacobian evaluation", m->evaluation_s);
        line("linear algebra (J^T J, Cholesky, solves)", m->linear_solver_s);
        line("Ceres per-solve setup", m->preprocess_s);
        line("violation checks of the outer loop", m->check_s);
        line("rest of the solve (step logic, AL updates)", other);
        line("problem assembly (all rounds)", m->build_s);
        line("dense checks (all rounds)", m->dense_check_s);
        line("job wall time", m->wall_s);
      }
      std::printf("headline (%s) median solve time %.3f s (wall %.3f s; min %.3f, max %.3f), %d/%d successful\n",
                  label, med, med_wall, *std::min_element(solve_times.begin(), solve_times.end()),
                  *std::max_element(solve_times.begin(), solve_times.end()), successes, headline_runs);
      results[modes[k] || modes.size() == 1 ? "headline" : "headline_joint_limits_off"] = {
          {"gait", "bound"},       {"distance_m", 4.0},          {"duration_s", 3.0},
          {"mode", "articulated"}, {"joint_limits", modes[k]},   {"runs", runs},
          {"median_solve_time_s", med}, {"median_wall_time_s", med_wall}, {"successes", successes}};
    }
    if (medians.size() == 2) {
      const double ratio = medians[0] / medians[1];
      std::printf("headline median solve time, families on / off: %.2f\n", ratio);
      results["headline_on_off_solve_time_ratio"] = ratio;
    }
    if (!write()) return bad("--out: cannot write '" + out + "'");
    std::fflush(stdout);
  }

  // Horizon scaling: trot at 0.8 m/s average speed.
  if (horizon_scaling) {
    std::printf("\n== horizon scaling: articulated trot at 0.8 m/s (distance = 0.8 T)%s\n",
                remote ? " (in this process: a timing)" : "");
    PrintHeader();
    json scaling = json::array();
    for (double T : {1.5, 3.0, 6.0, 12.0}) {
      const Run r = Solve(*model, robot, "trot", 0.8 * T, T, false, max_time, threads, families);
      PrintRow(r);
      std::printf("        variables %d, residuals %d\n", r.variables, r.residuals);
      scaling.push_back(ToJson(r));
    }
    results["horizon_scaling"] = scaling;
    std::fflush(stdout);
  }
  results["finished"] = Now();
  if (!write()) return bad("--out: cannot write '" + out + "'");
  std::printf("\nwrote %s\n", out.c_str());
  return grid_exit;
}
