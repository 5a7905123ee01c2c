// Replanning over DDS (issue 14): warm starts from the server's cached plan by id
// (Plan request warm_start_id / warm_start_elapsed), the cold-start fallback for an id
// the server does not have (a restarted server), and the checks of the new fields.
// A real vertebra-server process (UDP loopback profile, so it can be killed and
// restarted on the same domain) and a VertebraClient on its own participant here.
// Each solve is a 1 s trot horizon with the joint-space families off (as vertebra-mpc's
// test loops): well under a second of solver time each.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <thread>

#include <nlohmann/json.hpp>

#include "service/child_process.h"
#include "service/service_test_support.h"
#include "support/initial_state_checks.h"
#include "vertebra/io/plan_io.h"
#include "vertebra/problem/initial_state.h"
#include "vertebra/service/vertebra_client.h"
#include "vertebra/terrain/terrain_factory.h"

namespace vertebra::service {
namespace {

using std::chrono::milliseconds;
using vertebra::test::ChildProcess;
using vertebra::test::ServerArgs;

constexpr double kPeriod = 0.05;  // [s] the replan period of the loop below

// The replan problem of vertebra-mpc: a 1 s trot horizon, the gait's own durations
// (the schedules of consecutive replans agree), toward a point 0.4 m ahead.
ProblemConfig Replan(const InitialState& state) {
  ProblemConfig c;
  c.robot = "spot_articulated";
  c.gait = "trot";
  c.duration = 1.0;
  c.cycle_rule = "fixed";
  c.final_at_rest = false;
  c.threads = 1;
  c.max_time = 30;
  c.joint_limits.leg_position = c.joint_limits.leg_velocity = false;
  c.joint_limits.leg_torque = c.joint_limits.torso_torque = false;
  c.goal_xy = Eigen::Vector2d(state.position.x() + 0.4, state.position.y());
  c.initial_state = state;
  return c;
}

class ReplanServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = vertebra::test::TestDomain(23);
    auto model = LoadRobot("spot_articulated");
    ASSERT_TRUE(model.ok()) << model.status().message();
    model_ = *model;
    auto terrain = MakeTerrain("flat", {});
    ASSERT_TRUE(terrain.ok());
    rest_ = RestInitialState(*model_, **terrain, 0.0, 0.0, 0.0);
  }

  std::unique_ptr<ChildProcess> StartServer() {
    std::vector<std::string> argv = ServerArgs(domain_, "replan");
    argv.insert(argv.end(), {"--workers", "1", "--lifetime-s", "120"});
    auto child = std::make_unique<ChildProcess>(argv);
    EXPECT_TRUE(child->started());
    return child;
  }

  // Waits until the only plan server the client sees is a ready one other than
  // instance `not_this` (a killed server is dropped within about 2 s); returns its instance.
  std::string WaitForInstance(VertebraClient& client, const std::string& not_this) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (std::chrono::steady_clock::now() < end) {
      const std::vector<ServerInfo> infos = client.PlanServerInfos();
      if (infos.size() == 1 && infos[0].ready && infos[0].instance != not_this) return infos[0].instance;
      std::this_thread::sleep_for(milliseconds(50));
    }
    return "";
  }

  Result<PlanReply> Call(VertebraClient& client, const ProblemConfig& config, const std::string& target,
                         const std::string& id, const std::string& warm_id = "", double elapsed = 0.0,
                         bool omit_csv = false) {
    PlanCallOptions call;
    call.omit_csv = omit_csv;
    call.target = target;
    call.request_id = id;
    call.warm_start_id = warm_id;
    call.warm_start_elapsed = elapsed;
    call.deadline_s = 60;
    call.max_resends = 0;
    return client.Plan(config, call).get();
  }

  // The plan of a reply, and the state it reaches `elapsed` after its start.
  LoadedPlan PlanOf(const PlanReply& reply) {
    auto plan = PlanFromJson(nlohmann::json::parse(reply.plan_json), model_.get());
    EXPECT_TRUE(plan.ok()) << plan.status().message();
    return plan.ok() ? std::move(plan).value() : LoadedPlan{};
  }
  InitialState StateAfter(const PlanReply& reply, const InitialState& start, double elapsed) {
    LoadedPlan plan = PlanOf(reply);
    std::array<double, kNumFeet> phase0{};
    for (int i = 0; i < kNumFeet; ++i) phase0[i] = start.feet[i].phase_time;
    const auto report = nlohmann::json::parse(reply.report_json);
    if (report.contains("initial_state"))
      for (int i = 0; i < kNumFeet; ++i)
        phase0[i] = report["initial_state"]["phase_time_used_s"][FootName(i)].get<double>();
    return InitialStateFromTrajectory(*plan.trajectory, phase0, elapsed);
  }
  static int Inner(const PlanReply& reply) {
    return nlohmann::json::parse(reply.report_json)["iterations"]["inner"].get<int>();
  }

  int domain_ = 0;
  RobotModelPtr model_;
  InitialState rest_;
};

