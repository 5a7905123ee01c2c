// vertebra-echo-server: serves vertebra/echo until SIGINT/SIGTERM (or
// --lifetime-s), on loopback transports only. Used by test/service as the
// server process; also handy to smoke-test a DDS setup by hand.
//
//   vertebra-echo-server --name A --domain 17 [--profiles config/fastdds_profiles.xml]
//
// A request whose text is "!throw" makes the handler throw (tests that the
// exception becomes a kInternal reply). Prints "READY <instance>" once serving.
#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <thread>

#include "vertebra/service/echo.h"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  using namespace vertebra::service;
  CLI::App app{"Serve the vertebra/echo DDS service"};
  NodeOptions node_options;
  ServerOptions server_options;
  int announce_ms = 200;
  double lifetime_s = 120;
  bool builtin_qos = false;
  app.add_option("--name", server_options.server_name, "server name (unique per domain)")->required();
  app.add_option("--domain", node_options.domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--profiles", node_options.profiles_file, "Fast DDS XML profiles file (default: shipped file)");
  app.add_option("--profile-name", node_options.participant_profile, "participant profile in the XML file");
  app.add_flag("--builtin-qos", builtin_qos, "ignore XML profiles; use the built-in loopback QoS");
  app.add_option("--announce-ms", announce_ms, "announcement period [ms]")->check(CLI::Range(10, 10000));
  app.add_option("--lifetime-s", lifetime_s, "exit after this many seconds (bounds orphaned test servers)");
  CLI11_PARSE(app, argc, argv);

  if (builtin_qos) {
    node_options.profiles_file.clear();
  } else if (node_options.profiles_file.empty()) {
    node_options.profiles_file = DefaultProfilesFile();
  }
  server_options.announce_period = std::chrono::milliseconds(announce_ms);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);

  auto node = Node::Create(node_options);
  if (!node.ok()) {
    std::cerr << "vertebra-echo-server: " << node.status().message() << "\n";
    return 2;
  }
  EchoServer::Handler echo = MakeEchoHandler();
  auto handler = [echo](const EchoService::Request& request, EchoService::Response& response) {
    if (request.text() == "!throw") throw std::runtime_error("requested by the client");
    return echo(request, response);
  };
  auto server = EchoServer::Create(*node, server_options, handler);
  if (!server.ok()) {
    std::cerr << "vertebra-echo-server: " << server.status().message() << "\n";
    return 2;
  }
  std::printf("READY %s\n", (*server)->instance().c_str());
  std::fflush(stdout);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(lifetime_s);
  while (!g_stop && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const ServerStats stats = (*server)->stats();
  server->reset();
  std::printf("STOPPED handled=%llu errors=%llu ignored=%llu unsent=%llu\n",
              static_cast<unsigned long long>(stats.requests_handled),
              static_cast<unsigned long long>(stats.handler_errors),
              static_cast<unsigned long long>(stats.requests_ignored),
              static_cast<unsigned long long>(stats.replies_unsent));
  return 0;
}
