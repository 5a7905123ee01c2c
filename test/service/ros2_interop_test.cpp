// ROS 2 interoperability: a client and a server written the way rmw_fastrtps_cpp
// writes them (service/rmw_style.h: Fast DDS plus the types generated from
// idl/vertebra_msgs, no Vertebra header) talk to real vertebra-server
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
#include <thread>

#include <nlohmann/json.hpp>

#include "service/child_process.h"
#include "service/rmw_style.h"
#include "service/service_test_support.h"
#include "vertebra/model/kinematics.h"
#include "vertebra/model/robot_model.h"
#include "vertebra/service/vertebra_client.h"
#include "action_msgs/msg/GoalStatusArrayPubSubTypes.h"
#include "action_msgs/srv/CancelGoalPubSubTypes.h"
#include "vertebra_msgs/action/PlanPubSubTypes.h"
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

using SendGoalClient =
    rmw_style::Client<vertebra_msgs::action::Plan_SendGoal_Request, vertebra_msgs::action::Plan_SendGoal_RequestPubSubType,
                      vertebra_msgs::action::Plan_SendGoal_Response,
                      vertebra_msgs::action::Plan_SendGoal_ResponsePubSubType>;
using GetResultClient = rmw_style::Client<
    vertebra_msgs::action::Plan_GetResult_Request, vertebra_msgs::action::Plan_GetResult_RequestPubSubType,
    vertebra_msgs::action::Plan_GetResult_Response, vertebra_msgs::action::Plan_GetResult_ResponsePubSubType>;
using CancelGoalClient =
    rmw_style::Client<action_msgs::srv::CancelGoal_Request, action_msgs::srv::CancelGoal_RequestPubSubType,
                      action_msgs::srv::CancelGoal_Response, action_msgs::srv::CancelGoal_ResponsePubSubType>;

constexpr const char* kProfile = vertebra::test::kUdpProfile;

// An action goal with the fields of a plan request (Plan.action's goal mirrors Plan.srv's request).
vertebra_msgs::action::Plan_Goal GoalFrom(const vertebra_msgs::srv::Plan_Request& r) {
  vertebra_msgs::action::Plan_Goal g;
  g.target(r.target());
  g.robot(r.robot());
  g.problem_yaml(r.problem_yaml());
  g.deadline_s(r.deadline_s());
  return g;
}

// A reader of one topic, the way rclcpp subscribes (reliable; `transient_local` for a status topic).
template <typename T, typename PubSub>
class TopicReader {
 public:
  TopicReader(rmw_style::Participant& p, const std::string& topic, bool transient_local) : p_(p) {
    auto* t = p.Topic(topic, eprosima::fastdds::dds::TypeSupport(new PubSub()));
    eprosima::fastdds::dds::DataReaderQos qos = rmw_style::ServiceReaderQos();
    qos.history().depth = transient_local ? 1 : 1000;
    if (transient_local) qos.durability().kind = eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS;
    reader_ = p.subscriber()->create_datareader(t, qos);
  }
  ~TopicReader() { p_.subscriber()->delete_datareader(reader_); }
  // Every sample that arrived since the last call.
  std::vector<T> Take() {
    std::vector<T> out;
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) out.push_back(sample);
    }
    return out;
  }

 private:
  rmw_style::Participant& p_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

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
  EXPECT_FALSE(plan_reply->dense_csv().empty());
  EXPECT_EQ(plan_reply->dense_csv(), reference->dense_csv);

  // The same problem as problem-file YAML text: the same plan.
  vertebra_msgs::srv::Plan_Request yaml_request;
  yaml_request.request_id("ros-plan-yaml");
  yaml_request.deadline_s(60.0);
  yaml_request.problem_yaml("{gait: trot, distance: 0.3, duration: 1.0, solver: {max_time: 20, threads: 1}}");
  auto yaml_reply = plan.Call(yaml_request, milliseconds(60000));
  ASSERT_TRUE(yaml_reply.has_value());
  EXPECT_EQ(yaml_reply->code(), 0) << yaml_reply->message();
  EXPECT_EQ(yaml_reply->plan_json(), plan_reply->plan_json());
  yaml_request.problem_yaml("{gait: trot, solver: {tolerance: -1}}");
  auto yaml_bad = plan.Call(yaml_request, milliseconds(60000));
  ASSERT_TRUE(yaml_bad.has_value());
  EXPECT_EQ(yaml_bad->code(), 2);
  EXPECT_EQ(yaml_bad->error_field(), "problem_yaml.solver.tolerance") << yaml_bad->message();
  yaml_request.problem_yaml("{gait: trot, gaits_file: /etc/passwd}");
  yaml_bad = plan.Call(yaml_request, milliseconds(60000));
  ASSERT_TRUE(yaml_bad.has_value());
  EXPECT_EQ(yaml_bad->code(), 2);
  EXPECT_EQ(yaml_bad->error_field(), "problem_yaml.gaits_file") << yaml_bad->message();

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

