// End-to-end tests of the service layer over real Fast DDS: servers run as
// separate vertebra-echo-server processes, clients in this process, on
// loopback transports, on a domain derived from this process id.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "service/child_process.h"
#include "service/service_test_support.h"
#include "vertebra/service/echo.h"
#include "vertebra/service/ik_service.h"
#include "vertebra/service/joint_trajectory_service.h"
#include "vertebra/service/plan_service.h"

namespace vertebra::service {
namespace {

// ServerOptions with the three fields these tests set; the rest keep their defaults.
ServerOptions EchoOptions(const std::string& name, std::chrono::milliseconds announce,
                          std::chrono::milliseconds reply_match) {
  ServerOptions o;
  o.server_name = name;
  o.announce_period = announce;
  o.reply_match_timeout = reply_match;
  return o;
}

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;
using vertebra::test::ChildProcess;

using vertebra::test::ProfilesFile;

class EchoServiceTest : public ::testing::Test {
 protected:
  void SetUp() override { domain_ = vertebra::test::TestDomain(7); }

  std::unique_ptr<ChildProcess> StartServer(const std::string& name, bool builtin_qos = false) {
    const std::string profile = profile_;
    std::vector<std::string> argv = {VERTEBRA_ECHO_SERVER_EXE, "--name", name, "--domain", std::to_string(domain_),
                                     "--announce-ms", "100", "--lifetime-s", "60"};
    if (builtin_qos) {
      argv.push_back("--builtin-qos");
    } else {
      argv.insert(argv.end(), {"--profiles", ProfilesFile(), "--profile-name", profile});
    }
    auto child = std::make_unique<ChildProcess>(argv);
    EXPECT_TRUE(child->started());
    return child;
  }

  std::shared_ptr<Node> MakeNode() {
    NodeOptions options;
    options.domain_id = domain_;
    options.profiles_file = ProfilesFile();
    options.participant_profile = profile_;
    auto node = Node::Create(options);
    EXPECT_TRUE(node.ok()) << node.status().message();
    return node.ok() ? *node : nullptr;
  }

  std::unique_ptr<EchoClient> MakeClient(std::shared_ptr<Node> node, milliseconds discovery = milliseconds(15000)) {
    ClientOptions options;
    options.discovery_timeout = discovery;
    auto client = EchoClient::Create(std::move(node), options);
    EXPECT_TRUE(client.ok()) << client.status().message();
    return client.ok() ? std::move(client).value() : nullptr;
  }

  static EchoService::Request Echo(const std::string& text, double number, uint32_t delay_ms = 0) {
    EchoService::Request request;
    request.text(text);
    request.number(number);
    request.delay_ms(delay_ms);
    return request;
  }

  void RunKilledAndRestarted();

  static CallOptions To(const std::string& target, milliseconds timeout = milliseconds(15000)) {
    CallOptions options;
    options.target = target;
    options.timeout = timeout;
    return options;
  }

