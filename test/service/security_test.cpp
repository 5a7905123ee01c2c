// DDS Security end to end: tools/make-test-certs.sh writes a test CA and
// credentials into a temporary directory; a secure vertebra-server runs as a
// separate process; vertebra-client processes on the same domain and profile
// (a) with valid credentials get an IK reply, (b) with a certificate of another
// CA (complete, self-consistent credentials) and (c) without security discover
// no server (exit 7), (d) with an untrusted certificate or missing files fail
// to start with a clear message.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "service/child_process.h"
#include "service/service_test_support.h"
#include "vertebra/service/node.h"

namespace vertebra::service {
namespace {

using vertebra::test::ChildProcess;

using vertebra::test::ConfigDir;
using vertebra::test::ProfilesFile;
using vertebra::test::RunShell;
using vertebra::test::ServerArgs;
const char* kProfile = vertebra::test::kUdpProfile;

class SecurityTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::string out;
    if (RunShell("command -v openssl", &out) != 0) {
      skip_ = "openssl is not installed";
      return;
    }
    dir_ = std::filesystem::temp_directory_path() / ("vertebra-security-" + std::to_string(::getpid()));
    const int rc = RunShell(ConfigDir() + "/../tools/make-test-certs.sh " + dir_.string(), &out);
    if (rc != 0) skip_ = "tools/make-test-certs.sh failed: " + out;
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    if (!dir_.empty()) std::filesystem::remove_all(dir_, ec);
  }
  void SetUp() override {
    if (!skip_.empty()) GTEST_SKIP() << skip_;
    // Fast DDS built without the security plugins fails to create a secure participant.
    NodeOptions probe;
    probe.domain_id = domain_;
    probe.security_dir = dir_.string();
    probe.security_identity = "client";
    auto node = Node::Create(probe);
    if (!node.ok()) GTEST_SKIP() << "no secure participant (Fast DDS without SECURITY=ON?): " << node.status().message();
  }

  std::unique_ptr<ChildProcess> StartSecureServer() {
    std::vector<std::string> argv = ServerArgs(domain_, "secure", kProfile);
    argv.insert(argv.end(), {"--workers", "1", "--security", dir_.string(), "--identity", "server",
                             "--lifetime-s", "60"});
    return std::make_unique<ChildProcess>(argv);
  }

  // vertebra-client ik on the test domain; `security` is appended to the global flags.
  int ClientIk(const std::string& security, double discovery_s, std::string* out) {
    const std::string cmd = std::string(VERTEBRA_CLIENT_EXE) + " --domain " + std::to_string(domain_) +
                            " --profiles " + ProfilesFile() + " --profile-name " + kProfile +
                            " --discovery-timeout " + std::to_string(discovery_s) + " " + security + " ik";
    return RunShell(cmd, out);
  }

  static inline std::filesystem::path dir_;
  static inline std::string skip_;
  int domain_ = vertebra::test::TestDomain(101);
};

TEST_F(SecurityTest, OnlyAuthenticatedClientsGetReplies) {
  auto server = StartSecureServer();
  ASSERT_TRUE(server->started());
  std::string out;
  // (a) Valid credentials of the same CA: a reply (the joint vector as JSON).
  int rc = ClientIk("--security " + dir_.string() + " --identity client", 15.0, &out);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("\"q\""), std::string::npos) << out;
  EXPECT_NE(out.find("\"server\": \"secure\""), std::string::npos) << out;
  // (b) Same subject name, certificate of another CA: authentication fails, no server.
  rc = ClientIk("--security " + (dir_ / "rogue").string() + " --identity client", 3.0, &out);
  EXPECT_EQ(rc, 7) << out;
  EXPECT_EQ(out.find("\"q\""), std::string::npos) << out;
  // (c) No security on the same domain and profile: no server.
  rc = ClientIk("", 3.0, &out);
  EXPECT_EQ(rc, 7) << out;
  EXPECT_EQ(out.find("\"q\""), std::string::npos) << out;
  // The server is still serving authenticated clients.
  rc = ClientIk("--security " + dir_.string() + " --identity client", 15.0, &out);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_TRUE(server->running());
}

TEST_F(SecurityTest, BadCredentialsFailCleanly) {
  // A certificate not signed by the directory's CA: the participant is refused.
  NodeOptions options;
  options.domain_id = domain_;
  options.security_dir = dir_.string();
  options.security_identity = "rogue";
  auto node = Node::Create(options);
  ASSERT_FALSE(node.ok());
  EXPECT_EQ(node.status().code(), StatusCode::kFailedPrecondition) << node.status().message();
  EXPECT_NE(node.status().message().find("rogue"), std::string::npos) << node.status().message();
  // Missing files: NotFound naming the file, before Fast DDS is asked.
  options.security_identity = "nobody";
  node = Node::Create(options);
  ASSERT_FALSE(node.ok());
  EXPECT_EQ(node.status().code(), StatusCode::kNotFound);
  EXPECT_NE(node.status().message().find("nobody.pem"), std::string::npos) << node.status().message();
  options.security_dir = (dir_ / "does-not-exist").string();
  node = Node::Create(options);
  ASSERT_FALSE(node.ok());
  EXPECT_EQ(node.status().code(), StatusCode::kNotFound);
  options.security_identity.clear();
  EXPECT_EQ(Node::Create(options).status().code(), StatusCode::kInvalidArgument);
  // The CLI reports it and exits non-zero without crashing.
  std::string out;
  const int rc = RunShell(std::string(VERTEBRA_CLIENT_EXE) + " --domain " + std::to_string(domain_) + " --security " +
                         dir_.string() + " --identity nobody servers",
                     &out);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("nobody.pem"), std::string::npos) << out;
  EXPECT_EQ(RunShell(std::string(VERTEBRA_CLIENT_EXE) + " --domain " + std::to_string(domain_) + " --security " +
                         dir_.string() + " --identity rogue servers",
                     &out),
            2)
      << out;
}

}  // namespace
}  // namespace vertebra::service
