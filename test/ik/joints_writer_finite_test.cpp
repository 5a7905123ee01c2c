// Issue 15 item 3: joints.csv is never written with a NaN or Inf in it; the
// error names the column and the time.
#include <cstdio>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>

#include "vertebra/ik/plan_to_joints.h"

namespace vertebra {
namespace {

JointTrajectory TwoJoints() {
  JointTrajectory jt;
  jt.joint_names = {"spine", "lf_knee"};
  jt.leg_joint_feet = {-1, 0};
  jt.t = {0.0, 0.1, 0.2};
  jt.q = Eigen::MatrixXd::Zero(2, 3);
  jt.qd = Eigen::MatrixXd::Zero(2, 3);
  jt.qdd = Eigen::MatrixXd::Zero(2, 3);
  jt.tau = Eigen::MatrixXd::Zero(2, 3);
  jt.contact.assign(3, {true, true, true, true});
  return jt;
}

TEST(JointsCsvWriter, RefusesANaNAndWritesNothing) {
  const std::string path = ::testing::TempDir() + "joints_writer_finite.csv";
  std::remove(path.c_str());
  JointTrajectory ok = TwoJoints();
  ASSERT_TRUE(WriteJointsCsv(path, ok).ok());
  std::remove(path.c_str());

  JointTrajectory bad = TwoJoints();
  bad.qd(1, 2) = std::numeric_limits<double>::quiet_NaN();
  Status s = WriteJointsCsv(path, bad);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("refusing to write column 'd_lf_knee' at t = 0.2 s: nan"), std::string::npos)
      << s.message();
  EXPECT_FALSE(std::ifstream(path).good());

  JointTrajectory torque = TwoJoints();
  torque.tau(1, 0) = std::numeric_limits<double>::infinity();
  s = WriteJointsCsv(path, torque);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("'tau_lf_knee'"), std::string::npos) << s.message();
  // Torso joints have a (full-body) torque column too.
  JointTrajectory torso = TwoJoints();
  torso.tau(0, 0) = std::numeric_limits<double>::quiet_NaN();
  s = WriteJointsCsv(path, torso);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("'tau_spine'"), std::string::npos) << s.message();
  EXPECT_FALSE(std::ifstream(path).good());
  std::remove(path.c_str());
}

}  // namespace
}  // namespace vertebra
