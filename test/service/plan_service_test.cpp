// End-to-end tests of the planner service over real Fast DDS: vertebra-server
// runs as a separate process (UDP loopback profile, so servers may be killed
// and restarted), clients are VertebraClients in this process (each on its
// own participant) or vertebra-client processes; one domain per test.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "service/child_process.h"
#include "service/service_test_support.h"
#include "vertebra/ik/robot_ik.h"
#include "vertebra/model/kinematics.h"
#include "vertebra/model/robot_model.h"
#include "vertebra/service/vertebra_client.h"
#include "vertebra/job/plan_job.h"

namespace vertebra::service {
namespace {

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;
using vertebra::test::ChildProcess;

using vertebra::test::ClientArgs;
using vertebra::test::kShmUdpProfile;
using vertebra::test::ReadFile;
using vertebra::test::RunCommand;
using vertebra::test::ServerArgs;
const char* kProfile = vertebra::test::kUdpProfile;

using vertebra::test::Since;

// Small, fast problems (well under a second each on one thread).
ProblemConfig Stand() {
  ProblemConfig c;
  c.gait = "stand";
  c.distance = 0.0;
  c.duration = 1.0;
  c.max_time = 20;
  c.threads = 1;
  return c;
}
using vertebra::test::SmallTrot;
// Takes many seconds: a long-horizon gallop with a tight tolerance.
ProblemConfig LongGallop() {
  ProblemConfig c;
  c.gait = "gallop";
  c.distance = 8.0;
  c.duration = 8.0;
  c.tolerance = 1e-9;
  c.max_outer_iterations = 200;
  c.max_time = 120;
  c.threads = 1;
  return c;
}

class PlanServiceTest : public ::testing::Test {
 protected:
  void SetUp() override { domain_ = vertebra::test::TestDomain(5); }

  std::unique_ptr<ChildProcess> StartServer(const std::string& name, int workers = 2, int queue = 16,
                                            const std::string& profile = kProfile) {
    std::vector<std::string> argv = ServerArgs(domain_, name, profile);
    argv.insert(argv.end(), {"--workers", std::to_string(workers), "--queue", std::to_string(queue),
                             "--lifetime-s", "120"});
    auto child = std::make_unique<ChildProcess>(argv);
    EXPECT_TRUE(child->started());
    return child;
  }

  std::unique_ptr<VertebraClient> MakeClient(const std::string& profile = kProfile) {
    return vertebra::test::MakeTestClient(domain_, profile);
  }

  int RunClientCli(const std::vector<std::string>& args, std::string* output) {
    std::vector<std::string> argv = ClientArgs(domain_, kProfile);
    argv.insert(argv.end(), args.begin(), args.end());
    return RunCommand(argv, output);
  }

  std::string TempDir(const std::string& name) {
    auto dir = std::filesystem::temp_directory_path() /
               ("vertebra-plan-test-" + std::to_string(::getpid()) + "-" + name);
    std::filesystem::remove_all(dir);
    return dir.string();
  }