// A loop of replans against one server: a cold first plan, a warm start by id (fewer
// iterations than the same problem cold, starting at the given state), then the server
// is restarted: the next request names a plan the new server never saw and gets a cold
// start that says so; the request after that is warm again, from the new server's plan.
TEST_F(ReplanServiceTest, WarmStartByIdAndColdFallbackAfterServerRestart) {
  auto server = StartServer();
  auto client = vertebra::test::MakeTestClient(domain_);
  ASSERT_NE(client, nullptr);
  const std::string first = WaitForInstance(*client, "");
  ASSERT_FALSE(first.empty()) << "no server";

  auto a = Call(*client, Replan(rest_), "replan", "replan-a");
  ASSERT_TRUE(a.ok()) << a.status().message();
  ASSERT_EQ(a->code, kPlanOk) << a->message;
  EXPECT_EQ(a->warm_start, "cold start");

  // One period later, from the state plan a reached.
  const InitialState s1 = StateAfter(*a, rest_, kPeriod);
  auto b = Call(*client, Replan(s1), "replan", "replan-b", "replan-a", kPeriod);
  ASSERT_TRUE(b.ok()) << b.status().message();
  ASSERT_EQ(b->code, kPlanOk) << b->message;
  EXPECT_EQ(b->warm_start.rfind("warm start from 'replan-a'", 0), 0u) << b->warm_start;
  const auto b_report = nlohmann::json::parse(b->report_json);
  ASSERT_TRUE(b_report.contains("warm_start")) << b->report_json.substr(0, 400);
  EXPECT_EQ(b_report["warm_start"]["source"], "cached plan 'replan-a'");
  EXPECT_EQ(b_report["warm_start"]["used"], true);
  EXPECT_EQ(b_report["warm_start"]["note"], b->warm_start);
  EXPECT_EQ(b_report["warm_start"]["elapsed_s"].get<double>(), kPeriod);
  testing_support::ExpectPlanStartsAt(*PlanOf(*b).trajectory, s1, *model_);
  // The cached plan's curves and its multipliers (PlanWarmStart::carry_multipliers).
  EXPECT_EQ(b_report["warm_start"]["multipliers"].get<std::string>().rfind("carried over (the default)", 0), 0u)
      << b_report["warm_start"]["multipliers"];
  // (Iterations are compared further down, on a replan from a plan that itself started
  // mid-gait: this first shift, from a plan that starts at rest and was refined once by
  // the dense check, took 184 warm vs 100 cold inner iterations on 2026-12-18, the same
  // in process: a property of the shifted guess, not of the cache.)

  // An id this server does not have: a cold start, not an error.
  auto unknown = Call(*client, Replan(s1), "replan", "replan-unknown", "no-such-plan", kPeriod);
  ASSERT_TRUE(unknown.ok()) << unknown.status().message();
  EXPECT_EQ(unknown->code, kPlanOk) << unknown->message;
  EXPECT_EQ(unknown->warm_start.rfind("cold start: no cached plan 'no-such-plan'", 0), 0u) << unknown->warm_start;
  // Bad values name the field (elapsed beyond the cached plan's 1 s horizon too).
  for (double bad : {-0.05, std::nan(""), 5.0}) {
    auto r = Call(*client, Replan(s1), "replan", "replan-bad", "replan-a", bad);
    ASSERT_TRUE(r.ok()) << r.status().message();
    EXPECT_EQ(r->code, kPlanBadRequest) << bad << ": " << r->message;
    EXPECT_EQ(r->error_field, "warm_start_elapsed") << bad << ": " << r->message;
  }

  // The server is restarted mid-loop (killed: nothing is shut down cleanly).
  server->Stop(SIGKILL, milliseconds(3000));
  server = StartServer();
  const std::string second = WaitForInstance(*client, first);
  ASSERT_FALSE(second.empty()) << "no restarted server";
  const InitialState s2 = StateAfter(*b, s1, kPeriod);
  auto c = Call(*client, Replan(s2), "replan", "replan-c", "replan-b", kPeriod);
  ASSERT_TRUE(c.ok()) << c.status().message();
  ASSERT_EQ(c->code, kPlanOk) << c->message;
  EXPECT_EQ(c->warm_start.rfind("cold start: no cached plan 'replan-b'", 0), 0u) << c->warm_start;
  const auto c_report = nlohmann::json::parse(c->report_json);
  ASSERT_TRUE(c_report.contains("warm_start"));
  EXPECT_EQ(c_report["warm_start"]["used"], false);
  testing_support::ExpectPlanStartsAt(*PlanOf(*c).trajectory, s2, *model_);
  // And warm again from the new server's plan.
  const InitialState s3 = StateAfter(*c, s2, kPeriod);
  auto d = Call(*client, Replan(s3), "replan", "replan-d", "replan-c", kPeriod);
  ASSERT_TRUE(d.ok()) << d.status().message();
  ASSERT_EQ(d->code, kPlanOk) << d->message;
  EXPECT_EQ(d->warm_start.rfind("warm start from 'replan-c'", 0), 0u) << d->warm_start;
  testing_support::ExpectPlanStartsAt(*PlanOf(*d).trajectory, s3, *model_);
  // The same problem cold: the shifted warm start takes fewer iterations.
  auto d_cold = Call(*client, Replan(s3), "replan", "replan-d-cold");
  ASSERT_TRUE(d_cold.ok()) << d_cold.status().message();
  ASSERT_EQ(d_cold->code, kPlanOk) << d_cold->message;
  EXPECT_EQ(d_cold->warm_start, "cold start");
  testing_support::ExpectPlanStartsAt(*PlanOf(*d_cold).trajectory, s3, *model_);
  EXPECT_LT(Inner(*d), Inner(*d_cold)) << "warm " << Inner(*d) << " vs cold " << Inner(*d_cold) << " inner iterations";
}