  int domain_ = 0;
  std::string profile_ = "vertebra_loopback";  // SHM + UDPv4 loopback
};

TEST_F(EchoServiceTest, RoundTripBetweenProcesses) {
  auto server = StartServer("alpha", /*builtin_qos=*/true);  // built-in QoS server, XML-profile client
  auto client = MakeClient(MakeNode());
  ASSERT_TRUE(client);

  auto reply = client->Call(Echo("hello", 4.25), To(kAnyServer));
  ASSERT_TRUE(reply.ok()) << reply.status().message();
  EXPECT_TRUE(ReplyStatus(reply->info()).ok()) << reply->info().error();
  EXPECT_EQ(reply->text(), "hello");
  EXPECT_EQ(reply->number(), 4.25);
  EXPECT_EQ(reply->info().server_name(), "alpha");

  // A large reply (1 MiB) crosses processes too.
  std::string big(1 << 20, 'x');
  auto big_reply = client->Call(Echo(big, 1.0), To("alpha"));
  ASSERT_TRUE(big_reply.ok()) << big_reply.status().message();
  EXPECT_EQ(big_reply->text().size(), big.size());
  EXPECT_EQ(server->Stop(SIGTERM, milliseconds(5000)), 0) << "server did not exit cleanly on SIGTERM";
}

TEST_F(EchoServiceTest, ConcurrentClientsGetOnlyTheirOwnReplies) {
  auto server = StartServer("alpha");
  auto shared_node = MakeNode();  // clients 0 and 1 share a participant; 2 and 3 have their own
  std::vector<std::unique_ptr<EchoClient>> clients;
  clients.push_back(MakeClient(shared_node));
  clients.push_back(MakeClient(shared_node));
  clients.push_back(MakeClient(MakeNode()));
  clients.push_back(MakeClient(MakeNode()));
  for (auto& c : clients) ASSERT_TRUE(c && c->WaitForServer("alpha", milliseconds(15000)));

  constexpr int kClients = 4, kCalls = 25;
  std::vector<std::vector<std::future<Result<EchoService::Response>>>> futures(kClients);
  for (int j = 0; j < kCalls; ++j) {  // interleave the clients' requests
    for (int i = 0; i < kClients; ++i) {
      futures[i].push_back(clients[i]->CallAsync(Echo("c" + std::to_string(i) + "-" + std::to_string(j), 100 * i + j),
                                                 To(kAnyServer)));
    }
  }
  for (int i = 0; i < kClients; ++i) {
    std::set<std::string> seen;
    for (int j = 0; j < kCalls; ++j) {
      ASSERT_EQ(futures[i][j].wait_for(std::chrono::seconds(20)), std::future_status::ready);
      auto reply = futures[i][j].get();
      ASSERT_TRUE(reply.ok()) << reply.status().message();
      EXPECT_EQ(reply->text(), "c" + std::to_string(i) + "-" + std::to_string(j));
      EXPECT_EQ(reply->number(), 100 * i + j);
      seen.insert(reply->text());
    }
    EXPECT_EQ(seen.size(), static_cast<size_t>(kCalls));
  }
  std::this_thread::sleep_for(milliseconds(300));  // let any stray duplicate arrive
  for (auto& c : clients) {
    const ClientStats s = c->stats();
    EXPECT_EQ(s.requests_sent, static_cast<uint64_t>(kCalls));
    EXPECT_EQ(s.replies_matched, static_cast<uint64_t>(kCalls));
    EXPECT_EQ(s.replies_duplicate, 0u);
    EXPECT_EQ(s.replies_unmatched, 0u);
    // Every client's reply reader sees every reply (rmw_fastrtps's protocol);
    // the others' are dropped by related_sample_identity.
    EXPECT_LE(s.replies_foreign, static_cast<uint64_t>((kClients - 1) * kCalls));
  }
}

TEST_F(EchoServiceTest, TwoServersEachAnswerExactlyOnce) {
  auto a = StartServer("alpha");
  auto b = StartServer("beta");
  auto client = MakeClient(MakeNode());
  ASSERT_TRUE(client->WaitForServer("alpha", milliseconds(15000)));
  ASSERT_TRUE(client->WaitForServer("beta", milliseconds(15000)));

  constexpr int kCalls = 40;
  std::vector<std::future<Result<EchoService::Response>>> futures;
  for (int j = 0; j < kCalls; ++j) futures.push_back(client->CallAsync(Echo("any-" + std::to_string(j), j)));
  std::map<std::string, int> answered_by;
  for (int j = 0; j < kCalls; ++j) {
    ASSERT_EQ(futures[j].wait_for(std::chrono::seconds(20)), std::future_status::ready);
    auto reply = futures[j].get();
    ASSERT_TRUE(reply.ok()) << reply.status().message();
    EXPECT_EQ(reply->text(), "any-" + std::to_string(j));
    ++answered_by[reply->info().server_name()];
  }
  EXPECT_EQ(answered_by["alpha"], kCalls / 2);  // round-robin
  EXPECT_EQ(answered_by["beta"], kCalls / 2);

  // Targeted calls reach only their server; the servers' own counters show
  // that together they handled each "any" request exactly once.
  uint64_t handled_before = 0;
  for (const std::string name : {"alpha", "beta"}) {
    auto reply = client->Call(Echo("who", 0), To(name));
    ASSERT_TRUE(reply.ok()) << reply.status().message();
    EXPECT_EQ(reply->info().server_name(), name);
    handled_before += reply->server_request_count();
  }
  EXPECT_EQ(handled_before, static_cast<uint64_t>(kCalls));
  std::this_thread::sleep_for(milliseconds(300));
  const ClientStats s = client->stats();
  EXPECT_EQ(s.replies_matched, static_cast<uint64_t>(kCalls + 2));
  EXPECT_EQ(s.replies_duplicate + s.replies_unmatched + s.replies_foreign, 0u);
}

TEST_F(EchoServiceTest, NoServerDiscoveredIsAClearError) {
  auto client = MakeClient(MakeNode(), milliseconds(1000));
  const auto start = Clock::now();
  auto reply = client->Call(Echo("anyone?", 1), To(kAnyServer, milliseconds(10000)));
  const auto waited = Clock::now() - start;
  ASSERT_FALSE(reply.ok());
  EXPECT_EQ(reply.status().code(), StatusCode::kUnavailable);
  EXPECT_NE(reply.status().message().find("no server discovered for service 'vertebra/echo'"), std::string::npos)
      << reply.status().message();
  EXPECT_GE(waited, milliseconds(900));
  EXPECT_LT(waited, milliseconds(5000));
  EXPECT_EQ(client->stats().calls_no_server, 1u);
}

TEST_F(EchoServiceTest, UnknownTargetIsUnavailableWhileOthersServe) {
  auto server = StartServer("alpha");
  auto client = MakeClient(MakeNode(), milliseconds(1500));
  ASSERT_TRUE(client->WaitForServer("alpha", milliseconds(15000)));
  auto reply = client->Call(Echo("x", 1), To("gamma"));
  ASSERT_FALSE(reply.ok());
  EXPECT_EQ(reply.status().code(), StatusCode::kUnavailable);
  EXPECT_NE(reply.status().message().find("target 'gamma'"), std::string::npos) << reply.status().message();
  auto bad = client->Call(Echo("x", 1), To("not a name!"));
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
}

// Crash recovery over UDP loopback and over the shipped shared memory + UDP
// profile. Over shared memory the restarted server must not take the killed
// one's participant id while this client still maps its ports (Fast DDS 2.9
// would replace the segment the client writes into: Node::Create,
// ScanShmParticipantIds).
TEST_F(EchoServiceTest, ServerKilledAndRestartedServesNewRequests) {
  profile_ = "vertebra_udp_loopback";
  RunKilledAndRestarted();
}
TEST_F(EchoServiceTest, ServerKilledAndRestartedOverSharedMemory) { RunKilledAndRestarted(); }

void EchoServiceTest::RunKilledAndRestarted() {
  auto server = StartServer("alpha");
  auto client = MakeClient(MakeNode(), milliseconds(15000));
  auto first = client->Call(Echo("before", 1), To(kAnyServer));
  ASSERT_TRUE(first.ok()) << first.status().message();
  const std::string first_instance = first->info().server_instance();

  server->Stop(SIGKILL, milliseconds(5000));  // no withdrawal: a crash
  // Within the lease the dead instance may still look live: the call then
  // times out instead of failing discovery. Either is a clean error.
  auto during = client->Call(Echo("while dead", 2), To(kAnyServer, milliseconds(1500)));
  ASSERT_FALSE(during.ok());
  EXPECT_TRUE(during.status().code() == StatusCode::kDeadlineExceeded ||
              during.status().code() == StatusCode::kUnavailable)
      << during.status().message();

  server = StartServer("alpha");
  auto after = client->Call(Echo("after", 3), To(kAnyServer, milliseconds(20000)));
  ASSERT_TRUE(after.ok()) << after.status().message();
  EXPECT_EQ(after->text(), "after");
  EXPECT_EQ(after->info().server_name(), "alpha");
  EXPECT_NE(after->info().server_instance(), first_instance);
}

TEST_F(EchoServiceTest, HandlerErrorsAndExceptionsBecomeReplies) {
  auto server = StartServer("alpha");
  auto client = MakeClient(MakeNode());
  auto thrown = client->Call(Echo("!throw", 1), To("alpha"));
  ASSERT_TRUE(thrown.ok()) << thrown.status().message();
  Status status = ReplyStatus(thrown->info());
  EXPECT_EQ(status.code(), StatusCode::kInternal);
  EXPECT_NE(status.message().find("handler threw: requested by the client"), std::string::npos) << status.message();

  auto invalid = client->Call(Echo("nan", std::nan("")), To("alpha"));
  ASSERT_TRUE(invalid.ok()) << invalid.status().message();
  status = ReplyStatus(invalid->info());
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("Echo_Request.number"), std::string::npos) << status.message();

