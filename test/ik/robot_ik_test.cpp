// Whole-robot IK on hand-built legs and on the robots in config/robots.
#include "vertebra/ik/robot_ik.h"

#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "model/robots.h"
#include "support/ik_branch.h"
#include "support/test_legs.h"
#include "vertebra/common/euler.h"
#include "vertebra/ik/differential_ik.h"
#include "vertebra/model/kinematics.h"

namespace vertebra {
namespace {

// Pose X_IS of every TRBD segment, from the full-tree forward kinematics.
std::vector<Eigen::Isometry3d> SegmentPosesInWorld(const RobotModel& model,
                                                   const KinematicsData& data) {
  std::vector<Eigen::Isometry3d> X_IS;
  for (int s = 0; s < model.trbd_tree().num_bodies(); ++s) {
    const int body = model.full_tree().FindBody(model.trbd_tree().body(s).name);
    EXPECT_GE(body, 0) << model.id() << " segment " << model.trbd_tree().body(s).name;
    X_IS.push_back(body >= 0 ? BodyPose(data, body) : Eigen::Isometry3d::Identity());
  }
  return X_IS;
}

// Random joint vector: torso joints within +-0.25 rad of nominal, legs within
// +-0.4 rad of nominal, everything inside the limits.
Eigen::VectorXd RandomJoints(const RobotModel& model, std::mt19937& rng) {
  Eigen::VectorXd q = model.nominal_joint_positions();
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < model.num_joints(); ++i) {
    const double span = i < model.num_torso_joints() ? 0.25 : 0.4;
    const JointLimits& l = model.joint(i).limits;
    q[i] = std::clamp(q[i] + span * u(rng), l.lower, l.upper);
  }
  return q;
}

LegVector LegJoints(const RobotModel& model, int foot, const Eigen::VectorXd& q) {
  const std::vector<int>& idx = model.leg(foot).joints;
  LegVector ql(static_cast<int>(idx.size()));
  for (int k = 0; k < ql.size(); ++k) ql[k] = q[idx[k]];
  return ql;
}

// The leg chain built by the loader reproduces the full-tree foot position
// and the leg columns of the full-tree foot Jacobian, on every shipped robot.
TEST(RobotIkTest, LegChainMatchesFullTreeOnShippedRobots) {
  std::mt19937 rng(41);
  for (const std::string& id : testing::AllRobots()) {
    const RobotModelPtr model = testing::Load(id);
    ASSERT_NE(model, nullptr) << id;
    KinematicsData data(*model);
    Eigen::MatrixXd J6(6, model->nv());
    double max_pos_err = 0.0, max_jac_err = 0.0;
    for (int k = 0; k < 100; ++k) {
      const Eigen::VectorXd q = RandomJoints(*model, rng);
      const Vec3 theta(0.1 * k / 100.0, -0.2, 0.3), r_IB(0.1, -0.3, 0.5);
      CalcForwardKinematics(*model, theta, r_IB, q, &data);
      const std::vector<Eigen::Isometry3d> X_IS = SegmentPosesInWorld(*model, data);
      for (int f = 0; f < kNumFeet; ++f) {
        const LegInfo& leg = model->leg(f);
        auto kin = LegKinematics::Create(leg.chain);
        ASSERT_TRUE(kin.ok()) << id;
        const LegVector ql = LegJoints(*model, f, q);
        Vec3 r_SF;
        LegJacobian J;
        kin->CalcFootJacobian(ql, &r_SF, &J);
        const Eigen::Isometry3d& X = X_IS[leg.segment];
        max_pos_err = std::max(max_pos_err, (X * r_SF - FootPosition(*model, data, f)).norm());
        CalcFootJacobian(*model, data, f, J6);
        for (int c = 0; c < ql.size(); ++c) {
          const Vec3 col_I = J6.block<3, 1>(3, 6 + leg.joints[c]);
          max_jac_err = std::max(max_jac_err, (X.linear() * J.col(c) - col_I).norm());
        }
      }
    }
    EXPECT_LT(max_pos_err, 1e-12) << id;
    EXPECT_LT(max_jac_err, 1e-12) << id;
  }
}

// Eq. 3-7 on every shipped robot: random base pose, torso and leg joints; the
// world feet from the full-tree FK; RobotIk recovers the leg joints.
TEST(RobotIkTest, RecoversLegJointsOnShippedRobots) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const std::string& id : testing::AllRobots()) {
    const RobotModelPtr model = testing::Load(id);
    ASSERT_NE(model, nullptr);
    auto ik = RobotIk::FromModel(*model);
    ASSERT_TRUE(ik.ok()) << id << ": " << ik.status().message();
    std::printf("[ measured ] %-17s legs:", id.c_str());
    for (int f = 0; f < kNumFeet; ++f) std::printf(" %s", LegIkMethodName(ik->leg(f).method()));
    KinematicsData data(*model);
    int checked = 0;
    double max_q_err = 0.0, max_p_err = 0.0;
    std::array<LegIkResult, kNumFeet> results;
    for (int k = 0; k < 2500; ++k) {
      const Eigen::VectorXd q = RandomJoints(*model, rng);
      bool on_branch = true;
      for (int f = 0; f < kNumFeet; ++f) {
        on_branch &= test::OnNominalBranch(ik->leg(f).kinematics(), LegJoints(*model, f, q),
                                           ik->leg(f).nominal());
      }
      if (!on_branch) continue;
      ++checked;
      const Vec3 theta(0.3 * u(rng), 0.3 * u(rng), M_PI * u(rng));
      const Vec3 r_IB(u(rng), u(rng), 0.5 + 0.1 * u(rng));
      CalcForwardKinematics(*model, theta, r_IB, q, &data);
      const std::vector<Eigen::Isometry3d> X_IS = SegmentPosesInWorld(*model, data);
      Eigen::Isometry3d X_IB = Eigen::Isometry3d::Identity();
      X_IB.linear() = RotationFromEulerZyx(theta);
      X_IB.translation() = r_IB;
      std::vector<Eigen::Isometry3d> X_BS;
      for (const auto& X : X_IS) X_BS.push_back(X_IB.inverse() * X);
      std::array<Vec3, kNumFeet> feet;
      for (int f = 0; f < kNumFeet; ++f) feet[f] = FootPosition(*model, data, f);
      Eigen::VectorXd q_ik = Eigen::VectorXd::Constant(model->num_joints(), 7.0);
      ASSERT_TRUE(ik->CalcLegJointPositions(r_IB, theta, X_BS, feet, &q_ik, &results).ok());
      for (int i = 0; i < model->num_torso_joints(); ++i) ASSERT_EQ(q_ik[i], 7.0);  // untouched
      for (int f = 0; f < kNumFeet; ++f) {
        ASSERT_TRUE(results[f].reached()) << id << " " << FootName(f);
        for (int j : model->leg(f).joints) max_q_err = std::max(max_q_err, std::abs(q_ik[j] - q[j]));
      }
      Eigen::VectorXd q_check = q;
      for (int f = 0; f < kNumFeet; ++f) {
        for (int j : model->leg(f).joints) q_check[j] = q_ik[j];
      }
      CalcForwardKinematics(*model, theta, r_IB, q_check, &data);
      for (int f = 0; f < kNumFeet; ++f) {
        max_p_err = std::max(max_p_err, (FootPosition(*model, data, f) - feet[f]).norm());
      }
    }
    std::printf("; %d configurations, max |q_ik - q| = %.1e rad, max foot error %.1e m\n", checked,
                max_q_err, max_p_err);
    EXPECT_GT(checked, 500) << id;
    EXPECT_LT(max_q_err, 1e-9) << id;
    EXPECT_LT(max_p_err, 1e-9) << id;
  }
}

