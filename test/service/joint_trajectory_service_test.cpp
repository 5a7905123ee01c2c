// End-to-end tests of whole-plan IK over real Fast DDS (vertebra/joint_trajectory):
// vertebra-server runs as a separate process on the UDP loopback profile; the
// clients are a VertebraClient in this process and vertebra-client processes;
// vertebra-ik (a separate process too) is the reference for the files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "service/child_process.h"
#include "service/service_test_support.h"
#include "vertebra/ik/plan_to_joints.h"
#include "vertebra/model/robot_model.h"
#include "vertebra/service/vertebra_client.h"
#include "vertebra/io/plan_io.h"
#include "vertebra/job/plan_job.h"

namespace vertebra::service {
namespace {

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;
using vertebra::test::ChildProcess;
namespace fs = std::filesystem;

using vertebra::test::ClientArgs;
using vertebra::test::ReadFile;
using vertebra::test::RunCommand;
using vertebra::test::ServerArgs;
const char* kProfile = vertebra::test::kUdpProfile;

class JointTrajectoryServiceTest : public ::testing::Test {
 protected:
  // One small plan for the whole suite (trot, 0.3 m in 1 s, one solver
  // thread), written as vertebra-solve writes it.
  static void SetUpTestSuite() {
    dir_ = new std::string((fs::temp_directory_path() / ("vertebra-jt-test-" + std::to_string(::getpid()))).string());
    fs::remove_all(*dir_);
    PlanJobResult job = RunPlanJob(vertebra::test::SmallTrot());
    ASSERT_EQ(job.exit_code, kExitSuccess) << job.message;
    ASSERT_TRUE(WritePlanOutputs(job, *dir_ + "/plan").ok());
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    dir_ = nullptr;
  }
  static std::string PlanPath() { return *dir_ + "/plan/plan.json"; }
  static std::string Dir(const std::string& name) {
    const std::string d = *dir_ + "/" + name;
    fs::create_directories(d);
    return d;
  }

  void SetUp() override { domain_ = vertebra::test::TestDomain(3); }

  std::unique_ptr<ChildProcess> StartServer(const std::string& name) {
    std::vector<std::string> argv = ServerArgs(domain_, name, kProfile);
    argv.insert(argv.end(), {"--workers", "1", "--lifetime-s", "110"});
    auto child = std::make_unique<ChildProcess>(argv);
    EXPECT_TRUE(child->started());
    return child;
  }

  std::unique_ptr<VertebraClient> MakeClient() { return vertebra::test::MakeTestClient(domain_, kProfile); }

  // vertebra-client with this test's domain and profile, then `args`.
  int RunClientCli(const std::vector<std::string>& args, std::string* output) {
    std::vector<std::string> argv = ClientArgs(domain_, kProfile);
    argv.insert(argv.end(), {"--discovery-timeout", "15"});
    argv.insert(argv.end(), args.begin(), args.end());
    return RunCommand(argv, output);
  }

  // A reply from the server for `request` (fails the test if the call fails).
  JointTrajectoryService::Response Call(VertebraClient& client, JointTrajectoryService::Request request) {
    auto reply = client.JointTrajectory(std::move(request), kAnyServer, milliseconds(60000)).get();
    EXPECT_TRUE(reply.ok()) << reply.status().message();
    return reply.ok() ? std::move(reply).value() : JointTrajectoryService::Response();
  }

