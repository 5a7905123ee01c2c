// vertebra-client: the command-line client of vertebra-server.
//
//   vertebra-client [--domain N] plan --gait bound --distance 2.5 --duration 3 --out DIR
//       [--config problem.yaml] [--robot ID] [--terrain NAME] [--rigid] [--max-time S] [--rate HZ]
//       [--deadline S] [--target NAME|any] [--timeout S] [--request-id ID] [--threads N] [--progress]
//   vertebra-client [--domain N] ik --plan DIR/plan.json [--rate 1000] [--out joints.csv] [--summary S] [--robot ID]
//       [--collocation-dt S] [--sigma-min X] [--condition-max X] [--no-model-accuracy] [--quiet] [--timeout S]
//       (whole plan, served by vertebra/joint_trajectory: writes the same joints.csv and summary JSON as
//       `vertebra-ik --plan DIR/plan.json ...` and prints the summary)
//   vertebra-client [--domain N] ik [--robot ID] [--base X,Y,Z] [--euler R,P,Y] [--torso Q...] [--feet 12 numbers]
//   vertebra-client [--domain N] ik [--robot ID] --base-pose x,y,z,roll,pitch,yaw [--torso q1,..] [--foot LF=x,y,z ...]
//       (one query, served by vertebra/ik; vertebra-ik's flags are accepted too; feet not given: the
//       nominal stance under the base; prints the joint vector as JSON)
//   vertebra-client [--domain N] bench-ik [--requests 10000] [--robot ID]   (round-trip latency)
//   vertebra-client [--domain N] cancel --id ID   (only the participant that sent a request may cancel it:
//       another process's request is refused, exit 10; Ctrl-C in `plan` cancels its own request)
//   vertebra-client [--domain N] servers [--wait S]   (default 2 s; name, instance, queue, busy/workers)
//   Global: [--security DIR [--identity NAME]]   DDS Security (DIR from tools/make-test-certs.sh;
//       identity default "client"); a secure client only talks to secure servers of the same CA.
//   vertebra-client [--domain N] bench-plan --requests N --concurrency C [--servers K] [problem flags]
//
// `plan` takes the problem flags of vertebra-solve and writes the same files
// (trajectory.csv, plan.json, report.json) to --out.
// Exit codes: 0 success; 2 bad request (the server's error names the field);
// 3 infeasible (plan), or some foot not reached (ik: at some sample of the
// plan, or in the single query, a foot was unreachable or held at a joint
// limit), or (ik --plan) a joint beyond a position, velocity or full-body
// torque limit; for --plan the files are still written, as vertebra-ik, which
// exits 3 in the same cases with the same one-line message; 4 time budget or
// deadline reached (best iterate written when there is one); 5 server busy;
// 6 cancelled; 7 no server discovered; 8 no reply within --timeout;
// 9 the server went away with the request in flight (with --target any the
// request is first resent once to another live server, said on stderr);
// 10 cancel refused (another participant's request); 1 internal error. (ik never exits 4 or 6: conversions have no deadline and
// no cancel.)
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "../cli_checks.h"
#include "vertebra/model/kinematics.h"
#include "vertebra/service/vertebra_client.h"
#include "view/view_html.h"

namespace {

using namespace vertebra;
using namespace vertebra::service;
using Clock = std::chrono::steady_clock;

constexpr int kExitNoServer = 7;
constexpr int kExitNoReply = 8;
constexpr int kExitServerLost = 9;  // the server went away with the request in flight
constexpr int kExitCancelRefused = 10;  // cancel: the request belongs to another participant

// SIGINT / SIGTERM during `plan`: the first one cancels the request (through
// this client's own participant, the only one allowed to), the second exits.
std::atomic<int> g_interrupts{0};
extern "C" void OnInterrupt(int) { g_interrupts.fetch_add(1); }

struct ProblemFlags {
  std::string config_file, robot, gait, terrain;
  double distance = NAN, duration = NAN, max_time = NAN, rate = NAN;
  bool rigid = false;
  int threads = -1;