// omit_csv (what a replanning loop sends): the reply has the plan and its report but
// neither CSV text; the plan is the one the full reply of the same problem carries,
// byte for byte, and it can be warm-started from by id like any other.
TEST_F(ReplanServiceTest, OmitCsvRepliesCarryThePlanAndReportOnly) {
  auto server = StartServer();
  auto client = vertebra::test::MakeTestClient(domain_);
  ASSERT_NE(client, nullptr);
  ASSERT_FALSE(WaitForInstance(*client, "").empty()) << "no server";
  auto full = Call(*client, Replan(rest_), "replan", "full");
  ASSERT_TRUE(full.ok()) << full.status().message();
  ASSERT_EQ(full->code, kPlanOk) << full->message;
  auto lean = Call(*client, Replan(rest_), "replan", "lean", "", 0.0, /*omit_csv=*/true);
  ASSERT_TRUE(lean.ok()) << lean.status().message();
  ASSERT_EQ(lean->code, kPlanOk) << lean->message;
  EXPECT_FALSE(full->trajectory_csv.empty());
  EXPECT_FALSE(full->dense_csv.empty());
  EXPECT_TRUE(lean->has_plan);
  EXPECT_TRUE(lean->trajectory_csv.empty());
  EXPECT_TRUE(lean->dense_csv.empty());
  EXPECT_EQ(lean->plan_json, full->plan_json);
  EXPECT_EQ(nlohmann::json::parse(lean->report_json)["iterations"], nlohmann::json::parse(full->report_json)["iterations"]);
  const size_t full_bytes = full->plan_json.size() + full->report_json.size() + full->trajectory_csv.size() +
                            full->dense_csv.size();
  const size_t lean_bytes = lean->plan_json.size() + lean->report_json.size();
  std::printf("reply texts: %zu bytes in full, %zu with omit_csv (plan %zu, report %zu, trajectory.csv %zu, dense.csv %zu)\n",
              full_bytes, lean_bytes, full->plan_json.size(), full->report_json.size(), full->trajectory_csv.size(),
              full->dense_csv.size());
  EXPECT_LT(2 * lean_bytes, full_bytes);
  // Written by the client like a full reply, without the two CSV files.
  const std::string dir = ::testing::TempDir() + "/omit_csv_reply";
  ASSERT_TRUE(WritePlanReply(*lean, dir).ok());
  EXPECT_TRUE(std::filesystem::exists(dir + "/plan.json"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/report.json"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/trajectory.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/dense.csv"));
  // A warm start from the lean reply's plan.
  const InitialState s1 = StateAfter(*lean, rest_, kPeriod);
  auto next = Call(*client, Replan(s1), "replan", "lean-next", "lean", kPeriod, /*omit_csv=*/true);
  ASSERT_TRUE(next.ok()) << next.status().message();
  ASSERT_EQ(next->code, kPlanOk) << next->message;
  EXPECT_EQ(next->warm_start.rfind("warm start from 'lean'", 0), 0u) << next->warm_start;
  EXPECT_TRUE(next->trajectory_csv.empty());
}

