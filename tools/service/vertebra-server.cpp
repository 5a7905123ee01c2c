// vertebra-server: serves vertebra/plan, vertebra/cancel, vertebra/ik and
// vertebra/joint_trajectory (and publishes rt/vertebra/plan_progress) on one
// DDS domain until SIGINT/SIGTERM.
//
//   vertebra-server --config config/server.yaml [--domain N] [--name NAME] [--workers N] [--queue N]
//       [--security DIR --identity NAME]   (DDS Security; DIR from tools/make-test-certs.sh)
//
// Prints "READY <instance>" on stdout once serving; logs one line per request
// on stderr. On SIGINT/SIGTERM: stops accepting, answers queued requests and
// cancels running solves (their replies carry the best iterate), exits 0.
#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <mutex>
#include <thread>

#include "vertebra/common/allocator.h"
#include "vertebra/service/plan_server.h"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

std::string Timestamp() {
  char buf[32];
  std::time_t t = std::time(nullptr);
  std::strftime(buf, sizeof buf, "%H:%M:%S", std::localtime(&t));
  return buf;
}
}  // namespace

int main(int argc, char** argv) {
  vertebra::TuneAllocatorForPlanning();  // common/allocator.h
  using namespace vertebra;
  using namespace vertebra::service;
  CLI::App app{"Serve the Vertebra motion planner over DDS (vertebra/plan, vertebra/cancel, vertebra/ik, "
               "vertebra/joint_trajectory)"};
  std::string config_file;
  int domain = -1, workers = -1, queue = -1, threads = -1;
  std::string name, profile_name, profiles, security_dir, identity;
  double lifetime_s = 0;
  bool builtin_qos = false;
  app.add_option("--config", config_file, "server YAML (config/server.yaml)")->required();
  app.add_option("--domain", domain, "DDS domain id (overrides the config)")->check(CLI::Range(0, 232));
  app.add_option("--name", name, "server name (overrides the config)");
  app.add_option("--workers", workers, "solver workers (overrides the config; 0: cores)")->check(CLI::Range(0, 256));
  app.add_option("--queue", queue, "queue capacity (overrides the config)")->check(CLI::Range(0, 100000));
  app.add_option("--threads-per-job", threads, "solver threads per job (overrides the config)")
      ->check(CLI::Range(1, 256));
  app.add_option("--profiles", profiles, "Fast DDS XML profiles file (overrides the config)");
  app.add_option("--profile-name", profile_name, "participant profile (overrides the config)");
  app.add_option("--security", security_dir,
                 "DDS Security directory (tools/make-test-certs.sh layout; overrides the config)");
  app.add_option("--identity", identity, "certificate name in the security directory (default: server)");
  app.add_flag("--builtin-qos", builtin_qos, "ignore XML profiles; use the built-in loopback QoS");
  app.add_option("--lifetime-s", lifetime_s, "exit after this many seconds (0: never; bounds test servers)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  auto loaded = PlanServerConfig::LoadYaml(config_file);
  if (!loaded.ok()) {
    std::cerr << "vertebra-server: " << loaded.status().message() << "\n";
    return 2;
  }
  PlanServerConfig config = *loaded;
  if (domain >= 0) config.domain = domain;
  if (!name.empty()) config.name = name;
  if (workers >= 0) config.workers = workers;
  if (queue >= 0) config.queue_capacity = queue;
  if (threads >= 0) config.threads_per_job = threads;
  if (!profiles.empty()) config.profiles_file = profiles;
  if (!profile_name.empty()) config.participant_profile = profile_name;
  if (!security_dir.empty()) config.security_dir = security_dir;
  if (!identity.empty()) config.security_identity = identity;
  if (!config.security_dir.empty() && config.security_identity.empty()) config.security_identity = "server";
  Status valid = config.Validate();
  if (!valid.ok()) {
    std::cerr << "vertebra-server: " << valid.message() << "\n";
    return 2;
  }

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGPIPE, SIG_IGN);

  NodeOptions node_options;
  node_options.domain_id = config.domain;
  node_options.participant_name = "vertebra-server/" + config.name;
  node_options.security_dir = config.security_dir;
  node_options.security_identity = config.security_identity;
  if (!builtin_qos) {
    node_options.profiles_file = config.profiles_file.empty() ? DefaultProfilesFile() : config.profiles_file;
    node_options.participant_profile = config.participant_profile;
  }
  auto node = Node::Create(node_options);
  if (!node.ok()) {
    std::cerr << "vertebra-server: " << node.status().message() << "\n";
    return 2;
  }
  auto log_mu = std::make_shared<std::mutex>();
  const std::string tag = "vertebra-server[" + config.name + "]";
  auto log = [log_mu, tag](const std::string& line) {
    std::lock_guard<std::mutex> lock(*log_mu);
    std::cerr << Timestamp() << " " << tag << " " << line << std::endl;
  };
  auto server = PlanServer::Create(*node, config, log);
  if (!server.ok()) {
    std::cerr << "vertebra-server: " << server.status().message() << "\n";
    return 2;
  }
  std::printf("READY %s\n", (*server)->instance().c_str());
  std::fflush(stdout);
  const auto start = std::chrono::steady_clock::now();
  while (!g_stop) {
    if (lifetime_s > 0 && std::chrono::steady_clock::now() - start > std::chrono::duration<double>(lifetime_s)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  log("stopping: no new requests; answering or cancelling in-flight ones");
  (*server)->Shutdown();
  const PlanServerStats s = (*server)->stats();
  server->reset();
  log("stopped: received=" + std::to_string(s.received) + " bad=" + std::to_string(s.bad_requests) +
      " busy=" + std::to_string(s.busy) + " solved=" + std::to_string(s.solved) +
      " cancelled=" + std::to_string(s.cancelled) + " deadlines=" + std::to_string(s.deadlines) +
      " joint_trajectories=" + std::to_string(s.joint_trajectories) + " warm_starts=" +
      std::to_string(s.warm_starts) + " warm_start_misses=" + std::to_string(s.warm_start_misses));
  return 0;
}