  void Add(CLI::App* app) {
    app->add_option("--config", config_file, "YAML problem file (config/problems/*.yaml)");
    app->add_option("--robot", robot, "robot id the server has loaded (default spot_articulated)");
    app->add_option("--gait", gait, "stand, walk, trot, pace, bound, gallop or pronk");
    app->add_option("--distance", distance, "distance to travel along the heading [m]");
    app->add_option("--duration", duration, "horizon T [s]");
    app->add_option("--terrain", terrain, "flat, block, stairs, gap, slope, chimney or height_map");
    app->add_flag("--rigid", rigid, "no torso-joint variables (torso locked at nominal)");
    app->add_option("--max-time", max_time, "solver wall-clock budget [s]");
    app->add_option("--rate", rate, "trajectory.csv sample rate [Hz] (default 100)");
    app->add_option("--threads", threads, "solver threads (capped by the server; default: server's)");
  }
  // Like vertebra-solve; returns 0 or the exit code after printing the error.
  int Build(const CLI::App& app, ProblemConfig* config) const {
    if (!config_file.empty()) {
      Status s = LoadProblemFile(config_file, config);
      if (!s.ok()) {
        std::cerr << "vertebra-client: " << s.message() << "\n";
        return 2;
      }
    }
    if (!robot.empty()) config->robot = robot;
    if (!gait.empty()) config->gait = gait;
    if (!terrain.empty()) {
      config->terrain = terrain;
      config->terrain_params = {};
    }
    if (rigid) config->rigid = true;
    if (!std::isnan(distance)) config->distance = distance;
    if (!std::isnan(duration)) config->duration = duration;
    if (!std::isnan(max_time)) config->max_time = max_time;
    if (!std::isnan(rate)) config->output_rate = rate;
    if (threads >= 0) config->threads = threads;
    for (auto [name, v] : {std::pair<const char*, double>{"--distance", distance}, {"--duration", duration},
                           {"--max-time", max_time}, {"--rate", rate}}) {
      if (app.count(name) && !std::isfinite(v)) {
        std::cerr << "vertebra-client: " << name << ": must be a finite number\n";
        return 2;
      }
    }
    return 0;
  }
};

int ExitForStatus(const Status& s) {
  std::cerr << "vertebra-client: " << s.message() << "\n";
  if (s.code() == StatusCode::kUnavailable && s.message().rfind(kServerLostPrefix, 0) == 0) return kExitServerLost;
  if (s.code() == StatusCode::kUnavailable) {
    std::cerr << "vertebra-client: no vertebra-server discovered on this domain; is one running "
                 "(vertebra-server --config config/server.yaml --domain N) with the same --domain?\n";
    return kExitNoServer;
  }
  if (s.code() == StatusCode::kDeadlineExceeded) return kExitNoReply;
  if (s.code() == StatusCode::kInvalidArgument || s.code() == StatusCode::kNotFound ||
      s.code() == StatusCode::kFailedPrecondition)
    return 2;
  return 1;
}

// vertebra-ik's --foot NAME=x,y,z flags as foot index -> world position [m].
Result<std::map<int, Vec3>> ParseFootFlags(const std::vector<std::string>& flags) {
  std::map<int, Vec3> out;
  for (const std::string& f : flags) {
    const size_t eq = f.find('=');
    if (eq == std::string::npos) return InvalidArgument("--foot: expected NAME=x,y,z, got '" + f + "'");
    const std::string name = f.substr(0, eq);
    int foot = -1;
    for (int i = 0; i < kNumFeet; ++i)
      if (name == FootName(i)) foot = i;
    if (foot < 0) return InvalidArgument("--foot: unknown foot '" + name + "' (LF, RF, LH or RH)");
    if (out.count(foot)) return InvalidArgument("--foot: foot '" + name + "' given twice");
    std::vector<double> p;
    std::stringstream ss(f.substr(eq + 1));
    std::string item;
    while (std::getline(ss, item, ',')) {
      char* end = nullptr;
      const double v = std::strtod(item.c_str(), &end);
      if (item.empty() || end == item.c_str() || *end != '\0')
        return InvalidArgument("--foot " + name + ": '" + item + "' is not a number");
      if (!std::isfinite(v)) return InvalidArgument("--foot " + name + ": '" + item + "' is not finite");
      p.push_back(v);
    }
    if (p.size() != 3)
      return InvalidArgument("--foot " + name + ": expected 3 numbers, got " + std::to_string(p.size()));
    out[foot] = Vec3(p[0], p[1], p[2]);
  }
  return out;
}

// An IK request from flags; feet default to the nominal stance under the base,
// then `foot_overrides` (vertebra-ik's --foot) replace single feet.
Result<IkService::Request> MakeIkRequest(const std::string& robot, const std::vector<double>& base,
                                         const std::vector<double>& euler, const std::vector<double>& torso,
                                         const std::vector<double>& feet,
                                         const std::map<int, Vec3>& foot_overrides = {}) {
  IkService::Request r;
  r.robot(robot);
  if (base.size() != 3 || euler.size() != 3) return InvalidArgument("--base and --euler take 3 numbers each");
  vertebra_msgs::msg::Vec3 b, e;
  b.x(base[0]), b.y(base[1]), b.z(base[2]);
  e.x(euler[0]), e.y(euler[1]), e.z(euler[2]);
  r.base_position(b);
  r.base_euler(e);
  r.torso_joints(torso);
  std::vector<double> f = feet;
  if (f.empty()) {
    auto model = LoadRobot(robot);
    if (!model.ok()) return model.status().WithContext("--robot");
    KinematicsData data(**model);
    Eigen::VectorXd q = (*model)->nominal_joint_positions();
    for (size_t i = 0; i < torso.size() && i < static_cast<size_t>(q.size()); ++i) q[i] = torso[i];
    CalcForwardKinematics(**model, Vec3(euler[0], euler[1], euler[2]), Vec3(base[0], base[1], base[2]), q, &data);
    for (int k = 0; k < kNumFeet; ++k) {
      const Vec3 p = FootPosition(**model, data, k);
      f.insert(f.end(), {p.x(), p.y(), p.z()});
    }
  }
  if (f.size() != 3 * kNumFeet) return InvalidArgument("--feet takes 12 numbers (LF RF LH RH, x y z each)");
  for (const auto& [k, p] : foot_overrides) {
    f[3 * k] = p.x(), f[3 * k + 1] = p.y(), f[3 * k + 2] = p.z();
  }
  for (int k = 0; k < kNumFeet; ++k) {
    vertebra_msgs::msg::Vec3 p;
    p.x(f[3 * k]), p.y(f[3 * k + 1]), p.z(f[3 * k + 2]);
    r.feet().push_back(p);
  }
  return r;
}

// vertebra-ik's default summary path: <out stem>.summary.json next to --out.
std::string DefaultSummaryPath(const std::string& out) {
  std::filesystem::path p(out);
  return (p.parent_path() / (p.stem().string() + ".summary.json")).string();
}

struct WholePlanFlags {
  std::string plan, out, summary;
  double rate = kDefaultJointTrajectoryRateHz, collocation_dt = 0, sigma_min = 0, condition_max = 0;
  bool no_model_accuracy = false, quiet = false;
  double timeout_s = 60;
};

// `ik --plan`: the plan converted by a server; files as vertebra-ik writes them.
int WholePlan(VertebraClient& c, const CLI::App& ik, const WholePlanFlags& w, const std::string& robot,
              const std::string& target) {
  for (auto [name, v] : {std::pair<const char*, double>{"--rate", w.rate},
                         {"--collocation-dt", w.collocation_dt},
                         {"--sigma-min", w.sigma_min},
                         {"--condition-max", w.condition_max}}) {
    if (ik.count(name) && !(std::isfinite(v) && v > 0.0)) {
      std::cerr << "vertebra-client: " << name << ": must be a finite number > 0\n";
      return 2;
    }
  }
  if (!(std::isfinite(w.timeout_s) && w.timeout_s > 0 && w.timeout_s < 86400)) {
    std::cerr << "vertebra-client: --timeout: must be in (0, 86400) s\n";
    return 2;
  }
  std::ifstream in(w.plan, std::ios::binary);
  if (!in) {
    std::cerr << "vertebra-client: --plan: " << w.plan << ": cannot open the plan file\n";
    return 2;
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    std::cerr << "vertebra-client: --plan: " << w.plan << ": read failed\n";
    return 2;
  }
  JointTrajectoryService::Request request = MakeJointTrajectoryRequest(text.str(), w.rate);
  if (ik.count("--robot")) request.robot(robot);
  if (ik.count("--collocation-dt")) request.collocation_dt(w.collocation_dt);
  if (ik.count("--sigma-min")) request.sigma_min(w.sigma_min);
  if (ik.count("--condition-max")) request.condition_max(w.condition_max);
  request.model_accuracy(!w.no_model_accuracy);
  const std::string out =
      w.out.empty() ? (std::filesystem::path(w.plan).parent_path() / "joints.csv").string() : w.out;
  const std::string summary = w.summary.empty() ? DefaultSummaryPath(out) : w.summary;

  auto reply = c.JointTrajectory(std::move(request), target,
                                 std::chrono::milliseconds(static_cast<int64_t>(w.timeout_s * 1000))).get();
  if (!reply.ok()) return ExitForStatus(reply.status());
  const JointTrajectoryService::Response& r = *reply;
  const std::string server = r.info().server_name();
  if (r.code() == kPlanBadRequest) {
    std::cerr << "vertebra-client: server '" << server << "' rejected the request: " << r.message() << "\n";
    return 2;
  }
  if (r.code() != kPlanOk && r.code() != kPlanInfeasible) {
    std::cerr << "vertebra-client: server '" << server << "': " << JointTrajectoryCodeName(r.code()) << ": "
              << r.message() << "\n";
    return r.code() == kPlanBusy ? kPlanBusy : 1;
  }
  Status s = WriteJointTrajectoryReply(r, out, summary, w.plan);
  if (!s.ok()) {
    // A reply whose sizes do not add up is the server's fault (1); a path we cannot write is ours (2).
    const bool bad_reply = s.message().rfind("reply field", 0) == 0;
    std::string label = s.message().rfind(out, 0) == 0 ? "--out: " : "--summary: ";
    if (bad_reply) label = "server '" + server + "': malformed ";
    std::cerr << "vertebra-client: " << label << s.message() << "\n";
    return bad_reply ? 1 : 2;
  }
  if (!w.quiet) {
    std::ifstream written(summary, std::ios::binary);
    std::cout << written.rdbuf();
  }
  std::cerr << "vertebra-client: server '" << server << "': " << JointTrajectoryCodeName(r.code()) << ": "
            << r.message() << " (server time " << r.convert_time_s() << " s); wrote " << out << ", " << summary
            << "\n";
  return r.code();
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5));
  return v[i];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Client of vertebra-server (DDS planner service).\n"
               "Exit codes: 0 success; 2 bad request; 3 infeasible; 4 time budget or deadline reached; "
               "5 server busy; 6 cancelled; 7 no server discovered; 8 no reply in time; 9 server lost; "
               "10 cancel refused (not this participant's request); 1 internal error."};
  app.require_subcommand(1);
  NodeOptions node_options;
  bool builtin_qos = false;
  double discovery_s = 5.0;
  app.add_option("--domain", node_options.domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--profiles", node_options.profiles_file, "Fast DDS XML profiles file (default: shipped file)");
  app.add_option("--profile-name", node_options.participant_profile, "participant profile in the XML file");
  app.add_flag("--builtin-qos", builtin_qos, "ignore XML profiles; use the built-in loopback QoS");
  app.add_option("--security", node_options.security_dir, "DDS Security directory (tools/make-test-certs.sh)");
  app.add_option("--identity", node_options.security_identity,
                 "certificate name in the security directory (default: client)");
  app.add_option("--discovery-timeout", discovery_s, "how long to wait for a server [s]");

  ProblemFlags problem;
  std::string out_dir, target = kAnyServer, request_id;
  double deadline_s = 0, timeout_s = 0;
  bool progress = false;
  CLI::App* plan = app.add_subcommand("plan", "plan one motion and write trajectory.csv, plan.json, report.json");
  problem.Add(plan);
  plan->add_option("--out", out_dir, "output directory")->required();
  plan->add_option("--deadline", deadline_s, "server-side deadline from receipt [s] (0: server default)");
  plan->add_option("--target", target, "server name or 'any'");
  plan->add_option("--timeout", timeout_s, "give up waiting for the reply after [s] (default deadline + 30)");
  plan->add_option("--request-id", request_id, "request id (for cancel); default generated");
  plan->add_flag("--progress", progress, "print the server's progress (one line per outer iteration)");
  bool plan_view = false;
  plan->add_flag("--view", plan_view, "also write OUT/view.html (vertebra-view) when a plan came back");

  std::string ik_robot = "spot_articulated";
  std::vector<double> ik_base = {0.0, 0.0, 0.509}, ik_euler = {0.0, 0.0, 0.0}, ik_torso, ik_feet, ik_base_pose;
  std::vector<std::string> ik_foot;
  WholePlanFlags whole;
  CLI::App* ik = app.add_subcommand(
      "ik", "whole plan (--plan: joints.csv + summary as vertebra-ik writes them) or one whole-robot IK query "
            "(prints the joint vector as JSON)");
  ik->add_option("--robot", ik_robot,
                 "robot id the server has loaded (single query default spot_articulated; --plan: the plan's)");
  ik->add_option("--plan", whole.plan, "whole plan: plan.json written by vertebra-solve (or vertebra-client plan)");
  ik->add_option("--rate", whole.rate, "--plan: output rate [Hz] (default 1000)");
  ik->add_option("--out", whole.out, "--plan: joints.csv path (default: next to the plan)");
  ik->add_option("--summary", whole.summary, "--plan: summary JSON path (default: <out stem>.summary.json)");
  ik->add_option("--collocation-dt", whole.collocation_dt,
                 "--plan: dynamics collocation spacing [s] (default: the plan's, else 0.1)");
  ik->add_option("--sigma-min", whole.sigma_min, "--plan: near-singular below this sigma_min [m/rad] (default 0.04)");
  ik->add_option("--condition-max", whole.condition_max,
                 "--plan: near-singular above this condition number (default 100)");
  ik->add_flag("--no-model-accuracy", whole.no_model_accuracy, "--plan: skip the CD / TRBD base-acceleration check");
  ik->add_flag("--quiet", whole.quiet, "--plan: do not print the summary");
  ik->add_option("--timeout", whole.timeout_s, "--plan: give up waiting for the reply after [s] (default 60)");
  ik->add_option("--base", ik_base, "base position r_IB x y z [m]")->expected(3)->delimiter(',');
  ik->add_option("--euler", ik_euler, "base orientation roll pitch yaw [rad]")->expected(3)->delimiter(',');
  ik->add_option("--base-pose", ik_base_pose, "as vertebra-ik: base x,y,z [m],roll,pitch,yaw [rad]")
      ->expected(6)
      ->delimiter(',');
  ik->add_option("--torso", ik_torso, "torso joint positions [rad] (default nominal)")->delimiter(',');
  ik->add_option("--feet", ik_feet, "12 world foot positions LF RF LH RH [m] (default nominal stance)")
      ->delimiter(',');
  ik->add_option("--foot", ik_foot, "as vertebra-ik: NAME=x,y,z world foot position [m] (repeat; others nominal)");
  ik->add_option("--target", target, "server name or 'any'");
  int bench_ik_requests = 10000;
  CLI::App* bench_ik = app.add_subcommand("bench-ik", "IK round-trip latency over N sequential requests");
  bench_ik->add_option("--robot", ik_robot, "robot id");
  bench_ik->add_option("--requests", bench_ik_requests, "number of requests")->check(CLI::Range(1, 10000000));
  bench_ik->add_option("--target", target, "server name or 'any'");

  std::string cancel_id;
  CLI::App* cancel = app.add_subcommand("cancel", "cancel a queued or running plan request");
  cancel->add_option("--id", cancel_id, "request id")->required();

  auto* servers_cmd = app.add_subcommand("servers", "list the live plan servers with their load");
  double servers_wait_s = 2.0;
  servers_cmd->add_option("--wait", servers_wait_s, "discovery time [s]: every server seen within it is listed")
      ->check(CLI::Range(0.0, 600.0));

  ProblemFlags bench_problem;
  int bench_requests = 20, bench_concurrency = 2;
  CLI::App* bench = app.add_subcommand("bench-plan", "plan throughput: N requests, C in flight");
  bench_problem.Add(bench);
  bench->add_option("--requests", bench_requests, "number of requests")->check(CLI::Range(1, 1000000));
  bench->add_option("--concurrency", bench_concurrency, "requests in flight")->check(CLI::Range(1, 1024));
  bench->add_option("--target", target, "server name or 'any'");
  int bench_servers = 1;
  bench->add_option("--servers", bench_servers, "wait until this many plan servers are live before timing")
      ->check(CLI::Range(1, 1000));

  if (const std::optional<int> exit_code = vertebra::cli::ParseOrExitCode(app, argc, argv)) return *exit_code;
  if (!(discovery_s > 0 && discovery_s < 3600)) {
    std::cerr << "vertebra-client: --discovery-timeout: must be in (0, 3600) s\n";
    return 2;
  }
  if (plan->parsed() && (!std::isfinite(deadline_s) || deadline_s < 0 || !std::isfinite(timeout_s) || timeout_s < 0)) {
    std::cerr << "vertebra-client: --deadline and --timeout must be finite numbers >= 0\n";
    return 2;
  }
  try {
    if (builtin_qos) {
      node_options.profiles_file.clear();
    } else if (node_options.profiles_file.empty()) {
      node_options.profiles_file = DefaultProfilesFile();
    }
    if (!node_options.security_dir.empty() && node_options.security_identity.empty())
      node_options.security_identity = "client";
    VertebraClientOptions options;
    options.node = node_options;
    options.node.participant_name = "vertebra-client";
    options.discovery_timeout = std::chrono::milliseconds(static_cast<int64_t>(discovery_s * 1000));
    auto client = VertebraClient::Create(options);
    if (!client.ok()) return ExitForStatus(client.status());
    VertebraClient& c = **client;

    if (plan->parsed()) {
      ProblemConfig config;
      if (int code = problem.Build(*plan, &config)) return code;
      if (progress) {
        Status s = c.SubscribeProgress([](const PlanProgress& p) {
          if (p.state() == kPlanRunning && p.outer_iteration() + p.inner_iterations() > 0) {
            std::cerr << "progress " << p.request_id() << " @" << p.server_name() << ": outer " << p.outer_iteration()
                      << "  inner " << p.inner_iterations() << "  cost " << std::setprecision(4) << p.cost()
                      << "  worst violation " << std::scientific << std::setprecision(1) << p.worst_violation()
                      << std::defaultfloat << "  t " << std::fixed << std::setprecision(3) << p.elapsed_s() << " s"
                      << std::defaultfloat << std::endl;
          }
        });
        if (!s.ok()) std::cerr << "vertebra-client: progress unavailable: " << s.message() << "\n";
      }
      PlanCallOptions call;
      call.target = target;
      call.deadline_s = deadline_s;
      call.request_id = request_id.empty() ? c.NewRequestId() : request_id;
      // At once, so that another shell can `vertebra-client cancel --id <id>`.
      std::cerr << "request " << call.request_id << std::endl;
      if (timeout_s > 0) call.timeout = std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000));
      call.on_resend = [](const std::string& lost, const std::string& next, int n, int max) {
        std::cerr << "vertebra-client: server '" << lost << "' lost with the request in flight; resent to server '"
                  << next << "' (resend " << n << " of " << max << ")" << std::endl;
      };
      std::signal(SIGINT, OnInterrupt);
      std::signal(SIGTERM, OnInterrupt);
      auto pending = c.Plan(config, call);
      bool cancel_sent = false;
      while (pending.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
        const int interrupts = g_interrupts.load();
        if (interrupts >= 2) {
          std::cerr << "vertebra-client: interrupted twice; exiting without the reply\n";
          return 130;
        }
        if (interrupts == 1 && !cancel_sent) {
          cancel_sent = true;
          std::cerr << "vertebra-client: interrupted: cancelling request " << call.request_id
                    << " (interrupt again to exit at once)" << std::endl;
          auto r = c.Cancel(call.request_id, options.discovery_timeout).get();
          if (!r.ok()) std::cerr << "vertebra-client: cancel: " << r.status().message() << "\n";
        }
      }
      auto reply = pending.get();
      if (!reply.ok()) return ExitForStatus(reply.status());
      const PlanReply& r = *reply;
      if (r.code == kPlanBadRequest) {
        std::cerr << "vertebra-client: server '" << r.server_name << "' rejected the request: " << r.message << "\n";
        return 2;
      }
      if (r.code == kPlanBusy || r.code == kPlanInternal) {
        std::cerr << "vertebra-client: server '" << r.server_name << "': " << PlanCodeName(r.code) << ": " << r.message
                  << "\n";
        return r.code;
      }
      Status w = WritePlanReply(r, out_dir);
      if (!w.ok()) {
        std::cerr << "vertebra-client: " << w.message() << "\n";
        return 2;
      }
      std::cerr << "vertebra-client: server '" << r.server_name << "': " << PlanCodeName(r.code) << ": " << r.message;
      if (r.has_plan)
        std::cerr << " (" << r.outer_iterations << " outer iterations; queue " << r.queue_time_s << " s, solve "
                  << r.solve_time_s << " s; worst violation " << r.worst_violation << ")";
      else
        std::cerr << " (no plan)";
      std::cerr << "\n";
      if (plan_view && r.has_plan) {
        const vertebra::view::ViewOutcome v = vertebra::view::WriteViewHtml(out_dir);
        std::cerr << "vertebra-client: " << (v.exit_code ? "--view: " + v.message : "view: " + v.html_path) << "\n";
        if (v.exit_code && r.code == 0) return v.exit_code;
      }
      return r.code;
    }

    if (ik->parsed() && !whole.plan.empty()) {
      for (const char* single : {"--base", "--euler", "--base-pose", "--torso", "--feet", "--foot"}) {
        if (ik->count(single)) {
          std::cerr << "vertebra-client: " << single
                    << ": a single-query flag; give either --plan or a single query\n";
          return 2;
        }
      }
      return WholePlan(c, *ik, whole, ik_robot, target);
    }
    if (ik->parsed()) {
      for (const char* whole_only : {"--rate", "--out", "--summary", "--collocation-dt", "--sigma-min",
                                     "--condition-max", "--no-model-accuracy", "--quiet", "--timeout"}) {
        if (ik->count(whole_only)) {
          std::cerr << "vertebra-client: " << whole_only << ": needs --plan\n";
          return 2;
        }
      }
      if (ik->count("--base-pose")) {
        if (ik->count("--base") || ik->count("--euler")) {
          std::cerr << "vertebra-client: --base-pose: give either --base-pose or --base/--euler\n";
          return 2;
        }
        ik_base.assign(ik_base_pose.begin(), ik_base_pose.begin() + 3);
        ik_euler.assign(ik_base_pose.begin() + 3, ik_base_pose.end());
      }
      if (ik->count("--foot") && ik->count("--feet")) {
        std::cerr << "vertebra-client: --foot: give either --foot NAME=x,y,z or --feet (12 numbers)\n";
        return 2;
      }
    }
    if (ik->parsed() || bench_ik->parsed()) {
      auto overrides = ParseFootFlags(ik_foot);
      if (!overrides.ok()) return ExitForStatus(overrides.status());
      auto request = MakeIkRequest(ik_robot, ik_base, ik_euler, ik_torso, ik_feet, *overrides);
      if (!request.ok()) return ExitForStatus(request.status());
      if (ik->parsed()) {
        auto r = c.Ik(*request, target, options.discovery_timeout + std::chrono::seconds(5)).get();
        if (!r.ok()) return ExitForStatus(r.status());
        if (r->code() == kPlanBadRequest || r->code() == kPlanInternal) {
          std::cerr << "vertebra-client: server '" << r->info().server_name() << "' rejected the request: "
                    << r->message() << "\n";
          return r->code();
        }
        nlohmann::json j;
        j["server"] = r->info().server_name();
        j["code"] = r->code();
        j["message"] = r->message();
        for (size_t i = 0; i < r->q().size() && i < r->joint_names().size(); ++i) j["q"][r->joint_names()[i]] = r->q()[i];
        for (const auto& f : r->feet())
          j["feet"].push_back({{"unreachable", f.unreachable()}, {"limit_clamped", f.limit_clamped()},
                               {"distance", f.distance()}});
        std::cout << j.dump(2) << "\n";
        return r->code();
      }
      if (!c.WaitForServers(1, options.discovery_timeout)) return ExitForStatus(Unavailable("no server discovered"));
      for (int i = 0; i < 100; ++i) c.Ik(*request, target).get();  // warm-up (discovery of every endpoint)
      std::vector<double> us;
      us.reserve(bench_ik_requests);
      int failed = 0;
      const auto start = Clock::now();
      for (int i = 0; i < bench_ik_requests; ++i) {
        const auto t0 = Clock::now();
        auto r = c.Ik(*request, target).get();
        us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
        if (!r.ok() || r->code() != 0) ++failed;
      }
      const double wall = std::chrono::duration<double>(Clock::now() - start).count();
      std::cout << "ik requests " << bench_ik_requests << "  failed " << failed << "  wall " << wall << " s\n"
                << "round trip median " << Percentile(us, 0.5) << " us  p99 " << Percentile(us, 0.99) << " us  max "
                << Percentile(us, 1.0) << " us\n";
      return failed == 0 ? 0 : 1;
    }

    if (cancel->parsed()) {
      auto r = c.Cancel(cancel_id, options.discovery_timeout).get();
      if (!r.ok()) return ExitForStatus(r.status());
      if (r->refused) {
        std::cerr << "vertebra-client: cancel " << cancel_id << " refused: " << r->message
                  << " (press Ctrl-C in the vertebra-client that sent it)\n";
        return kExitCancelRefused;
      }
      std::cout << (r->found ? "cancelled " : "not found ") << cancel_id << " (asked " << r->servers_asked.size()
                << " server(s))\n";
      return r->found ? 0 : 1;
    }

    if (app.got_subcommand("servers")) {
      // Every server announces itself every announce period (200 ms by
      // default); within the wait, every live one has been seen.
      std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int64_t>(servers_wait_s * 1000)));
      const auto servers = c.PlanServerInfos();
      if (servers.empty()) {
        return ExitForStatus(Unavailable("no plan server discovered on domain " +
                                         std::to_string(node_options.domain_id) + " within " +
                                         std::to_string(servers_wait_s) + " s"));
      }
      for (const auto& s : servers) {
        std::cout << s.name << "  " << s.instance << "  queue " << s.queue_length << "  busy " << s.workers_busy
                  << "/" << s.workers << "\n";
      }
      return 0;
    }

    if (bench->parsed()) {
      ProblemConfig config;
      if (int code = bench_problem.Build(*bench, &config)) return code;
      if (!c.WaitForServers(static_cast<size_t>(bench_servers), options.discovery_timeout)) {
        return ExitForStatus(Unavailable(bench_servers == 1 ? std::string("no plan server discovered")
                                                            : "fewer than " + std::to_string(bench_servers) +
                                                                  " plan servers discovered"));
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      std::mutex mu;
      std::map<int32_t, int> codes;
      std::map<std::string, int> by_server;
      std::vector<double> latencies;
      std::atomic<int> next{0};
      const auto start = Clock::now();
      std::vector<std::thread> threads;
      for (int t = 0; t < bench_concurrency; ++t) {
        threads.emplace_back([&] {
          while (next.fetch_add(1) < bench_requests) {
            PlanCallOptions call;
            call.target = target;
            const auto t0 = Clock::now();
            auto r = c.Plan(config, call).get();
            const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
            std::lock_guard<std::mutex> lock(mu);
            latencies.push_back(dt);
            if (!r.ok()) {
              ++codes[r.status().code() == StatusCode::kUnavailable ? kExitNoServer : kExitNoReply];
            } else {
              ++codes[r->code];
              ++by_server[r->server_name];
            }
          }
        });
      }
      for (auto& t : threads) t.join();
      const double wall = std::chrono::duration<double>(Clock::now() - start).count();
      std::cout << "requests " << bench_requests << "  concurrency " << bench_concurrency << "  wall " << wall
                << " s  throughput " << bench_requests / wall << " plans/s\n";
      std::cout << "latency median " << Percentile(latencies, 0.5) << " s  p99 " << Percentile(latencies, 0.99)
                << " s\n";
      for (const auto& [code, n] : codes) std::cout << "code " << code << " (" << PlanCodeName(code) << "): " << n << "\n";
      for (const auto& [name, n] : by_server) std::cout << "server " << name << ": " << n << "\n";
      return codes.count(kPlanOk) && codes[kPlanOk] == bench_requests ? 0 : 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "vertebra-client: internal error: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