// The cache is small and least-recently-used per client and robot (4 plans by
// default, config/server.yaml), and a client cannot warm-start from another's plan.
TEST_F(ReplanServiceTest, CacheKeepsTheLastFourPlansPerClientLeastRecentlyUsedFirst) {
  auto server = StartServer();
  auto client = vertebra::test::MakeTestClient(domain_);
  auto other = vertebra::test::MakeTestClient(domain_);
  ASSERT_NE(client, nullptr);
  ASSERT_NE(other, nullptr);
  ASSERT_TRUE(client->WaitForServers(1, milliseconds(30000)));
  ASSERT_TRUE(other->WaitForServers(1, milliseconds(30000)));
  const ProblemConfig c = Replan(rest_);
  auto plan = [&](VertebraClient& who, const std::string& id, const std::string& warm) -> std::string {
    auto r = Call(who, c, "replan", id, warm, 0.0);
    EXPECT_TRUE(r.ok()) << r.status().message();
    if (!r.ok()) return "no reply";
    EXPECT_TRUE(r->has_plan) << id << ": " << r->message;
    return r->warm_start;
  };
  for (const char* id : {"c0", "c1", "c2", "c3"}) EXPECT_EQ(plan(*client, id, ""), "cold start");
  // Using c0 makes it the most recent: the next plan evicts c1, the least recently used.
  EXPECT_EQ(plan(*client, "c4", "c0").rfind("warm start from 'c0'", 0), 0u);
  EXPECT_EQ(plan(*client, "c5", "c1").rfind("cold start: no cached plan 'c1'", 0), 0u);  // evicted; c2 goes
  EXPECT_EQ(plan(*client, "c6", "c0").rfind("warm start from 'c0'", 0), 0u);              // c3 goes
  EXPECT_EQ(plan(*client, "c7", "c2").rfind("cold start: no cached plan 'c2'", 0), 0u);
  // Another participant does not see this client's plans.
  EXPECT_EQ(plan(*other, "o0", "c0").rfind("cold start: no cached plan 'c0'", 0), 0u);
}

// The fields are checked before anything is queued: negative, NaN or infinite
// elapsed, an elapsed without an id, an id with a control character.
TEST_F(ReplanServiceTest, MalformedWarmStartFieldsAreBadRequestsNamingTheField) {
  ProblemConfig c = Replan(rest_);
  auto request = MakePlanRequest(c);
  ASSERT_TRUE(request.ok()) << request.status().message();
  struct Case {
    std::string id;
    double elapsed;
    std::string field;
  };
  const std::vector<Case> cases = {{"a", -1e-3, "warm_start_elapsed"},
                                   {"a", std::nan(""), "warm_start_elapsed"},
                                   {"a", INFINITY, "warm_start_elapsed"},
                                   {"a", 1e9, "warm_start_elapsed"},
                                   {"", 0.05, "warm_start_elapsed"},
                                   {"bad\nid", 0.05, "warm_start_id"},
                                   {std::string(300, 'x'), 0.05, "warm_start_id"}};
  for (const Case& k : cases) {
    PlanService::Request r = *request;
    r.warm_start_id(k.id);
    r.warm_start_elapsed(k.elapsed);
    std::string field;
    auto parsed = PlanRequestToConfig(r, &field);
    EXPECT_FALSE(parsed.ok()) << k.field << " " << k.elapsed;
    EXPECT_EQ(field, k.field) << parsed.status().message();
    EXPECT_NE(parsed.status().message().find(k.field), std::string::npos) << parsed.status().message();
  }
  // Over the wire, too (one case; the server answers before queueing).
  auto server = StartServer();
  auto client = vertebra::test::MakeTestClient(domain_);
  ASSERT_NE(client, nullptr);
  ASSERT_TRUE(client->WaitForServers(1, milliseconds(30000)));
  PlanService::Request r = *request;
  r.warm_start_elapsed(0.05);  // without an id
  PlanCallOptions call;
  call.deadline_s = 30;
  auto reply = client->Plan(r, call).get();
  ASSERT_TRUE(reply.ok()) << reply.status().message();
  EXPECT_EQ(reply->code, kPlanBadRequest) << reply->message;
  EXPECT_EQ(reply->error_field, "warm_start_elapsed") << reply->message;
}

}  // namespace
}  // namespace vertebra::service
