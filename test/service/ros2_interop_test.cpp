// ROS 2 interoperability: a client and a server written the way rmw_fastrtps_cpp
// writes them (service/rmw_style.h: Fast DDS plus the types generated from
// interfaces/vertebra_msgs, no Vertebra header) talk to real vertebra-server
// and vertebra-client processes over loopback.
//
// The Vertebra helpers below (MakePlanRequest, VertebraClient, models) only
// fill requests and compute reference answers; every call under test goes
// through rmw_style::Client / rmw_style::Server.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <regex>
#include <set>

#include <nlohmann/json.hpp>

#include "service/child_process.h"
#include "service/rmw_style.h"
#include "service/service_test_support.h"
#include "vertebra/model/kinematics.h"
#include "vertebra/model/robot_model.h"
#include "vertebra/service/vertebra_client.h"
#include "vertebra_msgs/srv/IkPubSubTypes.h"
#include "vertebra_msgs/srv/JointTrajectoryPubSubTypes.h"
#include "vertebra_msgs/srv/PlanPubSubTypes.h"

namespace {

using namespace vertebra;
using namespace vertebra::service;
using vertebra::test::ChildProcess;
using std::chrono::milliseconds;

using IkClient = rmw_style::Client<vertebra_msgs::srv::Ik_Request, vertebra_msgs::srv::Ik_RequestPubSubType,
                                   vertebra_msgs::srv::Ik_Response, vertebra_msgs::srv::Ik_ResponsePubSubType>;
using PlanClient = rmw_style::Client<vertebra_msgs::srv::Plan_Request, vertebra_msgs::srv::Plan_RequestPubSubType,
                                     vertebra_msgs::srv::Plan_Response, vertebra_msgs::srv::Plan_ResponsePubSubType>;
using JtClient = rmw_style::Client<vertebra_msgs::srv::JointTrajectory_Request,
                                   vertebra_msgs::srv::JointTrajectory_RequestPubSubType,
                                   vertebra_msgs::srv::JointTrajectory_Response,
                                   vertebra_msgs::srv::JointTrajectory_ResponsePubSubType>;
using IkServer = rmw_style::Server<vertebra_msgs::srv::Ik_Request, vertebra_msgs::srv::Ik_RequestPubSubType,
                                   vertebra_msgs::srv::Ik_Response, vertebra_msgs::srv::Ik_ResponsePubSubType>;

constexpr const char* kProfile = vertebra::test::kUdpProfile;

// spot_articulated's nominal stance with the base at (0, 0, 0.5) m: feet from FK.
vertebra_msgs::srv::Ik_Request NominalIk() {
  vertebra_msgs::srv::Ik_Request request;
  request.robot("spot_articulated");
  auto model = LoadRobot("spot_articulated");
  EXPECT_TRUE(model.ok());
  if (!model.ok()) return request;
  KinematicsData data(**model);
  CalcForwardKinematics(**model, Vec3::Zero(), Vec3(0, 0, 0.5), (*model)->nominal_joint_positions(), &data);
  request.base_position().z(0.5);
  for (int f = 0; f < kNumFeet; ++f) {
    const Vec3 p = FootPosition(**model, data, f);
    vertebra_msgs::msg::Vec3 v;
    v.x(p.x()), v.y(p.y()), v.z(p.z());
    request.feet().push_back(v);
  }
  return request;
}

int CountMatches(const std::string& text, const std::string& pattern) {
  const std::regex re(pattern);
  return static_cast<int>(std::distance(std::sregex_iterator(text.begin(), text.end(), re), std::sregex_iterator()));
}

class Ros2InteropTest : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = vertebra::test::TestDomain(11);
    dir_ = std::filesystem::temp_directory_path() / ("vertebra-ros2-test-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // vertebra-server `name`, its stdout and stderr into LogPath(name).
  std::unique_ptr<ChildProcess> StartServer(const std::string& name) {
    std::string cmd = "exec";
    for (const auto& a : vertebra::test::ServerArgs(domain_, name, kProfile)) cmd += " '" + a + "'";
    cmd += " --workers 1 --lifetime-s 120 > '" + LogPath(name) + "' 2>&1";
    auto child = std::make_unique<ChildProcess>(std::vector<std::string>{"/bin/sh", "-c", cmd});
    EXPECT_TRUE(child->started());
    return child;
  }
  std::string LogPath(const std::string& name) const { return (dir_ / (name + ".log")).string(); }

  int domain_ = 0;
  std::filesystem::path dir_;
};

TEST_F(Ros2InteropTest, RmwStyleClientGetsPlanIkAndWholePlanIk) {
  auto server = StartServer("ros");
  rmw_style::Participant participant(domain_, vertebra::test::ProfilesFile(), kProfile);
  ASSERT_TRUE(participant.ok());
  IkClient ik(participant, "vertebra/ik");
  PlanClient plan(participant, "vertebra/plan");
  JtClient jt(participant, "vertebra/joint_trajectory");
  ASSERT_TRUE(ik.ok() && plan.ok() && jt.ok());
  ASSERT_TRUE(ik.WaitForService(milliseconds(20000)));
  ASSERT_TRUE(plan.WaitForService(milliseconds(20000)));
  ASSERT_TRUE(jt.WaitForService(milliseconds(20000)));

  // IK: the nominal stance comes back as the nominal joint vector.
  const auto ik_request = NominalIk();
  auto ik_reply = ik.Call(ik_request, milliseconds(10000));
  ASSERT_TRUE(ik_reply.has_value()) << "no IK reply";
  EXPECT_EQ(ik_reply->code(), 0) << ik_reply->message();
  EXPECT_EQ(ik_reply->info().status(), 0) << ik_reply->info().error();
  EXPECT_EQ(ik_reply->info().server_name(), "ros");
  auto model = LoadRobot("spot_articulated");
  ASSERT_TRUE(model.ok());
  const Eigen::VectorXd q0 = (*model)->nominal_joint_positions();
  ASSERT_EQ(ik_reply->q().size(), static_cast<size_t>(q0.size()));
  for (int i = 0; i < q0.size(); ++i) EXPECT_NEAR(ik_reply->q()[i], q0[i], 1e-6) << ik_reply->joint_names()[i];
  ASSERT_EQ(ik_reply->feet().size(), 4u);
  for (const auto& f : ik_reply->feet()) EXPECT_LT(f.distance(), 1e-6);

  // A malformed request is answered with code 2 naming the field.
  auto bad = ik_request;
  bad.feet().pop_back();
  auto bad_reply = ik.Call(bad, milliseconds(10000));
  ASSERT_TRUE(bad_reply.has_value());
  EXPECT_EQ(bad_reply->code(), 2);
  EXPECT_EQ(bad_reply->error_field(), "feet");

  // Plan: the same plan, byte for byte, as the Vertebra client gets.
  auto request = MakePlanRequest(vertebra::test::SmallTrot(), 60.0, "ros-plan-1");
  ASSERT_TRUE(request.ok()) << request.status().message();
  auto plan_reply = plan.Call(*request, milliseconds(60000));
  ASSERT_TRUE(plan_reply.has_value()) << "no plan reply";
  EXPECT_EQ(plan_reply->code(), 0) << plan_reply->message();
  EXPECT_EQ(plan_reply->request_id(), "ros-plan-1");
  ASSERT_TRUE(plan_reply->has_plan());
  auto reference_client = vertebra::test::MakeTestClient(domain_, kProfile);
  ASSERT_TRUE(reference_client);
  PlanCallOptions call;
  call.deadline_s = 60.0;
  auto reference = reference_client->Plan(vertebra::test::SmallTrot(), call).get();
  ASSERT_TRUE(reference.ok()) << reference.status().message();
  EXPECT_EQ(plan_reply->plan_json(), reference->plan_json);
  EXPECT_EQ(plan_reply->trajectory_csv(), reference->trajectory_csv);

  // Whole-plan IK of that plan: every sample, every joint.
  vertebra_msgs::srv::JointTrajectory_Request jt_request;
  jt_request.plan_json(plan_reply->plan_json());
  jt_request.rate_hz(200.0);
  auto jt_reply = jt.Call(jt_request, milliseconds(60000));
  ASSERT_TRUE(jt_reply.has_value()) << "no joint-trajectory reply";
  EXPECT_TRUE(jt_reply->code() == 0 || jt_reply->code() == 3) << jt_reply->message();
  const size_t n = jt_reply->t().size(), j = jt_reply->joint_names().size();
  EXPECT_EQ(n, 201u);  // 1 s at 200 Hz, both ends
  EXPECT_EQ(j, static_cast<size_t>(q0.size()));
  EXPECT_EQ(jt_reply->q().size(), n * j);
  EXPECT_EQ(jt_reply->contact().size(), n * 4);
  auto reference_jt = reference_client->JointTrajectory(jt_request).get();
  ASSERT_TRUE(reference_jt.ok());
  EXPECT_EQ(jt_reply->q(), reference_jt->q());
}

// A server written the rmw_fastrtps way (no ServerStatus announcements)
// answers `vertebra-client ik`: the client falls back to an untargeted request.
TEST_F(Ros2InteropTest, RmwStyleServerAnswersVertebraClient) {
  rmw_style::Participant participant(domain_, vertebra::test::ProfilesFile(), kProfile);
  ASSERT_TRUE(participant.ok());
  IkServer server(participant, "vertebra/ik", [](const vertebra_msgs::srv::Ik_Request& rq) {
    vertebra_msgs::srv::Ik_Response rs;
    rs.info().server_name("rmw-style");
    rs.code(0);
    rs.message("answered by the rmw-style test server for robot " + rq.robot());
    rs.joint_names({"a", "b"});
    rs.q({rq.base_position().z(), 2.0 * rq.base_position().z()});
    rs.feet().resize(4);
    return rs;
  });
  ASSERT_TRUE(server.ok());
  std::vector<std::string> argv = vertebra::test::ClientArgs(domain_, kProfile);
  argv.insert(argv.end(), {"--discovery-timeout", "20", "ik", "--base", "0,0,0.25"});
  std::string out;
  const int code = vertebra::test::RunCommand(argv, &out);
  EXPECT_EQ(code, 0) << out;
  const auto brace = out.find('{');
  ASSERT_NE(brace, std::string::npos) << out;
  const auto j = nlohmann::json::parse(out.substr(brace), nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << out;
  EXPECT_EQ(j["server"], "rmw-style");
  EXPECT_DOUBLE_EQ(j["q"]["a"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(j["q"]["b"].get<double>(), 0.5);
  EXPECT_EQ(server.handled(), 1u);
}

// Two servers, untargeted requests from the rmw-style client: each answered
// exactly once and solved once (server logs); targeted ones go where sent.
TEST_F(Ros2InteropTest, TwoServersUntargetedRequestsAnsweredAndSolvedOnce) {
  auto a = StartServer("sa");
  auto b = StartServer("sb");
  rmw_style::Participant participant(domain_, vertebra::test::ProfilesFile(), kProfile);
  ASSERT_TRUE(participant.ok());
  IkClient ik(participant, "vertebra/ik");
  PlanClient plan(participant, "vertebra/plan");
  // Both servers must be up before the requests count (wait_for_service
  // returns on the first): the Vertebra client sees their announcements.
  auto watcher = vertebra::test::MakeTestClient(domain_, kProfile);
  ASSERT_TRUE(watcher && watcher->WaitForServers(2, milliseconds(30000)));
  ASSERT_TRUE(ik.WaitForService(milliseconds(20000)) && plan.WaitForService(milliseconds(20000)));

  constexpr int kIk = 40, kPlans = 4, kTargeted = 10;
  const auto ik_request = NominalIk();
  std::map<int64_t, int> replies;  // sequence number -> replies
  std::map<std::string, int> by_server;
  // At most kWindow requests in flight: the rmw endpoints keep the last 10
  // samples only, so a larger burst could overwrite unacknowledged requests or
  // untaken replies on the ROS 2 side whatever the servers do.
  constexpr int kWindow = 5;
  int sent = 0;
  for (int got = 0; got < kIk;) {
    while (sent < kIk && sent - got < kWindow) {
      const int64_t seq = ik.Send(ik_request);
      ASSERT_NE(seq, 0);
      replies[seq] = 0;
      ++sent;
    }
    auto r = ik.Receive(milliseconds(10000));
    ASSERT_TRUE(r.has_value()) << "only " << got << " of " << kIk << " IK replies";
    ASSERT_TRUE(replies.count(r->first));
    ++replies[r->first];
    ++by_server[r->second.info().server_name()];
    EXPECT_EQ(r->second.code(), 0);
    ++got;
  }
  std::map<int64_t, int> plan_replies;
  for (int i = 0; i < kPlans; ++i) {
    auto request = MakePlanRequest(vertebra::test::SmallTrot(), 60.0, "two-" + std::to_string(i));
    ASSERT_TRUE(request.ok());
    plan_replies[plan.Send(*request)] = 0;
  }
  std::map<std::string, int> plans_by_server;
  for (int got = 0; got < kPlans; ++got) {
    auto r = plan.Receive(milliseconds(120000));
    ASSERT_TRUE(r.has_value()) << "only " << got << " of " << kPlans << " plan replies";
    ASSERT_TRUE(plan_replies.count(r->first));
    ++plan_replies[r->first];
    EXPECT_EQ(r->second.code(), 0) << r->second.message();
    ++plans_by_server[r->second.info().server_name()];
  }
  // Targeted: all to "sb".
  auto targeted = ik_request;
  targeted.target("sb");
  for (int i = 0; i < kTargeted; ++i) {
    auto r = ik.Call(targeted, milliseconds(10000));
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->info().server_name(), "sb");
  }
  // No duplicate arrives late.
  EXPECT_FALSE(ik.Receive(milliseconds(500)).has_value());
  EXPECT_FALSE(plan.Receive(milliseconds(200)).has_value());
  for (const auto& [seq, n] : replies) EXPECT_EQ(n, 1) << "IK request " << seq;
  for (const auto& [seq, n] : plan_replies) EXPECT_EQ(n, 1) << "plan request " << seq;
  EXPECT_EQ(by_server["sa"] + by_server["sb"], kIk);

  EXPECT_EQ(a->Stop(SIGTERM, milliseconds(10000)), 0);
  EXPECT_EQ(b->Stop(SIGTERM, milliseconds(10000)), 0);
  const std::string log_a = vertebra::test::ReadFile(LogPath("sa")), log_b = vertebra::test::ReadFile(LogPath("sb"));
  const int ik_a = CountMatches(log_a, "kind=ik status=0"), ik_b = CountMatches(log_b, "kind=ik status=0");
  const int plans_a = CountMatches(log_a, "kind=plan status=0"), plans_b = CountMatches(log_b, "kind=plan status=0");
  std::cout << "untargeted IK by server: sa " << by_server["sa"] << ", sb " << by_server["sb"]
            << "; IK solves in logs: sa " << ik_a << ", sb " << ik_b << "; plan solves: sa " << plans_a << ", sb "
            << plans_b << "\n";
  // The watcher's discovery sends no IK; every IK line is one of ours.
  EXPECT_EQ(ik_a + ik_b, kIk + kTargeted) << log_a << log_b;
  EXPECT_EQ(ik_a, by_server["sa"]);
  EXPECT_EQ(ik_b, by_server["sb"] + kTargeted);
  EXPECT_EQ(plans_a + plans_b, kPlans) << log_a << log_b;
  EXPECT_EQ(plans_a, plans_by_server["sa"]);
  EXPECT_GE(by_server["sa"], 1) << "the election never picked sa";
  EXPECT_GE(by_server["sb"], 1) << "the election never picked sb";
}

}  // namespace
