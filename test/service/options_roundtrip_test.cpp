// Every problem option survives the whole path a user's problem takes to a
// server: YAML file -> ProblemConfig -> plan request (problem_yaml) over real
// Fast DDS (UDP loopback) -> a vertebra-server process -> its ProblemConfig ->
// the `problem` echo in the plan.json it replies with. Each option is set to a
// value other than its default (test/support/every_option.h), so an option the
// wire dropped or reset would show as the default here.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "service/child_process.h"
#include "service/service_test_support.h"
#include "support/every_option.h"
#include "vertebra/service/plan_service.h"
#include "vertebra/service/vertebra_client.h"
#include "vertebra/job/plan_job.h"

namespace vertebra::service {
namespace {

using std::chrono::milliseconds;

TEST(OptionsRoundTrip, EveryOptionReachesTheServerAndItsPlanJsonUnchanged) {
  const int domain = vertebra::test::TestDomain(31);
  // The problem as a user writes it: a YAML file, read by the loader of vertebra-solve --config.
  ProblemConfig wanted;
  ASSERT_TRUE(vertebra::test::EveryOptionChanged(&wanted).ok());
  const std::string file = (std::filesystem::temp_directory_path() /
                            ("vertebra-options-" + std::to_string(::getpid()) + ".yaml")).string();
  std::ofstream(file) << ProblemConfigToYaml(wanted);
  ProblemConfig from_file;
  Status loaded = LoadProblemFile(file, &from_file);
  std::filesystem::remove(file);
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  const nlohmann::json expected = ProblemConfigToJson(wanted);
  ASSERT_EQ(ProblemConfigToJson(from_file), expected);
  for (const std::string& p : vertebra::test::OptionsAtDefault(from_file)) EXPECT_EQ(p, "gaits_file");

  // The request carries the robot and problem_yaml only.
  auto request = MakePlanRequest(from_file, 60.0, "every-option");
  ASSERT_TRUE(request.ok()) << request.status().message();
  EXPECT_EQ(request->robot(), "spot_rigid");
  std::string field;
  auto server_side = PlanRequestToConfig(*request, &field);
  ASSERT_TRUE(server_side.ok()) << field << ": " << server_side.status().message();
  EXPECT_EQ(ProblemConfigToJson(*server_side), expected);

  // A real server process and a real client over UDP loopback.
  std::vector<std::string> argv = vertebra::test::ServerArgs(domain, "opts");
  argv.insert(argv.end(), {"--workers", "1", "--lifetime-s", "120"});
  vertebra::test::ChildProcess server(argv);
  ASSERT_TRUE(server.started());
  auto client = vertebra::test::MakeTestClient(domain);
  ASSERT_TRUE(client);
  ASSERT_TRUE(client->WaitForServers(1, milliseconds(20000)));
  PlanCallOptions call;
  call.deadline_s = 60;
  call.timeout = milliseconds(90000);
  auto reply = client->Plan(from_file, call).get();
  ASSERT_TRUE(reply.ok()) << reply.status().message();
  ASSERT_TRUE(reply->has_plan) << PlanCodeName(reply->code) << ": " << reply->message;
  const nlohmann::json plan = nlohmann::json::parse(reply->plan_json);
  ASSERT_TRUE(plan.contains("problem"));
  EXPECT_EQ(plan["problem"], expected) << "sent:\n" << request->problem_yaml() << "\nechoed:\n"
                                       << plan["problem"].dump(2);
  // Spot checks of values a default would hide.
  EXPECT_EQ(plan["problem"]["robot"], "spot_rigid");
  EXPECT_EQ(plan["problem"]["bounds"]["max_stance_slope"], 0.55);
  EXPECT_EQ(plan["problem"]["costs"]["swing_smoothness"], 1.5e-2);
  EXPECT_EQ(plan["problem"]["solver"]["sparse_library"], "suite_sparse");
}

// A height map given by file travels inline (terrain.grid): the server's
// terrain has the same samples and the file's friction coefficient.
TEST(OptionsRoundTrip, HeightMapFileTravelsInline) {
  ProblemConfig c;
  Status s = LoadProblemFile(vertebra::test::ConfigDir() + "/problems/terrain_height_map.yaml", &c);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_FALSE(c.terrain_params.file.empty());
  auto request = MakePlanRequest(c);
  ASSERT_TRUE(request.ok()) << request.status().message();
  EXPECT_EQ(request->problem_yaml().find(c.terrain_params.file), std::string::npos);
  auto server_side = PlanRequestToConfig(*request);
  ASSERT_TRUE(server_side.ok()) << server_side.status().message();
  ASSERT_TRUE(server_side->terrain_params.grid);
  auto local = MakeTerrain(c.terrain, c.terrain_params);
  auto remote = MakeTerrain(server_side->terrain, server_side->terrain_params);
  ASSERT_TRUE(local.ok() && remote.ok());
  for (double x = -0.5; x < 3.0; x += 0.137)
    for (double y = -0.6; y < 0.6; y += 0.093) EXPECT_EQ((*local)->Height(x, y), (*remote)->Height(x, y)) << x << " " << y;
  EXPECT_EQ((*local)->friction_coefficient(), (*remote)->friction_coefficient());
  // Everything but the terrain's file/grid (and the file's mu, now a terrain
  // parameter) is the same problem.
  nlohmann::json a = ProblemConfigToJson(c), b = ProblemConfigToJson(*server_side);
  a["terrain"].erase("file");
  b["terrain"].erase("grid");
  if (!c.terrain_params.values.count("friction_coefficient")) b["terrain"].erase("friction_coefficient");
  EXPECT_EQ(a, b);
}

// The typed option fields are gone: a request is target, request_id, robot,
// problem_yaml and deadline_s, and an empty problem_yaml is the default problem.
TEST(OptionsRoundTrip, EmptyProblemYamlIsTheDefaultProblem) {
  PlanService::Request r;
  auto c = PlanRequestToConfig(r);
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ(ProblemConfigToJson(*c), ProblemConfigToJson(ProblemConfig{}));
  r.robot("spot_rigid");
  r.problem_yaml("{robot: a1}");
  std::string field;
  EXPECT_FALSE(PlanRequestToConfig(r, &field).ok());
  EXPECT_EQ(field, "robot");
}

}  // namespace
}  // namespace vertebra::service