// The planning action, as rclcpp_action's client drives it: send_goal, then
// get_result; feedback on the feedback topic; cancel_goal mid-solve.
TEST_F(Ros2InteropTest, PlanActionFeedbackResultAndCancel) {
  auto server = StartServer("act");
  rmw_style::Participant participant(domain_, vertebra::test::ProfilesFile(), kProfile);
  ASSERT_TRUE(participant.ok());
  SendGoalClient send_goal(participant, "vertebra/plan/_action/send_goal");
  GetResultClient get_result(participant, "vertebra/plan/_action/get_result");
  CancelGoalClient cancel_goal(participant, "vertebra/plan/_action/cancel_goal");
  PlanClient plan(participant, "vertebra/plan");
  TopicReader<vertebra_msgs::action::Plan_FeedbackMessage, vertebra_msgs::action::Plan_FeedbackMessagePubSubType>
      feedback(participant, "rt/vertebra/plan/_action/feedback", false);
  TopicReader<action_msgs::msg::GoalStatusArray, action_msgs::msg::GoalStatusArrayPubSubType> status(
      participant, "rt/vertebra/plan/_action/status", true);
  ASSERT_TRUE(send_goal.WaitForService(milliseconds(20000)) && get_result.WaitForService(milliseconds(20000)) &&
              cancel_goal.WaitForService(milliseconds(20000)) && plan.WaitForService(milliseconds(20000)));
  std::this_thread::sleep_for(milliseconds(300));  // the feedback and status readers match too

  // 1. A goal that succeeds: accepted, one feedback per outer iteration, and
  //    the plan service's files byte for byte.
  auto request = MakePlanRequest(vertebra::test::SmallTrot(), 60.0, "");
  ASSERT_TRUE(request.ok());
  vertebra_msgs::action::Plan_SendGoal_Request goal;
  goal.goal_id().uuid({1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16});
  goal.goal(GoalFrom(*request));
  auto accepted = send_goal.Call(goal, milliseconds(10000));
  ASSERT_TRUE(accepted.has_value());
  EXPECT_TRUE(accepted->accepted());
  EXPECT_GT(accepted->stamp().sec(), 0);
  vertebra_msgs::action::Plan_GetResult_Request result_request;
  result_request.goal_id(goal.goal_id());
  auto result = get_result.Call(result_request, milliseconds(60000));
  ASSERT_TRUE(result.has_value()) << "no result";
  EXPECT_EQ(result->status(), 4) << result->result().message();  // STATUS_SUCCEEDED
  EXPECT_EQ(result->result().code(), 0);
  ASSERT_TRUE(result->result().has_plan());
  std::this_thread::sleep_for(milliseconds(200));
  int feedback_of_goal = 0;
  std::set<uint32_t> outer_seen;
  for (const auto& f : feedback.Take()) {
    if (f.goal_id().uuid() != goal.goal_id().uuid()) continue;
    ++feedback_of_goal;
    outer_seen.insert(f.feedback().outer_iteration());
  }
  EXPECT_GE(feedback_of_goal, static_cast<int>(result->result().outer_iterations()));
  EXPECT_GE(outer_seen.size(), static_cast<size_t>(result->result().outer_iterations()))
      << "feedback at least once per outer iteration";
  auto service_reply = plan.Call(*request, milliseconds(60000));
  ASSERT_TRUE(service_reply.has_value());
  EXPECT_EQ(result->result().plan_json(), service_reply->plan_json());
  EXPECT_EQ(result->result().trajectory_csv(), service_reply->trajectory_csv());
  EXPECT_EQ(result->result().dense_csv(), service_reply->dense_csv());
  EXPECT_EQ(result->result().report_json().empty(), service_reply->report_json().empty());

  // 2. Cancel mid-solve: CANCELED, with the best iterate.
  ProblemConfig long_problem;
  long_problem.gait = "gallop";
  long_problem.distance = 8.0;
  long_problem.duration = 8.0;
  long_problem.tolerance = 1e-9;
  long_problem.max_outer_iterations = 200;
  long_problem.max_time = 120;
  long_problem.threads = 1;
  auto long_request = MakePlanRequest(long_problem, 60.0, "");
  ASSERT_TRUE(long_request.ok());
  vertebra_msgs::action::Plan_SendGoal_Request long_goal;
  long_goal.goal_id().uuid({9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 1});
  long_goal.goal(GoalFrom(*long_request));
  auto long_accepted = send_goal.Call(long_goal, milliseconds(10000));
  ASSERT_TRUE(long_accepted.has_value() && long_accepted->accepted());
  result_request.goal_id(long_goal.goal_id());
  const int64_t result_seq = get_result.Send(result_request);  // as rclcpp_action: asked for at once
  ASSERT_NE(result_seq, 0);
  bool running = false;
  const auto t0 = std::chrono::steady_clock::now();
  while (!running && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30)) {
    for (const auto& f : feedback.Take()) running = running || f.goal_id().uuid() == long_goal.goal_id().uuid();
    std::this_thread::sleep_for(milliseconds(20));
  }
  ASSERT_TRUE(running) << "no feedback from the long goal";
  action_msgs::srv::CancelGoal_Request cancel;
  cancel.goal_info().goal_id(long_goal.goal_id());
  auto cancel_reply = cancel_goal.Call(cancel, milliseconds(10000));
  ASSERT_TRUE(cancel_reply.has_value());
  EXPECT_EQ(cancel_reply->return_code(), 0);  // ERROR_NONE
  ASSERT_EQ(cancel_reply->goals_canceling().size(), 1u);
  EXPECT_EQ(cancel_reply->goals_canceling()[0].goal_id().uuid(), long_goal.goal_id().uuid());
  auto cancelled = get_result.Receive(milliseconds(20000));
  ASSERT_TRUE(cancelled.has_value()) << "no result after the cancel";
  EXPECT_EQ(cancelled->first, result_seq);
  EXPECT_EQ(cancelled->second.status(), 5);  // STATUS_CANCELED
  EXPECT_EQ(cancelled->second.result().code(), 6) << cancelled->second.result().message();
  EXPECT_TRUE(cancelled->second.result().has_plan()) << "the best iterate";
  EXPECT_FALSE(cancelled->second.result().plan_json().empty());
  // The status topic's latest array says so too.
  std::this_thread::sleep_for(milliseconds(200));
  auto arrays = status.Take();
  ASSERT_FALSE(arrays.empty());
  std::map<std::array<uint8_t, 16>, int8_t> last;
  for (const auto& st : arrays.back().status_list()) last[st.goal_info().goal_id().uuid()] = st.status();
  EXPECT_EQ(last[goal.goal_id().uuid()], 4);
  EXPECT_EQ(last[long_goal.goal_id().uuid()], 5);
  // Cancelling a finished goal: ERROR_GOAL_TERMINATED.
  auto again = cancel_goal.Call(cancel, milliseconds(10000));
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->return_code(), 3);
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