// FK(IK(p)) == p for 10^4 random reachable targets per leg of every shipped
// robot (targets = FK of random joint angles inside the limits on the nominal side).
TEST(RobotIkTest, LegRoundTripOnShippedRobots) {
  std::mt19937 rng(43);
  for (const std::string& id : testing::AllRobots()) {
    const RobotModelPtr model = testing::Load(id);
    ASSERT_NE(model, nullptr);
    auto ik = RobotIk::FromModel(*model);
    ASSERT_TRUE(ik.ok());
    for (int f = 0; f < kNumFeet; ++f) {
      const LegIk& leg = ik->leg(f);
      const LegKinematics& kin = leg.kinematics();
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      int count = 0, tries = 0;
      double max_err = 0.0;
      LegVector q(leg.num_joints()), q_ik;
      while (count < 10000 && tries < 200000) {
        ++tries;
        for (int i = 0; i < q.size(); ++i) {
          const double lo = std::max(leg.lower()[i], leg.nominal()[i] - 1.0);
          const double hi = std::min(leg.upper()[i], leg.nominal()[i] + 1.0);
          q[i] = lo + (hi - lo) * 0.5 * (u(rng) + 1.0);
        }
        if (!test::OnNominalBranch(kin, q, leg.nominal())) continue;
        ++count;
        const Vec3 p = kin.CalcFootPosition(q);
        const LegIkResult res = leg.Solve(p, &q_ik);
        EXPECT_TRUE(res.reached()) << id << " " << FootName(f) << " q " << q.transpose();
        max_err = std::max(max_err, (kin.CalcFootPosition(q_ik) - p).norm());
      }
      EXPECT_EQ(count, 10000) << id << " " << FootName(f);
      EXPECT_LT(max_err, 1e-9) << id << " " << FootName(f);
      // A target 3 m below the hip: flagged, finite, inside the limits.
      const Vec3 far = kin.CalcFootPosition(leg.nominal()) + Vec3(0.0, 0.0, -3.0);
      const LegIkResult res = leg.Solve(far, &q_ik);
      EXPECT_TRUE(res.unreachable) << id << " " << FootName(f);
      EXPECT_TRUE(q_ik.allFinite());
      EXPECT_GT(res.distance, 2.0);
      EXPECT_NEAR(res.distance, (kin.CalcFootPosition(q_ik) - far).norm(), 1e-12);
      for (int i = 0; i < q_ik.size(); ++i) {
        EXPECT_GE(q_ik[i], leg.lower()[i]);
        EXPECT_LE(q_ik[i], leg.upper()[i]);
      }
    }
  }
}

}  // namespace
}  // namespace vertebra