  auto fine = client->Call(Echo("still alive", 2), To("alpha"));
  ASSERT_TRUE(fine.ok()) << fine.status().message();
  EXPECT_TRUE(ReplyStatus(fine->info()).ok());
}

TEST_F(EchoServiceTest, SlowReplyTimesOutAndLateReplyIsDropped) {
  auto server = StartServer("alpha");
  auto client = MakeClient(MakeNode());
  ASSERT_TRUE(client->WaitForServer("alpha", milliseconds(15000)));
  const auto start = Clock::now();
  auto reply = client->Call(Echo("slow", 1, /*delay_ms=*/2000), To("alpha", milliseconds(500)));
  EXPECT_LT(Clock::now() - start, milliseconds(1500));
  ASSERT_FALSE(reply.ok());
  EXPECT_EQ(reply.status().code(), StatusCode::kDeadlineExceeded);
  // The late reply arrives and is counted, not delivered to a later call.
  auto next = client->Call(Echo("next", 2), To("alpha", milliseconds(10000)));
  ASSERT_TRUE(next.ok()) << next.status().message();
  EXPECT_EQ(next->text(), "next");
  EXPECT_EQ(client->stats().replies_unmatched, 1u);
  EXPECT_EQ(client->stats().calls_timed_out, 1u);
}

TEST_F(EchoServiceTest, InProcessServerAndClientShareANode) {
  auto node = MakeNode();
  auto server = EchoServer::Create(node, EchoOptions("local", milliseconds(100), milliseconds(3000)),
                                   MakeEchoHandler());
  ASSERT_TRUE(server.ok()) << server.status().message();
  auto duplicate = EchoServer::Create(node, EchoOptions("local", milliseconds(100), milliseconds(3000)),
                                      MakeEchoHandler());
  EXPECT_EQ(duplicate.status().code(), StatusCode::kFailedPrecondition);
  auto client = MakeClient(node);
  auto reply = client->Call(Echo("in process", 7), To("local"));
  ASSERT_TRUE(reply.ok()) << reply.status().message();
  EXPECT_EQ(reply->text(), "in process");
}

// Issue 15 item 3 on the wire: a handler that puts NaN or Inf into a reply
// does not get it sent; the client gets a kInternal reply naming the field,
// with the number zeroed, and the server counts it.
TEST_F(EchoServiceTest, NonFiniteReplyIsReplacedByAnErrorNamingTheField) {
  auto node = MakeNode();
  auto server = EchoServer::Create(node, EchoOptions("nan-server", milliseconds(100), milliseconds(3000)),
                                   [](const EchoService::Request& rq, EchoService::Response& rs) {
                                     rs.text(rq.text());
                                     rs.number(rq.text() == "inf" ? -INFINITY : rq.text() == "nan" ? std::nan("") : 1.5);
                                     return Status::Ok();
                                   });
  ASSERT_TRUE(server.ok()) << server.status().message();
  auto client = MakeClient(MakeNode());  // its own participant
  for (const std::string text : {"nan", "inf"}) {
    auto reply = client->Call(Echo(text, 1), To("nan-server"));
    ASSERT_TRUE(reply.ok()) << reply.status().message();
    const Status status = ReplyStatus(reply->info());
    EXPECT_EQ(status.code(), StatusCode::kInternal) << text;
    EXPECT_NE(status.message().find("reply field 'number' is not finite"), std::string::npos) << status.message();
    EXPECT_TRUE(std::isfinite(reply->number()));
    EXPECT_TRUE(reply->text().empty()) << "the rest of the reply is not sent either";
  }
  auto fine = client->Call(Echo("fine", 1), To("nan-server"));
  ASSERT_TRUE(fine.ok()) << fine.status().message();
  EXPECT_TRUE(ReplyStatus(fine->info()).ok());
  EXPECT_EQ(fine->number(), 1.5);
  EXPECT_EQ((*server)->stats().replies_nonfinite, 2u);
}

TEST(ReplyChecksTest, EveryFloatingPointFieldIsChecked) {
  vertebra_msgs::srv::Ik_Response ik;
  ik.q({0.1, 0.2, 0.3});
  ik.feet().resize(4);
  EXPECT_EQ(NonFiniteField(ik), "");
  ik.feet()[2].distance(INFINITY);
  EXPECT_EQ(NonFiniteField(ik), "feet[2].distance");
  ik.q()[1] = std::nan("");
  EXPECT_EQ(NonFiniteField(ik), "q[1]");

  vertebra_msgs::srv::JointTrajectory_Response jt;
  jt.t({0, 0.001});
  jt.tau({1.0, 2.0});
  EXPECT_EQ(NonFiniteField(jt), "");
  jt.tau()[1] = -INFINITY;
  EXPECT_EQ(NonFiniteField(jt), "tau[1]");
  jt.convert_time_s(std::nan(""));
  EXPECT_EQ(NonFiniteField(jt), "tau[1]");  // the first one

  vertebra_msgs::srv::Plan_Response plan;
  EXPECT_EQ(NonFiniteField(plan), "");
  plan.solve_time_s(INFINITY);
  EXPECT_EQ(NonFiniteField(plan), "solve_time_s");
  plan.worst_violation(std::nan(""));
  EXPECT_EQ(NonFiniteField(plan), "worst_violation");

  vertebra_msgs::action::Plan_GetResult_Response result;
  EXPECT_EQ(NonFiniteField(result), "");
  result.result().worst_violation(std::nan(""));
  EXPECT_EQ(NonFiniteField(result), "result.worst_violation");

  vertebra_msgs::msg::PlanProgress progress;
  progress.cost(std::nan(""));
  EXPECT_EQ(NonFiniteField(progress), "cost");
}

TEST(ServiceOptionsTest, InvalidOptionsNameTheField) {
  NodeOptions node_options;
  node_options.domain_id = 300;
  auto node = Node::Create(node_options);
  ASSERT_FALSE(node.ok());
  EXPECT_EQ(node.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(node.status().message().find("NodeOptions.domain_id: 300"), std::string::npos);

  node_options.domain_id = 0;
  node_options.profiles_file = "/nonexistent/profiles.xml";
  node = Node::Create(node_options);
  EXPECT_EQ(node.status().code(), StatusCode::kNotFound);

  EXPECT_EQ(ValidateServerName("any").code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(ValidateServerName("").code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(ValidateServerName("a/b").code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(ValidateServerName("planner-1.local_A").ok());
}

}  // namespace
}  // namespace vertebra::service
