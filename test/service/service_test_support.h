// Shared pieces of the service tests: shipped config paths, a DDS domain per
// test (claimed, see TestDomain), whole-file reads, child commands, and the common arguments of
// test servers and clients (real vertebra-server processes, real participants).
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "vertebra/problem/problem_config.h"
#include "vertebra/service/vertebra_client.h"

namespace vertebra::test {

// UDP loopback only: survives server crashes and restarts (config/fastdds_profiles.xml).
inline constexpr const char* kUdpProfile = "vertebra_udp_loopback";
// The shipped default: shared memory plus UDP loopback.
inline constexpr const char* kShmUdpProfile = "vertebra_loopback";

// Seconds of the steady clock since t.
inline double Since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

inline std::string ConfigDir() { return VERTEBRA_CONFIG_DIR_FOR_TESTS; }
inline std::string ProfilesFile() { return ConfigDir() + "/fastdds_profiles.xml"; }

// A DDS domain in [10, 230) that no other test process on this machine holds.
// Each candidate is claimed with an exclusive flock on
// ${TMPDIR:-/tmp}/vertebra-test-domain-<domain>.lock, kept (close-on-exec) until
// the process exits; test/support/test_domain.sh claims the same files for the
// shell tests. Before, the domain was 10 + (pid * 13 + salt) % 220 alone, and two
// tests that ctest ran at once could meet on one domain (a plan request answered by
// the other test's server). `salt` and the process id pick where the search starts.
inline int TestDomain(int salt) {
  const char* tmp = std::getenv("TMPDIR");
  const std::string dir = tmp != nullptr && *tmp != '\0' ? tmp : "/tmp";
  const int start = static_cast<int>((::getpid() * 13 + salt) % 220);
  for (int k = 0; k < 220; ++k) {
    const int domain = 10 + (start + k) % 220;
    const std::string path = dir + "/vertebra-test-domain-" + std::to_string(domain) + ".lock";
    const int fd = ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return domain;  // fd stays open: the claim
    ::close(fd);
  }
  ADD_FAILURE() << "no free DDS test domain (every lock in " << dir << " is held)";
  return 10 + start;
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs a shell command line, stdout and stderr into *output; returns its exit
// status, or -1 if it did not exit.
inline int RunShell(const std::string& cmd, std::string* output) {
  FILE* pipe = ::popen((cmd + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  char buf[4096];
  std::string out;
  while (size_t n = std::fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  const int status = ::pclose(pipe);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The same for an argument vector (each argument single-quoted).
inline int RunCommand(const std::vector<std::string>& argv, std::string* output) {
  std::string cmd;
  for (const auto& a : argv) cmd += (cmd.empty() ? "'" : " '") + a + "'";
  return RunShell(cmd, output);
}

// A small plan problem that solves well under a second on one thread: trot,
// 0.3 m in 1 s.
inline ProblemConfig SmallTrot() {
  ProblemConfig c;
  c.gait = "trot";
  c.distance = 0.3;
  c.duration = 1.0;
  c.max_time = 20;
  c.threads = 1;
  return c;
}

// vertebra-server on `domain` with the shipped config and `profile`;
// callers append --workers, --queue, --security, --lifetime-s, ...
inline std::vector<std::string> ServerArgs(int domain, const std::string& name,
                                           const std::string& profile = kUdpProfile) {
  return {VERTEBRA_SERVER_EXE, "--config", ConfigDir() + "/server.yaml", "--domain", std::to_string(domain),
          "--name", name, "--profiles", ProfilesFile(), "--profile-name", profile};
}

// vertebra-client's global flags for `domain` and `profile` (the subcommand follows).
inline std::vector<std::string> ClientArgs(int domain, const std::string& profile = kUdpProfile) {
  return {VERTEBRA_CLIENT_EXE, "--domain", std::to_string(domain), "--profiles", ProfilesFile(), "--profile-name",
          profile};
}

// A VertebraClient on `domain` (nullptr, with a test failure, if it cannot be created).
inline std::unique_ptr<service::VertebraClient> MakeTestClient(int domain, const std::string& profile = kUdpProfile) {
  service::VertebraClientOptions options;
  options.node.domain_id = domain;
  options.node.profiles_file = ProfilesFile();
  options.node.participant_profile = profile;
  options.discovery_timeout = std::chrono::milliseconds(15000);
  auto client = service::VertebraClient::Create(options);
  EXPECT_TRUE(client.ok()) << client.status().message();
  return client.ok() ? std::move(client).value() : nullptr;
}

}  // namespace vertebra::test