  int domain_ = 0;
};

// An IK query for spot_articulated's nominal stance (feet from forward kinematics).
IkService::Request NominalIkRequest() {
  auto model = LoadRobot("spot_articulated");
  IkService::Request request;
  request.robot("spot_articulated");
  if (!model.ok()) return request;
  const Vec3 r_IB(0.0, 0.0, 0.5);
  KinematicsData data(**model);
  CalcForwardKinematics(**model, Vec3::Zero(), r_IB, (*model)->nominal_joint_positions(), &data);
  request.base_position().z(r_IB.z());
  for (int f = 0; f < kNumFeet; ++f) {
    const Vec3 p = FootPosition(**model, data, f);
    vertebra_msgs::msg::Vec3 v;
    v.x(p.x()), v.y(p.y()), v.z(p.z());
    request.feet().push_back(v);
  }
  return request;
}

TEST_F(PlanServiceTest, RoundTripMatchesInProcessSolve) {
  auto server = StartServer("rt");
  auto client = MakeClient();
  ASSERT_TRUE(client->WaitForServers(1, milliseconds(20000)));
  const ProblemConfig config = SmallTrot();
  PlanCallOptions call;
  call.deadline_s = 50;
  auto reply = client->Plan(config, call).get();
  ASSERT_TRUE(reply.ok()) << reply.status().message();
  ASSERT_EQ(reply->code, kPlanOk) << reply->message;
  EXPECT_EQ(reply->server_name, "rt");
  ASSERT_TRUE(reply->has_plan);

  // The same problem in this process: the solver is deterministic for the same input and thread count.
  auto model = LoadRobot(config.robot);
  ASSERT_TRUE(model.ok());
  PlanJobOptions options;
  options.model = *model;
  PlanJobResult local = RunPlanJob(config, options);
  ASSERT_EQ(local.exit_code, kExitSuccess) << local.message;
  const std::string dir = TempDir("rt-local");
  ASSERT_TRUE(WritePlanOutputs(local, dir).ok());
  EXPECT_EQ(reply->plan_json, ReadFile(dir + "/plan.json"));  // every node parameter, bit for bit
  EXPECT_EQ(reply->trajectory_csv, ReadFile(dir + "/trajectory.csv"));
  EXPECT_FALSE(reply->dense_csv.empty());
  EXPECT_EQ(reply->dense_csv, ReadFile(dir + "/dense.csv"));
  const auto remote_report = nlohmann::json::parse(reply->report_json);
  const auto local_report = nlohmann::json::parse(ReadFile(dir + "/report.json"));
  EXPECT_EQ(remote_report["status"], local_report["status"]);
  EXPECT_EQ(remote_report["iterations"], local_report["iterations"]);
  EXPECT_EQ(remote_report["violations"], local_report["violations"]);

  // vertebra-client writes the same four files.
  const std::string cli_dir = TempDir("rt-cli");
  std::string out;
  const int rc = RunClientCli({"plan", "--gait", "trot", "--distance", "0.3", "--duration", "1", "--max-time", "20",
                               "--threads", "1", "--out", cli_dir},
                              &out);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_EQ(ReadFile(cli_dir + "/plan.json"), ReadFile(dir + "/plan.json"));
  EXPECT_EQ(ReadFile(cli_dir + "/trajectory.csv"), ReadFile(dir + "/trajectory.csv"));
  EXPECT_EQ(ReadFile(cli_dir + "/dense.csv"), ReadFile(dir + "/dense.csv"));
  EXPECT_TRUE(std::filesystem::exists(cli_dir + "/report.json"));
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(cli_dir);
}

// Each maker breaks one field; `field` is what the reply must name.
struct Malformed {
  std::string field;
  std::function<void(PlanService::Request&)> mutate;
};

std::vector<Malformed> MalformedKinds() {
  // The problem travels as problem_yaml (the problem-file schema); a bad
  // option is named "problem_yaml.<file key>".
  auto yaml = [](const std::string& field, const std::string& text) {
    return Malformed{field, [text](PlanService::Request& r) { r.problem_yaml(text); }};
  };
  std::string many_points = "{reference: {points: [";
  for (size_t i = 0; i <= limits::kMaxReferencePoints; ++i)
    many_points += (i ? ", " : "") + std::string("{t: 0, position: [0, 0, 0]}");
  many_points += "]}}";
  std::vector<Malformed> kinds = {
      yaml("problem_yaml.duration", "{gait: stand, duration: .nan}"),
      yaml("problem_yaml.initial.yaw", "{gait: stand, initial: {yaw: .inf}}"),
      yaml("problem_yaml.initial.position[1]", "{gait: stand, initial: {position: [0, -.inf, 0]}}"),
      {"robot", [](auto& r) { r.robot("no_such_robot"); }},
      {"robot", [](auto& r) { r.robot("../../etc/passwd"); }},
      {"robot", [](auto& r) { r.robot(""), r.problem_yaml("{robot: no_such_robot}"); }},
      yaml("problem_yaml.gait", "{gait: moonwalk}"),
      yaml("problem_yaml.terrain", "{gait: stand, terrain: lava}"),
      yaml("problem_yaml.terrain.bogus", "{gait: stand, terrain: {name: flat, bogus: 1}}"),
      yaml("problem_yaml.terrain.file", "{gait: stand, terrain: height_map}"),
      yaml("problem_yaml.terrain.file", "{gait: stand, terrain: {name: height_map, file: /etc/passwd}}"),
      yaml("problem_yaml.terrain.grid.heights[1]",
           "{gait: stand, terrain: {name: height_map, grid: {origin: [0, 0], resolution: 0.1, "
           "heights: [[0, 0, 0], [0, 0]]}}}"),
      yaml("problem_yaml.solver.tolerance", "{solver: {tolerance: -1}}"),
      yaml("problem_yaml.solver.max_outer_iterations", "{solver: {max_outer_iterations: 0}}"),
      yaml("problem_yaml.solver.sparse_library", "{solver: {sparse_library: magic}}"),
      yaml("problem_yaml.discretization.base_node_dt", "{discretization: {base_node_dt: 1e-9}}"),
      yaml("problem_yaml.output.rate", "{output: {rate: 1e9}}"),
      yaml("problem_yaml.speed", "{speed: 3}"),
      yaml("problem_yaml.gaits_file", "{gaits_file: /etc/passwd}"),
      yaml("problem_yaml", "{gait: [stand"),
      yaml("problem_yaml", "[1, 2]"),
      yaml("problem_yaml.reference.points", many_points),
      yaml("problem_yaml.reference.points[1].t",
           "{reference: {points: [{t: 0.5, position: [0, 0, 0]}, {t: .nan, position: [0, 0, 0]}]}}"),
      {"request_id", [](auto& r) { r.request_id(std::string(kMaxIdLength + 1, 'x')); }},
      {"deadline_s", [](auto& r) { r.deadline_s(-3); }},
  };
  return kinds;
}

TEST_F(PlanServiceTest, MalformedRequestsGetTypedErrorsNamingTheField) {
  auto server = StartServer("bad");
  auto client = MakeClient();
  ASSERT_TRUE(client->WaitForServers(1, milliseconds(20000)));
  auto base = MakePlanRequest(Stand());
  ASSERT_TRUE(base.ok());
  const auto kinds = MalformedKinds();
  ASSERT_GE(kinds.size(), 10u);
  for (const Malformed& kind : kinds) {
    PlanService::Request request = *base;
    kind.mutate(request);
    PlanCallOptions call;
    call.timeout = milliseconds(20000);
    auto reply = client->Plan(request, call).get();
    ASSERT_TRUE(reply.ok()) << kind.field << ": " << reply.status().message();
    EXPECT_EQ(reply->code, kPlanBadRequest) << kind.field << ": " << reply->message;
    EXPECT_EQ(reply->error_field, kind.field) << reply->message;
    EXPECT_FALSE(reply->message.empty());
    EXPECT_FALSE(reply->has_plan);
  }
  // The server is still up and solves a valid request.
  auto reply = client->Plan(Stand()).get();
  ASSERT_TRUE(reply.ok()) << reply.status().message();
  EXPECT_EQ(reply->code, kPlanOk) << reply->message;
  EXPECT_TRUE(server->running());

  // vertebra-client exits 2 with the server's text.
  std::string out;
  EXPECT_EQ(RunClientCli({"plan", "--gait", "moonwalk", "--out", TempDir("bad-cli")}, &out), 2) << out;
  EXPECT_NE(out.find("moonwalk"), std::string::npos) << out;
  EXPECT_NE(out.find("gait"), std::string::npos) << out;
}

TEST_F(PlanServiceTest, EightClientsMixedRequestsEachAnsweredOnce) {
  auto server = StartServer("conc", 2, 12);
  constexpr int kClients = 8, kPerClient = 25;
  std::vector<std::unique_ptr<VertebraClient>> clients;
  for (int i = 0; i < kClients; ++i) clients.push_back(MakeClient());
  for (auto& c : clients) ASSERT_TRUE(c->WaitForServers(1, milliseconds(20000)));
  auto stand = MakePlanRequest(Stand());
  ASSERT_TRUE(stand.ok());
  auto trot = MakePlanRequest(SmallTrot());
  ASSERT_TRUE(trot.ok());
  const auto kinds = MalformedKinds();
  const IkService::Request ik_request = NominalIkRequest();
  constexpr int kIkPerClient = 10;
  int ik_ok = 0;

  std::mutex mu;
  std::map<std::string, int> codes_by_id;  // request id -> code
  std::map<int, int> histogram;
  int lost = 0, mismatched = 0, wrong_code = 0;
  std::vector<std::thread> threads;
  const auto start = Clock::now();
  for (int i = 0; i < kClients; ++i) {
    threads.emplace_back([&, i] {
      VertebraClient& c = *clients[i];
      std::vector<std::pair<std::string, bool>> sent;  // id, malformed
      std::vector<std::future<Result<PlanReply>>> futures;
      for (int k = 0; k < kPerClient; ++k) {
        PlanService::Request request = *stand;
        const bool bad = k % 3 == 1;
        if (bad) kinds[(i + k) % kinds.size()].mutate(request);
        if (k % 3 == 2) request = *trot;
        PlanCallOptions call;
        call.request_id = "c" + std::to_string(i) + "-" + std::to_string(k);
        if (bad && kinds[(i + k) % kinds.size()].field == "request_id") call.request_id.clear();
        call.timeout = milliseconds(55000);
        if (call.request_id.empty()) {
          request.request_id(std::string(kMaxIdLength + 1, 'x'));
          call.request_id = request.request_id();
        }
        sent.emplace_back(call.request_id, bad);
        futures.push_back(c.Plan(request, call));
        if (futures.size() % 5 == 0) futures[futures.size() - 5].wait();  // up to 5 in flight
      }
      // IK queries between the plans (their replies reach every client: each
      // must take its own and drop the others').
      for (int k = 0; k < kIkPerClient; ++k) {
        auto r = c.Ik(ik_request).get();
        std::lock_guard<std::mutex> lock(mu);
        if (!r.ok()) {
          ++lost;
        } else if (r->code() != 0) {
          ++wrong_code;
        } else {
          ++ik_ok;
        }
      }
      for (size_t k = 0; k < futures.size(); ++k) {
        auto r = futures[k].get();
        std::lock_guard<std::mutex> lock(mu);
        if (!r.ok()) {
          ++lost;
          continue;
        }
        if (r->request_id != sent[k].first) ++mismatched;
        if (sent[k].second ? r->code != kPlanBadRequest
                           : (r->code != kPlanOk && r->code != kPlanBusy && r->code != kPlanInfeasible))
          ++wrong_code;
        ++histogram[r->code];
        codes_by_id[std::to_string(i) + "/" + std::to_string(k)] = r->code;
      }
    });
  }
  for (auto& t : threads) t.join();
  std::cerr << "200 requests in " << Since(start) << " s:";
  for (auto [code, n] : histogram) std::cerr << " " << PlanCodeName(code) << "=" << n;
  std::cerr << "\n";
  EXPECT_EQ(lost, 0);
  EXPECT_EQ(mismatched, 0);
  EXPECT_EQ(wrong_code, 0);
  EXPECT_EQ(codes_by_id.size(), static_cast<size_t>(kClients * kPerClient));
  EXPECT_EQ(ik_ok, kClients * kIkPerClient);
  EXPECT_GT(histogram[kPlanOk], 0);
  for (const auto& c : clients) {  // no call saw a second reply, no reply went unmatched
    const ClientStats stats = c->plan_stats();
    EXPECT_EQ(stats.replies_duplicate, 0u);
    EXPECT_EQ(stats.replies_unmatched, 0u);
    // Every reply reaches every client's reader (rmw_fastrtps's protocol); the
    // others' are dropped by related_sample_identity.
    EXPECT_LE(stats.replies_foreign, static_cast<uint64_t>((kClients - 1) * kPerClient));
    EXPECT_EQ(stats.replies_matched, static_cast<uint64_t>(kPerClient));
    const ClientStats ik = c->ik_stats();
    EXPECT_EQ(ik.replies_matched, static_cast<uint64_t>(kIkPerClient));
    EXPECT_EQ(ik.replies_duplicate, 0u);
    EXPECT_EQ(ik.replies_unmatched, 0u);
  }
  EXPECT_TRUE(server->running());
}

TEST_F(PlanServiceTest, DeadlineShorterThanTheSolveGetsATimeoutReplyInTime) {
  auto server = StartServer("dl", 1);
  auto client = MakeClient();
  ASSERT_TRUE(client->WaitForServers(1, milliseconds(20000)));
  const double deadline = 4.0;
  PlanCallOptions call;
  call.deadline_s = deadline;
  const auto start = Clock::now();
  auto reply = client->Plan(LongGallop(), call).get();
  const double elapsed = Since(start);
  ASSERT_TRUE(reply.ok()) << reply.status().message();
  std::cerr << "deadline " << deadline << " s: reply after " << elapsed << " s (" << reply->message << ")\n";
  EXPECT_EQ(reply->code, kPlanTimeLimit) << reply->message;
  EXPECT_TRUE(reply->has_plan) << "the best iterate comes with the timeout";
  EXPECT_FALSE(reply->plan_json.empty());
  // The solver stops at its next check after the deadline and then writes the
  // best iterate; on a loaded 2-core machine one inner iteration of this gallop
  // plus the dense check take up to about 1 s (4.43 s measured once under load).
  EXPECT_LE(elapsed, deadline + 1.5);
  EXPECT_GE(elapsed, deadline * 0.9);
}

TEST_F(PlanServiceTest, CancelStopsARunningSolve) {
  auto server = StartServer("cx", 1);
  auto client = MakeClient();
  ASSERT_TRUE(client->WaitForServers(1, milliseconds(20000)));
  std::atomic<int> progress{0};
  ASSERT_TRUE(client->SubscribeProgress([&](const PlanProgress& p) {
    if (p.request_id() == "long-1" && p.state() == kPlanRunning) ++progress;
  }).ok());
  PlanCallOptions call;
  call.request_id = "long-1";
  call.deadline_s = 50;
  auto future = client->Plan(LongGallop(), call);
  const auto t0 = Clock::now();
  while (progress.load() < 2 && Since(t0) < 30) std::this_thread::sleep_for(milliseconds(20));
  EXPECT_GE(progress.load(), 2) << "progress (running, then outer iterations) was published";
  const auto cancelled_at = Clock::now();
  auto cancel = client->Cancel("long-1").get();
  ASSERT_TRUE(cancel.ok()) << cancel.status().message();
  EXPECT_TRUE(cancel->found);
  ASSERT_EQ(future.wait_for(std::chrono::seconds(10)), std::future_status::ready);
  auto reply = future.get();
  ASSERT_TRUE(reply.ok()) << reply.status().message();
  EXPECT_EQ(reply->code, kPlanCancelled) << reply->message;
  EXPECT_LT(Since(cancelled_at), 5.0);
  // Cancelling it again finds nothing.
  auto again = client->Cancel("long-1").get();
  ASSERT_TRUE(again.ok());
  EXPECT_FALSE(again->found);
}

TEST_F(PlanServiceTest, FullQueueAnswersBusy) {
  auto server = StartServer("busy", 1, 1);
  auto client = MakeClient();
  ASSERT_TRUE(client->WaitForServers(1, milliseconds(20000)));
  std::vector<std::future<Result<PlanReply>>> futures;
  PlanCallOptions call;
  call.deadline_s = 3;  // the long ones end at their deadline
  for (int i = 0; i < 4; ++i) futures.push_back(client->Plan(LongGallop(), call));
  std::map<int, int> codes;
  for (auto& f : futures) {
    auto r = f.get();
    ASSERT_TRUE(r.ok()) << r.status().message();
    ++codes[r->code];
  }
  EXPECT_GE(codes[kPlanBusy], 1);
  EXPECT_EQ(codes[kPlanBusy] + codes[kPlanTimeLimit], 4);
}

TEST_F(PlanServiceTest, KilledClientProcessDoesNotDisturbTheServer) {
  auto server = StartServer("kc", 1);
  auto client = MakeClient();
  ASSERT_TRUE(client->WaitForServers(1, milliseconds(20000)));
  {
    std::vector<std::string> argv = ClientArgs(domain_, kProfile);
    argv.insert(argv.end(), {"plan", "--gait", "gallop", "--distance", "4", "--duration", "4", "--max-time", "6",
                             "--threads", "1", "--deadline", "6", "--out", TempDir("doomed")});
    ChildProcess doomed(argv);
    std::this_thread::sleep_for(milliseconds(2500));  // discovered the server and sent the request
    doomed.Stop(SIGKILL, milliseconds(2000));
  }
  auto reply = client->Plan(Stand()).get();
  ASSERT_TRUE(reply.ok()) << reply.status().message();
  EXPECT_EQ(reply->code, kPlanOk) << reply->message;
  EXPECT_TRUE(server->running());
}

TEST_F(PlanServiceTest, ServerStoppedAndRestartedServesTheNextRequest) {
  auto client = MakeClient();
  {
    auto server = StartServer("rs", 1);
    ASSERT_TRUE(client->WaitForServers(1, milliseconds(20000)));
    auto reply = client->Plan(Stand()).get();
    ASSERT_TRUE(reply.ok()) << reply.status().message();
    EXPECT_EQ(reply->code, kPlanOk) << reply->message;
    // SIGTERM with a solve in flight: it is cancelled and answered, and the server exits 0.
    PlanCallOptions call;
    call.deadline_s = 50;
    auto in_flight = client->Plan(LongGallop(), call);
    std::this_thread::sleep_for(milliseconds(1500));
    const int status = server->Stop(SIGTERM, milliseconds(15000));
    ASSERT_TRUE(WIFEXITED(status)) << status;
    EXPECT_EQ(WEXITSTATUS(status), 0);
    ASSERT_EQ(in_flight.wait_for(std::chrono::seconds(5)), std::future_status::ready);
    auto r = in_flight.get();
    ASSERT_TRUE(r.ok()) << r.status().message();
    EXPECT_EQ(r->code, kPlanCancelled) << r->message;
  }
  auto server = StartServer("rs", 1);
  auto reply = client->Plan(Stand()).get();  // waits (discovery timeout) for the new instance
  ASSERT_TRUE(reply.ok()) << reply.status().message();
  EXPECT_EQ(reply->code, kPlanOk) << reply->message;
}

TEST_F(PlanServiceTest, TwoServersEachRequestAnsweredOnceBothServe) {
  auto a = StartServer("A", 1);
  auto b = StartServer("B", 1);
  auto client = MakeClient();
  ASSERT_TRUE(client->WaitForServers(2, milliseconds(20000)));
  std::vector<std::future<Result<PlanReply>>> futures;
  std::vector<std::string> ids;
  for (int i = 0; i < 12; ++i) {
    PlanCallOptions call;
    call.request_id = "two-" + std::to_string(i);
    ids.push_back(call.request_id);
    futures.push_back(client->Plan(Stand(), call));
  }
  std::map<std::string, int> by_server;
  std::set<std::string> answered;
  for (size_t i = 0; i < futures.size(); ++i) {
    auto r = futures[i].get();
    ASSERT_TRUE(r.ok()) << r.status().message();
    EXPECT_EQ(r->request_id, ids[i]);
    EXPECT_TRUE(r->code == kPlanOk || r->code == kPlanBusy) << r->message;
    EXPECT_TRUE(answered.insert(r->request_id).second);
    ++by_server[r->server_name];
  }
  EXPECT_EQ(answered.size(), ids.size());
  EXPECT_GE(by_server["A"], 1);
  EXPECT_GE(by_server["B"], 1);
  EXPECT_EQ(by_server["A"] + by_server["B"], 12);

  // IK queries (no content filter: every server sees every query and answers
  // only those addressed to it) are answered once each, by both servers.
  const IkService::Request ik_request = NominalIkRequest();
  std::map<std::string, int> ik_by_server;
  for (int i = 0; i < 40; ++i) {
    auto r = client->Ik(ik_request).get();
    ASSERT_TRUE(r.ok()) << r.status().message();
    EXPECT_EQ(r->code(), 0) << r->message();
    ++ik_by_server[r->info().server_name()];
  }
  EXPECT_GE(ik_by_server["A"], 1);
  EXPECT_GE(ik_by_server["B"], 1);
  const ClientStats ik_stats = client->ik_stats();
  EXPECT_EQ(ik_stats.replies_matched, 40u);
  EXPECT_EQ(ik_stats.replies_duplicate, 0u);
  EXPECT_EQ(ik_stats.replies_unmatched, 0u);

  // A named target is answered by that server only.
  PlanCallOptions call;
  call.target = "B";
  auto r = client->Plan(Stand(), call).get();
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->server_name, "B");
}

TEST_F(PlanServiceTest, IkQueryMatchesInProcessIkAndRejectsBadInput) {
  auto server = StartServer("ik", 1);
  auto client = MakeClient();
  ASSERT_TRUE(client->WaitForServers(1, milliseconds(20000)));
  auto model = LoadRobot("spot_articulated");
  ASSERT_TRUE(model.ok());
  auto ik = RobotIk::FromModel(**model);
  ASSERT_TRUE(ik.ok());
  // Feet of a posture with bent torso joints and the base shifted; IK must recover the legs.
  Eigen::VectorXd q = (*model)->nominal_joint_positions();
  q[0] = 0.1, q[1] = -0.15;
  const Vec3 theta(0.05, -0.1, 0.3), r_IB(0.2, -0.1, 0.48);
  KinematicsData data(**model);
  CalcForwardKinematics(**model, theta, r_IB, q, &data);
  IkService::Request request;
  request.robot("spot_articulated");
  request.base_position().x(r_IB.x()), request.base_position().y(r_IB.y()), request.base_position().z(r_IB.z());
  request.base_euler().x(theta.x()), request.base_euler().y(theta.y()), request.base_euler().z(theta.z());
  request.torso_joints({q[0], q[1]});
  for (int f = 0; f < kNumFeet; ++f) {
    const Vec3 p = FootPosition(**model, data, f);
    vertebra_msgs::msg::Vec3 v;
    v.x(p.x()), v.y(p.y()), v.z(p.z());
    request.feet().push_back(v);
  }
  auto reply = client->Ik(request).get();
  ASSERT_TRUE(reply.ok()) << reply.status().message();
  EXPECT_EQ(reply->code(), 0) << reply->message();
  ASSERT_EQ(reply->q().size(), static_cast<size_t>(q.size()));
  for (int i = 0; i < q.size(); ++i) EXPECT_NEAR(reply->q()[i], q[i], 1e-6) << reply->joint_names()[i];
  IkService::Response local;
  ASSERT_TRUE(SolveIkRequest(**model, *ik, request, &local).ok());
  EXPECT_EQ(reply->q(), local.q());  // same code, same answer, bit for bit

  std::vector<std::pair<std::string, std::function<void(IkService::Request&)>>> bad = {
      {"feet", [](auto& r) { r.feet().pop_back(); }},
      {"feet[2]", [](auto& r) { r.feet()[2].z(std::nan("")); }},
      {"torso_joints", [](auto& r) { r.torso_joints({0.0}); }},
      {"base_euler", [](auto& r) { r.base_euler().y(INFINITY); }},
      {"robot", [](auto& r) { r.robot("nope"); }},
  };
  for (const auto& [field, mutate] : bad) {
    IkService::Request broken = request;
    mutate(broken);
    auto r = client->Ik(broken).get();
    ASSERT_TRUE(r.ok()) << r.status().message();
    EXPECT_EQ(r->code(), kPlanBadRequest) << field;
    EXPECT_EQ(r->error_field(), field) << r->message();
  }
  // Round-trip latency of a few hundred queries (the bench tool does 10^4).
  std::vector<double> us;
  for (int i = 0; i < 300; ++i) {
    const auto t0 = Clock::now();
    auto r = client->Ik(request).get();
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    ASSERT_TRUE(r.ok());
  }
  std::sort(us.begin(), us.end());
  std::cerr << "IK round trip: median " << us[us.size() / 2] << " us, p99 " << us[us.size() * 99 / 100] << " us\n";
}

// IK is answered on the server's DDS thread. A client's first query can reach
// the server before the server's reply writer has matched that client's reply
// reader; such a query must be handed to the dispatch thread (which waits for
// the match), not answered into the void or left blocking the DDS thread.
// Shipped transports (shared memory and UDP), a client that is up before the
// server starts: the order in which vertebra-client meets a fresh server.
TEST_F(PlanServiceTest, FreshClientsFirstIkQueryIsAnswered) {
  const IkService::Request request = NominalIkRequest();
  for (int i = 0; i < 4; ++i) {
    auto client = MakeClient(kShmUdpProfile);
    auto server = StartServer("ikfresh" + std::to_string(i), 1, 16, kShmUdpProfile);
    ASSERT_TRUE(client->WaitForServers(1, milliseconds(20000)));
    const auto t0 = Clock::now();
    auto r = client->Ik(request, kAnyServer, milliseconds(8000)).get();  // at once: no settling time
    ASSERT_TRUE(r.ok()) << "client " << i << ": " << r.status().message();
    EXPECT_EQ(r->code(), 0) << r->message();
    EXPECT_LT(Since(t0), 4.0) << "client " << i;
    // Later queries of the same client, right behind the first.
    for (int k = 0; k < 20; ++k) {
      auto again = client->Ik(request).get();
      ASSERT_TRUE(again.ok()) << again.status().message();
    }
    EXPECT_EQ(client->ik_stats().replies_matched, 21u);
  }
}

// Sustained IK traffic from two clients for several seconds: the server's
// dispatch thread wakes every 200 ms while DDS threads answer inline, so a
// lock-order mistake between them (a deadlock that silences the IK service)
// shows up here as unanswered queries.
TEST_F(PlanServiceTest, SustainedIkTrafficIsAllAnswered) {
  auto server = StartServer("iksustain", 1, 16, kShmUdpProfile);
  const IkService::Request request = NominalIkRequest();
  std::atomic<int> answered{0}, failed{0};
  std::vector<std::thread> threads;
  for (int c = 0; c < 2; ++c) {
    threads.emplace_back([&] {
      auto client = MakeClient(kShmUdpProfile);
      if (!client->WaitForServers(1, milliseconds(20000))) {
        ++failed;
        return;
      }
      const auto end = Clock::now() + std::chrono::seconds(4);
      while (Clock::now() < end) {
        auto r = client->Ik(request, kAnyServer, milliseconds(3000)).get();
        (r.ok() && r->code() == 0 ? answered : failed)++;
      }
    });
  }
  for (auto& t : threads) t.join();
  std::cerr << "IK queries in 4 s from 2 clients: " << answered << " answered, " << failed << " failed\n";
  EXPECT_EQ(failed.load(), 0);
  EXPECT_GT(answered.load(), 1000);
}

TEST_F(PlanServiceTest, NoServerIsExitSevenWithAClearMessage) {
  std::string out;
  const auto start = Clock::now();
  const int rc = RunClientCli({"--discovery-timeout", "1", "plan", "--gait", "stand", "--out", TempDir("none")}, &out);
  EXPECT_EQ(rc, 7) << out;
  EXPECT_NE(out.find("no vertebra-server discovered"), std::string::npos) << out;
  EXPECT_LT(Since(start), 10.0);
}

// `vertebra-client plan` prints its request id on stderr at once;
// `vertebra-client cancel --id <that id>` from another process is refused
// (issue 15 item 6: only the sender may cancel, exit 10), and Ctrl-C in the
// plan's own process cancels it (exit 6).
TEST_F(PlanServiceTest, PlanPrintsItsIdOnlyItsSenderCancelsIt) {
  auto server = StartServer("cli-cancel", 1);
  auto client = MakeClient();
  ASSERT_TRUE(client->WaitForServers(1, milliseconds(20000)));
  const std::string dir = TempDir("cli-cancel");
  std::filesystem::create_directories(dir);
  const std::string err = dir + "/plan.stderr";
  std::string cmd = "exec";
  for (const auto& a : ClientArgs(domain_, kProfile)) cmd += " '" + a + "'";
  cmd += " plan --gait gallop --distance 8 --duration 8 --max-time 60 --threads 1 --out '" + dir + "/out' 2> '" + err +
         "' > /dev/null";
  ChildProcess plan({"/bin/sh", "-c", cmd});
  ASSERT_TRUE(plan.started());
  std::string id;
  const auto t0 = Clock::now();
  while (id.empty() && Since(t0) < 20) {
    std::istringstream lines(ReadFile(err));
    std::string line;
    while (std::getline(lines, line))
      if (line.rfind("request ", 0) == 0) id = line.substr(8);
    if (id.empty()) std::this_thread::sleep_for(milliseconds(20));
  }
  ASSERT_FALSE(id.empty()) << "no 'request <id>' line on stderr: " << ReadFile(err);
  std::this_thread::sleep_for(milliseconds(1500));  // queued, then running
  std::string out;
  EXPECT_EQ(RunClientCli({"cancel", "--id", id}, &out), 10) << out;
  EXPECT_NE(out.find("cancel " + id + " refused"), std::string::npos) << out;
  EXPECT_TRUE(plan.running()) << ReadFile(err);
  const int status = plan.Stop(SIGINT, milliseconds(15000));
  ASSERT_TRUE(WIFEXITED(status)) << ReadFile(err);
  EXPECT_EQ(WEXITSTATUS(status), kPlanCancelled) << ReadFile(err);
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/plan.json")) << "the best iterate is written: " << ReadFile(err);
  std::filesystem::remove_all(dir);
}

// `vertebra-client servers` lists every live server with its load, every time.
TEST_F(PlanServiceTest, ServersListsBothLiveServersEveryTime) {
  auto a = StartServer("list-a", 1);
  auto b = StartServer("list-b", 1);
  auto client = MakeClient();
  ASSERT_TRUE(client->WaitForServers(2, milliseconds(20000)));
  // 20 calls, four at a time (each waits its discovery time).
  constexpr int kCalls = 20, kParallel = 4;
  int both = 0;
  for (int round = 0; round < kCalls / kParallel; ++round) {
    std::vector<std::future<std::pair<int, std::string>>> calls;
    for (int i = 0; i < kParallel; ++i) {
      calls.push_back(std::async(std::launch::async, [this] {
        std::string out;
        const int code = RunClientCli({"servers"}, &out);  // the default wait, 2 s
        return std::make_pair(code, out);
      }));
    }
    for (auto& f : calls) {
      auto [code, out] = f.get();
      EXPECT_EQ(code, 0) << out;
      const bool has_a = out.find("list-a ") != std::string::npos, has_b = out.find("list-b ") != std::string::npos;
      EXPECT_NE(out.find("queue 0  busy 0/1"), std::string::npos) << out;
      if (has_a && has_b) ++both;
    }
  }
  EXPECT_EQ(both, kCalls);
}

// A long plan from `vertebra-client plan` in the background: stderr into
// `err`; returns once it printed its request id (empty: it did not).
std::string StartLongCliPlan(int domain, const std::string& dir, const std::string& err,
                             std::unique_ptr<ChildProcess>* child) {
  std::string cmd = "exec";
  for (const auto& a : ClientArgs(domain, kProfile)) cmd += " '" + a + "'";
  cmd += " plan --gait gallop --distance 8 --duration 8 --max-time 60 --threads 1 --out '" + dir + "/out' 2> '" +
         err + "' > /dev/null";
  *child = std::make_unique<ChildProcess>(std::vector<std::string>{"/bin/sh", "-c", cmd});
  const auto t0 = Clock::now();
  while (Since(t0) < 20) {
    std::istringstream lines(ReadFile(err));
    std::string line;
    while (std::getline(lines, line))
      if (line.rfind("request ", 0) == 0) return line.substr(8);
    std::this_thread::sleep_for(milliseconds(20));
  }
  return "";
}

// Issue 15 item 4: a server killed mid-plan -> the client exits 9 within 5 s.
TEST_F(PlanServiceTest, ServerKilledMidPlanClientExitsNineWithinFiveSeconds) {
  auto server = StartServer("killed", 1);
  auto client = MakeClient();
  ASSERT_TRUE(client->WaitForServers(1, milliseconds(20000)));
  const std::string dir = TempDir("killed");
  std::filesystem::create_directories(dir);
  std::unique_ptr<ChildProcess> plan;
  const std::string err = dir + "/plan.stderr";
  ASSERT_FALSE(StartLongCliPlan(domain_, dir, err, &plan).empty()) << ReadFile(err);
  // Running: the server announces a busy worker.
  auto busy = [&] {
    for (const auto& s : client->PlanServerInfos())
      if (s.name == "killed" && s.workers_busy == 1) return true;
    return false;
  };
  const auto t0 = Clock::now();
  while (!busy() && Since(t0) < 30) std::this_thread::sleep_for(milliseconds(20));
  ASSERT_TRUE(busy()) << "the request never ran: " << ReadFile(err);
  server->Stop(SIGKILL, milliseconds(2000));
  const auto killed = Clock::now();
  // Signal 0 sends nothing: Stop only waits (up to 10 s) for the exit.
  const int status = plan->Stop(0, milliseconds(10000));
  const double took = Since(killed);
  EXPECT_LT(took, 5.0) << ReadFile(err);
  ASSERT_TRUE(WIFEXITED(status)) << ReadFile(err);
  EXPECT_EQ(WEXITSTATUS(status), 9) << ReadFile(err);
  std::filesystem::remove_all(dir);
}

// Issue 15 item 4: a client killed mid-plan -> the server cancels its request
// (once the client's DDS lease, 4 s, has run out) and the worker is free.
TEST_F(PlanServiceTest, ClientKilledMidPlanServerCancelsItsRequest) {
  const std::string dir = TempDir("client-gone");
  std::filesystem::create_directories(dir);
  const std::string log = dir + "/server.log";
  std::string cmd = "exec";
  for (const auto& a : ServerArgs(domain_, "gone", kProfile)) cmd += " '" + a + "'";
  cmd += " --workers 1 --lifetime-s 120 > '" + log + "' 2>&1";
  ChildProcess server({"/bin/sh", "-c", cmd});
  auto client = MakeClient();
  ASSERT_TRUE(client->WaitForServers(1, milliseconds(20000)));
  std::unique_ptr<ChildProcess> plan;
  const std::string err = dir + "/plan.stderr";
  ASSERT_FALSE(StartLongCliPlan(domain_, dir, err, &plan).empty()) << ReadFile(err);
  std::this_thread::sleep_for(milliseconds(1500));
  plan->Stop(SIGKILL, milliseconds(2000));
  const auto killed = Clock::now();
  bool cancelled = false;
  while (!cancelled && Since(killed) < 15) {
    std::this_thread::sleep_for(milliseconds(100));
    cancelled = ReadFile(log).find("left: cancelling 1 running") != std::string::npos;
  }
  EXPECT_TRUE(cancelled) << ReadFile(log);
  std::cout << "client killed -> server cancelled its request after " << Since(killed) << " s\n";
  EXPECT_LT(Since(killed), 8.0);
  // The worker is free: a small plan is solved at once.
  PlanCallOptions call;
  call.deadline_s = 30;
  auto r = client->Plan(SmallTrot(), call).get();
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->code, kPlanOk) << r->message;
  EXPECT_LT(r->queue_time_s, 2.0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vertebra::service