  int domain_ = 0;
  static std::string* dir_;
};
std::string* JointTrajectoryServiceTest::dir_ = nullptr;

// vertebra-ik and vertebra-client (and the library's WriteJointTrajectoryReply)
// write the same bytes for the same plan and flags. Each writes to the same
// paths in turn, so even the summary's "source" and "joints_csv" agree, and
// both exit alike: 0 within every joint limit, 3 beyond one (the files are
// written either way).
TEST_F(JointTrajectoryServiceTest, RoundTripWritesTheFilesVertebraIkWrites) {
  auto server = StartServer("jt");
  const std::string plan = PlanPath();
  const std::string d = Dir("rt");
  const std::string csv = d + "/joints.csv", summary = d + "/joints.summary.json";
  const std::vector<std::vector<std::string>> flag_sets = {
      {"--rate", "1000"},
      {"--rate", "250", "--collocation-dt", "0.05", "--sigma-min", "0.05", "--condition-max", "50",
       "--no-model-accuracy"},
  };
  for (const auto& flags : flag_sets) {
    SCOPED_TRACE(flags[1]);
    fs::remove(csv), fs::remove(summary);
    std::vector<std::string> argv = {VERTEBRA_IK_EXE, "--plan", plan, "--out", csv, "--quiet"};
    argv.insert(argv.end(), flags.begin(), flags.end());
    std::string out;
    const int ik_code = RunCommand(argv, &out);
    ASSERT_TRUE(ik_code == 0 || ik_code == 3) << out;
    const std::string ik_csv = ReadFile(csv), ik_summary = ReadFile(summary);
    ASSERT_FALSE(ik_csv.empty());
    ASSERT_FALSE(ik_summary.empty());
    fs::remove(csv), fs::remove(summary);

    std::vector<std::string> args = {"ik", "--plan", plan, "--out", csv, "--quiet"};
    args.insert(args.end(), flags.begin(), flags.end());
    ASSERT_EQ(RunClientCli(args, &out), ik_code) << out;
    EXPECT_TRUE(ReadFile(csv) == ik_csv) << "joints.csv differs from vertebra-ik's";
    EXPECT_EQ(ReadFile(summary), ik_summary);
  }

  // The library: defaults of MakeJointTrajectoryRequest are vertebra-ik's.
  auto client = MakeClient();
  ASSERT_TRUE(client->WaitForServers(1, milliseconds(20000)));
  fs::remove(csv), fs::remove(summary);
  std::string out;
  const int ik_code = RunCommand({VERTEBRA_IK_EXE, "--plan", plan, "--out", csv, "--quiet"}, &out);
  ASSERT_TRUE(ik_code == 0 || ik_code == 3) << out;
  const std::string ik_csv = ReadFile(csv), ik_summary = ReadFile(summary);
  fs::remove(csv), fs::remove(summary);
  const JointTrajectoryService::Response reply = Call(*client, MakeJointTrajectoryRequest(ReadFile(plan)));
  ASSERT_EQ(reply.code(), ik_code == 0 ? kPlanOk : kPlanInfeasible) << reply.message();
  // The same verdict: vertebra-ik's one-line message is in the reply's.
  const JointLimitVerdict verdict = JointLimitVerdictOf(nlohmann::json::parse(ik_summary));
  EXPECT_EQ(verdict.within, ik_code == 0);
  if (!verdict.within) {
    EXPECT_NE(reply.message().find(verdict.message), std::string::npos) << reply.message();
  }
  EXPECT_EQ(reply.info().server_name(), "jt");
  ASSERT_TRUE(WriteJointTrajectoryReply(reply, csv, summary, plan).ok());
  EXPECT_TRUE(ReadFile(csv) == ik_csv);
  EXPECT_EQ(ReadFile(summary), ik_summary);

  // The documented layout: sample-major q[k * J + j], contact[k * 4 + f],
  // against the converter run here on the same plan.
  auto model = LoadRobot("spot_articulated");
  ASSERT_TRUE(model.ok());
  auto loaded = ReadPlanJson(plan, model->get());
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  PlanToJointsOptions opt;
  opt.collocation_dt = loaded->problem["discretization"]["dynamics_dt"].get<double>();
  auto local = PlanToJoints(*model, *loaded->trajectory, opt);
  ASSERT_TRUE(local.ok()) << local.status().message();
  const size_t N = local->t.size(), J = local->joint_names.size();
  ASSERT_EQ(N, 1001u);
  ASSERT_EQ(reply.t(), local->t);
  ASSERT_EQ(reply.joint_names(), local->joint_names);
  ASSERT_EQ(reply.q().size(), N * J);
  ASSERT_EQ(reply.tau().size(), N * J);
  ASSERT_EQ(reply.contact().size(), N * 4);
  size_t mismatches = 0;
  for (size_t k = 0; k < N; ++k) {
    for (size_t j = 0; j < J; ++j) {
      mismatches += reply.q()[k * J + j] != local->q(j, k);
      mismatches += reply.qd()[k * J + j] != local->qd(j, k);
      mismatches += reply.qdd()[k * J + j] != local->qdd(j, k);
      mismatches += reply.tau()[k * J + j] != local->tau(j, k);
    }
    for (int f = 0; f < 4; ++f) mismatches += reply.contact()[k * 4 + f] != local->contact[k][f];
  }
  EXPECT_EQ(mismatches, 0u);
  for (size_t j = 0; j < J; ++j) EXPECT_EQ(reply.joint_feet()[j], local->leg_joint_feet[j]);
  const auto s = nlohmann::json::parse(ReadFile(summary));
  EXPECT_EQ(s["source"], plan);
  EXPECT_EQ(s["joints_csv"], csv);
  EXPECT_EQ(s["num_samples"], 1001);
  EXPECT_TRUE(server->running());
}

// A plan whose LF foot is 2 m away from where the body can reach: converted
// (code 3, data and summary present, header status ok), vertebra-client exits
// 3 and writes the files vertebra-ik writes (vertebra-ik itself exits 3 too
// and reports the counts in summary.ik).
TEST_F(JointTrajectoryServiceTest, UnreachableFootIsCodeThreeWithTheFilesWritten) {
  auto server = StartServer("jtfar");
  const std::string d = Dir("far");
  const std::string plan = d + "/plan.json", csv = d + "/joints.csv", summary = d + "/joints.summary.json";
  {
    auto j = nlohmann::json::parse(ReadFile(PlanPath()));
    for (auto& block : j["feet"][0]["position_blocks"])
      for (auto& v : block) v = v.get<double>() + 2.0;
    std::ofstream(plan) << j.dump(2) << "\n";
  }
  std::string out;
  ASSERT_EQ(RunCommand({VERTEBRA_IK_EXE, "--plan", plan, "--rate", "200", "--quiet"}, &out), 3) << out;
  const std::string ik_csv = ReadFile(csv), ik_summary = ReadFile(summary);
  const auto s = nlohmann::json::parse(ik_summary);
  ASSERT_GT(s["ik"]["unreachable_samples"].get<int>(), 0) << "the test plan must have an unreachable foot";
  fs::remove(csv), fs::remove(summary);
  EXPECT_EQ(RunClientCli({"ik", "--plan", plan, "--rate", "200", "--quiet"}, &out), 3) << out;
  EXPECT_TRUE(ReadFile(csv) == ik_csv);
  EXPECT_EQ(ReadFile(summary), ik_summary);

  auto client = MakeClient();
  ASSERT_TRUE(client->WaitForServers(1, milliseconds(20000)));
  const JointTrajectoryService::Response reply = Call(*client, MakeJointTrajectoryRequest(ReadFile(plan), 200));
  EXPECT_EQ(reply.code(), kPlanInfeasible) << reply.message();
  EXPECT_TRUE(ReplyStatus(reply.info()).ok());
  EXPECT_TRUE(reply.error_field().empty());
  EXPECT_NE(reply.message().find("unreachable"), std::string::npos) << reply.message();
  EXPECT_EQ(reply.t().size(), 201u);
  EXPECT_FALSE(reply.summary_json().empty());
}

struct Malformed {
  std::string field;
  std::function<void(JointTrajectoryService::Request&, nlohmann::json& plan)> mutate;
};

TEST_F(JointTrajectoryServiceTest, MalformedRequestsGetTypedErrorsNamingTheField) {
  auto server = StartServer("jtbad");
  auto client = MakeClient();
  ASSERT_TRUE(client->WaitForServers(1, milliseconds(20000)));
  const std::string text = ReadFile(PlanPath());
  using Rq = JointTrajectoryService::Request;
  using J = nlohmann::json;
  // Each breaks one thing; the plan JSON (parsed) is re-serialized unless a
  // case sets plan_json itself (the "raw" cases mark that with a null plan).
  const std::vector<Malformed> kinds = {
      {"rate_hz", [](Rq& r, J&) { r.rate_hz(std::nan("")); }},
      {"rate_hz", [](Rq& r, J&) { r.rate_hz(-5); }},
      {"rate_hz", [](Rq& r, J&) { r.rate_hz(INFINITY); }},
      {"collocation_dt", [](Rq& r, J&) { r.collocation_dt(-INFINITY); }},
      {"collocation_dt", [](Rq& r, J&) { r.collocation_dt(1e-6); }},
      {"sigma_min", [](Rq& r, J&) { r.sigma_min(-0.1); }},
      {"condition_max", [](Rq& r, J&) { r.condition_max(std::nan("")); }},
      {"robot", [](Rq& r, J&) { r.robot("no_such_robot"); }},
      {"robot", [](Rq& r, J&) { r.robot("spot_rigid"); }},  // loaded, but the plan is spot_articulated's
      {"robot", [](Rq& r, J&) { r.robot(std::string("spot\x01")); }},
      {"plan_json", [](Rq& r, J& p) { p = nullptr, r.plan_json(""); }},
      {"plan_json", [](Rq& r, J& p) { p = nullptr, r.plan_json("{\"schema_version\": 1"); }},
      {"plan_json.robot.id", [](Rq&, J& p) { p["robot"]["id"] = "robot_nobody_loaded"; }},
      {"plan_json.robot.model_hash", [](Rq&, J& p) { p["robot"]["model_hash"] = "0123456789abcdef"; }},
      {"plan_json.layout.duration", [](Rq&, J& p) { p["layout"]["duration"] = -1.0; }},
      {"plan_json.feet", [](Rq&, J& p) { p.erase("feet"); }},
      {"plan_json.base_position.nodes[3]", [](Rq&, J& p) { p["base_position"]["nodes"][3].erase(0); }},
      {"plan_json.schema_version", [](Rq&, J& p) { p["schema_version"] = 99; }},
  };
  for (const Malformed& kind : kinds) {
    Rq request = MakeJointTrajectoryRequest(text);
    J plan = J::parse(text);
    kind.mutate(request, plan);
    if (!plan.is_null()) request.plan_json(plan.dump(2));
    const JointTrajectoryService::Response reply = Call(*client, request);
    EXPECT_EQ(reply.code(), kPlanBadRequest) << kind.field << ": " << reply.message();
    EXPECT_EQ(reply.error_field(), kind.field) << reply.message();
    EXPECT_NE(reply.message().find(kind.field), std::string::npos) << reply.message();
    EXPECT_EQ(ReplyStatus(reply.info()).code(), StatusCode::kInvalidArgument) << kind.field;
    EXPECT_TRUE(reply.t().empty() && reply.q().empty() && reply.summary_json().empty()) << kind.field;
  }
  // The server is still up and converts a valid request (robot named explicitly).
  Rq valid = MakeJointTrajectoryRequest(text, 200);
  valid.robot("spot_articulated");
  const JointTrajectoryService::Response reply = Call(*client, valid);
  // Converted: 0 within every joint limit, 3 beyond one (data and summary carried either way).
  EXPECT_TRUE(reply.code() == kPlanOk || reply.code() == kPlanInfeasible) << reply.message();
  EXPECT_EQ(reply.t().size(), 201u);
  EXPECT_TRUE(server->running());

  // vertebra-client exits 2 with the server's text.
  const std::string d = Dir("bad");
  std::ofstream(d + "/broken.json") << "{\"schema_version\": 1";
  std::string out;
  EXPECT_EQ(RunClientCli({"ik", "--plan", d + "/broken.json", "--out", d + "/j.csv"}, &out), 2) << out;
  EXPECT_NE(out.find("rejected the request: field 'plan_json': not valid JSON"), std::string::npos) << out;
  EXPECT_EQ(RunClientCli({"ik", "--plan", PlanPath(), "--robot", "spot_rigid", "--out", d + "/j.csv"}, &out), 2)
      << out;
  EXPECT_NE(out.find("field 'robot'"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(d + "/j.csv"));
  // Local errors (no request sent) exit 2 too.
  EXPECT_EQ(RunClientCli({"ik", "--plan", d + "/missing.json"}, &out), 2) << out;
  EXPECT_NE(out.find("--plan"), std::string::npos) << out;
  EXPECT_EQ(RunClientCli({"ik", "--plan", PlanPath(), "--rate", "0"}, &out), 2) << out;
  EXPECT_NE(out.find("--rate: must be a finite number > 0"), std::string::npos) << out;
  EXPECT_EQ(RunClientCli({"ik", "--plan", PlanPath(), "--base-pose", "0,0,0.5,0,0,0"}, &out), 2) << out;
}

TEST_F(JointTrajectoryServiceTest, OversizedRequestsAreRefusedNamingTheField) {
  auto server = StartServer("jtbig");
  auto client = MakeClient();
  ASSERT_TRUE(client->WaitForServers(1, milliseconds(20000)));
  const std::string text = ReadFile(PlanPath());
  auto model = LoadRobot("spot_articulated");
  ASSERT_TRUE(model.ok());
  const size_t J = (*model)->num_joints();

  // Too many samples: 1 s at 10^5 Hz = 100001 samples x 14 joints x 4 > 4e6 values.
  {
    const auto start = Clock::now();
    const JointTrajectoryService::Response reply = Call(*client, MakeJointTrajectoryRequest(text, 1e5));
    EXPECT_EQ(reply.code(), kPlanBadRequest) << reply.message();
    EXPECT_EQ(reply.error_field(), "rate_hz");
    EXPECT_NE(reply.message().find(std::to_string(kMaxJointTrajectoryValues)), std::string::npos) << reply.message();
    EXPECT_TRUE(reply.q().empty());
    EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 5.0) << "refused before converting";
  }
  // Beyond the rate limit itself.
  EXPECT_EQ(Call(*client, MakeJointTrajectoryRequest(text, 2 * kMaxJointTrajectoryRateHz)).error_field(), "rate_hz");
  // plan_json beyond 16 MiB (still valid JSON: the size is checked first).
  {
    std::string padded = text;
    padded.append(kMaxPlanJsonBytes + 1 - padded.size(), ' ');
    const JointTrajectoryService::Response reply = Call(*client, MakeJointTrajectoryRequest(std::move(padded)));
    EXPECT_EQ(reply.code(), kPlanBadRequest) << reply.message();
    EXPECT_EQ(reply.error_field(), "plan_json");
    EXPECT_NE(reply.message().find("bytes, expected at most"), std::string::npos) << reply.message();
  }
  // Just within the limit: 1 s at 60 kHz = 60001 samples (3.4e6 values, 27 MB) arrive.
  {
    const double rate = 60000;
    ASSERT_LE((rate + 1) * J * 4, static_cast<double>(kMaxJointTrajectoryValues));
    const JointTrajectoryService::Response reply = Call(*client, MakeJointTrajectoryRequest(text, rate));
    EXPECT_TRUE(reply.code() == kPlanOk || reply.code() == kPlanInfeasible) << reply.message();  // converted
    EXPECT_EQ(reply.t().size(), 60001u);
    EXPECT_EQ(reply.qdd().size(), 60001u * J);
    EXPECT_DOUBLE_EQ(reply.t().back(), 1.0);
  }
  // vertebra-client: exit 2 naming the field.
  std::string out;
  EXPECT_EQ(RunClientCli({"ik", "--plan", PlanPath(), "--rate", "100000", "--out", Dir("big") + "/j.csv"}, &out), 2)
      << out;
  EXPECT_NE(out.find("field 'rate_hz'"), std::string::npos) << out;
  EXPECT_TRUE(server->running());
}

// vertebra-ik's single-query flags are accepted by vertebra-client ik and mean
// the same as --base/--euler/--feet.
TEST_F(JointTrajectoryServiceTest, SingleQueryAcceptsVertebraIkFlags) {
  auto server = StartServer("jtone");
  std::string a, b;
  ASSERT_EQ(RunClientCli({"ik", "--robot", "spot_articulated", "--base", "0.1,0,0.5", "--euler", "0,0.05,0.2",
                          "--torso", "0.1,-0.1"},
                         &a),
            0)
      << a;
  ASSERT_EQ(RunClientCli({"ik", "--robot", "spot_articulated", "--base-pose", "0.1,0,0.5,0,0.05,0.2", "--torso",
                          "0.1,-0.1"},
                         &b),
            0)
      << b;
  auto json_of = [](const std::string& s) { return nlohmann::json::parse(s.substr(s.find('{'))); };
  EXPECT_EQ(json_of(a)["q"], json_of(b)["q"]);
  // One foot moved with --foot, the others at the nominal stance.
  const auto q0 = json_of(b)["q"];
  const int rc = RunClientCli({"ik", "--robot", "spot_articulated", "--base-pose", "0.1,0,0.5,0,0.05,0.2", "--torso",
                               "0.1,-0.1", "--foot", "LF=0.55,0.2,0.02"},
                              &b);
  ASSERT_TRUE(rc == 0 || rc == 3) << b;  // 3: that foot is held at a joint limit
  const auto q1 = json_of(b)["q"];
  EXPECT_NE(q1["lf_haa"], q0["lf_haa"]);
  EXPECT_EQ(q1["rh_kfe"], q0["rh_kfe"]);
  std::string out;
  EXPECT_EQ(RunClientCli({"ik", "--base-pose", "0,0,0.5,0,0,0", "--foot", "XF=0.4,0.2,0"}, &out), 2) << out;
  EXPECT_NE(out.find("--foot: unknown foot 'XF'"), std::string::npos) << out;
  EXPECT_EQ(RunClientCli({"ik", "--base-pose", "0,0,0.5,0,0,0", "--foot", "LF=0.4,0.2"}, &out), 2) << out;
  EXPECT_NE(out.find("--foot LF: expected 3 numbers"), std::string::npos) << out;
  EXPECT_EQ(RunClientCli({"ik", "--base-pose", "0,0,0.5,0,0,0", "--base", "0,0,0.5"}, &out), 2) << out;
  EXPECT_EQ(RunClientCli({"ik", "--base-pose", "0,0,0.5"}, &out), 2) << out;
  EXPECT_TRUE(server->running());
}

}  // namespace
}  // namespace vertebra::service
