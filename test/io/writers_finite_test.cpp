// Issue 15 item 3: every writer refuses a state with a NaN planted in it and
// names what is not finite; nothing (not even a partial file) is written.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>

#include "model/robots.h"
#include "vertebra/common/finite_json.h"
#include "vertebra/io/plan_io.h"
#include "vertebra/job/plan_job.h"
#include "vertebra/io/trajectory_csv.h"

namespace vertebra {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string TempPath(const std::string& name) { return ::testing::TempDir() + "writers_finite_" + name; }
bool FileExists(const std::string& path) { return std::ifstream(path).good(); }

std::unique_ptr<Trajectory> SmallTrajectory(int num_torso_joints) {
  TrajectoryLayout layout;
  layout.duration = 1.0;
  layout.base_node_dt = 0.1;
  layout.num_torso_joints = num_torso_joints;
  layout.swing_pieces = 2;
  layout.stance_force_pieces = 3;
  std::array<ContactPhases, kNumFeet> phases;
  for (int i = 0; i < kNumFeet; ++i) phases[i] = {true, {0.4, 0.2, 0.4}};
  auto t = Trajectory::Create(layout, phases);
  EXPECT_TRUE(t.ok()) << t.status().message();
  std::unique_ptr<Trajectory> traj = std::move(t).value();
  for (int k = 0; k < traj->base_position().num_nodes(); ++k) traj->base_position().node_block(k)[2] = 0.5;
  return traj;
}

const nlohmann::json kProblem = {{"robot", "spot_articulated"}, {"gait", "trot"}, {"duration", 1.0}};

TEST(FiniteWriters, UnplantedStateIsWritten) {
  RobotModelPtr model = testing::Load("spot_articulated");
  ASSERT_TRUE(model);
  auto traj = SmallTrajectory(model->num_torso_joints());
  std::vector<std::string> names;
  for (int j = 0; j < model->num_torso_joints(); ++j) names.push_back(model->joint(j).name);
  EXPECT_TRUE(TrajectoryCsvText(*traj, names, 100.0).ok());
  EXPECT_TRUE(PlanJsonText(*traj, *model, false, kProblem, "success").ok());
}

TEST(FiniteWriters, TrajectoryCsvRefusesANaNNode) {
  RobotModelPtr model = testing::Load("spot_articulated");
  ASSERT_TRUE(model);
  std::vector<std::string> names;
  for (int j = 0; j < model->num_torso_joints(); ++j) names.push_back(model->joint(j).name);
  auto traj = SmallTrajectory(model->num_torso_joints());
  traj->base_position().node_block(4)[1] = kNaN;
  const Result<std::string> text = TrajectoryCsvText(*traj, names, 100.0);
  ASSERT_FALSE(text.ok());
  EXPECT_NE(text.status().message().find("trajectory.csv: refusing to write: base position"), std::string::npos)
      << text.status().message();
  const std::string path = TempPath("trajectory.csv");
  std::remove(path.c_str());
  EXPECT_FALSE(WriteTrajectoryCsv(path, *traj, names, 100.0).ok());
  EXPECT_FALSE(FileExists(path));

  auto force = SmallTrajectory(model->num_torso_joints());
  force->force(kLH).block(1)[0] = std::numeric_limits<double>::infinity();
  const Result<std::string> t2 = TrajectoryCsvText(*force, names, 100.0);
  ASSERT_FALSE(t2.ok());
  EXPECT_NE(t2.status().message().find("foot LH"), std::string::npos) << t2.status().message();
}

TEST(FiniteWriters, PlanJsonRefusesANaNNodeAndANaNProblemField) {
  RobotModelPtr model = testing::Load("spot_articulated");
  ASSERT_TRUE(model);
  auto traj = SmallTrajectory(model->num_torso_joints());
  traj->base_euler().node_block(2)[0] = kNaN;
  const std::string path = TempPath("plan.json");
  std::remove(path.c_str());
  Status s = WritePlanJson(path, *traj, *model, false, kProblem, "success");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("base_euler.nodes[2][0]"), std::string::npos) << s.message();
  EXPECT_FALSE(FileExists(path));

  // The copied problem is checked too (nlohmann::json would write null).
  auto ok = SmallTrajectory(model->num_torso_joints());
  nlohmann::json problem = kProblem;
  problem["discretization"] = {{"rom_dt", kNaN}};
  s = WritePlanJson(path, *ok, *model, false, problem, "success");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("field 'problem.discretization.rom_dt' = nan"), std::string::npos) << s.message();
  EXPECT_FALSE(FileExists(path));
}

TEST(FiniteWriters, ReportJsonRefusesANaN) {
  PlanJobResult job;
  job.report = {{"schema_version", 1}, {"dense_check", {{"samples", 3}, {"friction_excess_max", kNaN}}}};
  const std::string dir = TempPath("report_dir");
  std::remove((dir + "/report.json").c_str());
  Status s = WritePlanOutputs(job, dir);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("report.json: refusing to write field 'dense_check.friction_excess_max' = nan"),
            std::string::npos)
      << s.message();
  EXPECT_FALSE(FileExists(dir + "/report.json"));
  const Result<PlanOutputs> out = SerializePlanOutputs(job);
  ASSERT_FALSE(out.ok());
  EXPECT_NE(out.status().message().find("dense_check.friction_excess_max"), std::string::npos);
}

TEST(FiniteWriters, CheckFiniteJsonNamesThePath) {
  EXPECT_TRUE(CheckFiniteJson({{"a", 1.0}, {"b", {1, 2, 3}}}, "x").ok());
  const Status s = CheckFiniteJson({{"a", {{"b", {0.0, -std::numeric_limits<double>::infinity()}}}}}, "out.json");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "out.json: refusing to write field 'a.b[1]' = -inf (not a finite number)");
}

}  // namespace
}  // namespace vertebra
