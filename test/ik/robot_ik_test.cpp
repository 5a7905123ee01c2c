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
      // The same answer from the segments' world poses, with the joint frames
      // at the answer equal to forward kinematics of it.
      {
        std::vector<SegmentMotion> seg(X_IS.size());
        for (size_t s = 0; s < X_IS.size(); ++s) seg[s].X_IS = X_IS[s];
        Eigen::VectorXd q_w = Eigen::VectorXd::Constant(model->num_joints(), 7.0);
        std::array<LegFrames, kNumFeet> frames;
        ASSERT_TRUE(ik->CalcLegJointPositions(seg, feet, &q_w, nullptr, &frames).ok());
        max_q_err = std::max(max_q_err, (q_w - q_ik).lpNorm<Eigen::Infinity>());
        for (int f = 0; f < kNumFeet; ++f) {
          LegFrames ref;
          ik->leg(f).kinematics().CalcJointFrames(LegJoints(*model, f, q_w), &ref);
          max_p_err = std::max(max_p_err, (ref.r_SF_S - frames[f].r_SF_S).norm());
          for (int i = 0; i < ik->leg(f).num_joints(); ++i) {
            max_p_err = std::max(max_p_err, (ref.origin_S[i] - frames[f].origin_S[i]).norm());
            max_p_err = std::max(max_p_err, (ref.axis_S[i] - frames[f].axis_S[i]).norm());
          }
        }
      }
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

// Eq. 3-10 end to end on robots with articulated torsos: a smooth motion of
// base, torso joints and legs; world foot motion and segment motion taken
// from the full-tree FK (by finite differences in time); RobotIk recovers the
// known leg joint rates and accelerations.
TEST(RobotIkTest, LegJointRatesWithMovingTorsoOnShippedRobots) {
  for (const std::string& id : {std::string("spot_articulated"), std::string("sparc_spined_dog")}) {
    const RobotModelPtr model = testing::Load(id);
    ASSERT_NE(model, nullptr);
    ASSERT_GT(model->num_torso_joints(), 0);
    auto ik = RobotIk::FromModel(*model);
    ASSERT_TRUE(ik.ok());
    const int nj = model->num_joints();
    auto q_of = [&](double t) {
      Eigen::VectorXd q = model->nominal_joint_positions();
      for (int i = 0; i < nj; ++i) q[i] += 0.2 * std::sin(1.1 * t + 0.7 * i) + 0.05 * std::sin(2.3 * t + i);
      return q;
    };
    auto theta_of = [](double t) { return Vec3(0.2 * std::sin(t), 0.15 * std::sin(1.4 * t + 0.5), 0.6 * t); };
    auto r_of = [](double t) { return Vec3(0.4 * t, 0.1 * std::sin(t), 0.5 + 0.03 * std::sin(2 * t)); };
    KinematicsData data(*model);
    auto feet_of = [&](double t) {
      CalcForwardKinematics(*model, theta_of(t), r_of(t), q_of(t), &data);
      std::array<Vec3, kNumFeet> p;
      for (int f = 0; f < kNumFeet; ++f) p[f] = FootPosition(*model, data, f);
      return p;
    };
    auto segments_of = [&](double t) {
      CalcForwardKinematics(*model, theta_of(t), r_of(t), q_of(t), &data);
      return SegmentPosesInWorld(*model, data);
    };
    // Segment twist in S: omega = vee(R^T Rd), v = R^T rd (central differences).
    auto twists_of = [&](double t) {
      const double e = 1e-5;
      const auto Xm = segments_of(t - e), X0 = segments_of(t), Xp = segments_of(t + e);
      std::vector<Vec6> V(X0.size());
      for (size_t k = 0; k < X0.size(); ++k) {
        const Mat3 W = X0[k].linear().transpose() * (Xp[k].linear() - Xm[k].linear()) / (2 * e);
        V[k] << 0.5 * (W(2, 1) - W(1, 2)), 0.5 * (W(0, 2) - W(2, 0)), 0.5 * (W(1, 0) - W(0, 1)),
            X0[k].linear().transpose() * (Xp[k].translation() - Xm[k].translation()) / (2 * e);
      }
      return V;
    };
    double max_qd_err = 0.0, max_qdd_err = 0.0, max_segment_omega = 0.0;
    for (int k = 0; k < 20; ++k) {
      const double t = 0.13 * k, h = 1e-4, H = 1e-3;
      const auto X = segments_of(t);
      const auto V = twists_of(t), Vm = twists_of(t - H), Vp = twists_of(t + H);
      std::vector<SegmentMotion> seg(X.size());
      for (size_t s = 0; s < X.size(); ++s) {
        seg[s].X_IS = X[s];
        seg[s].V_IS_S = V[s];
        seg[s].A_IS_S = (Vp[s] - Vm[s]) / (2 * H);
        max_segment_omega = std::max(max_segment_omega, V[s].head<3>().norm());
      }
      const auto p0 = feet_of(t), pm = feet_of(t - h), pp = feet_of(t + h);
      std::array<Vec3, kNumFeet> pd, pdd;
      for (int f = 0; f < kNumFeet; ++f) {
        pd[f] = (pp[f] - pm[f]) / (2 * h);
        pdd[f] = (pp[f] - 2 * p0[f] + pm[f]) / (h * h);
      }
      const Eigen::VectorXd q = q_of(t);
      const Eigen::VectorXd qd_true = (q_of(t + h) - q_of(t - h)) / (2 * h);
      const Eigen::VectorXd qdd_true = (q_of(t + h) - 2 * q + q_of(t - h)) / (h * h);
      Eigen::VectorXd qd = Eigen::VectorXd::Zero(nj), qdd = Eigen::VectorXd::Zero(nj);
      std::array<DifferentialIkReport, kNumFeet> reports;
      ASSERT_TRUE(ik->CalcLegJointRates(seg, p0, pd, pdd, q, &qd, &qdd, &reports).ok());
      for (int f = 0; f < kNumFeet; ++f) {
        ASSERT_EQ(reports[f].dls.lambda, 0.0) << id;
        for (int j : model->leg(f).joints) {
          max_qd_err = std::max(max_qd_err, std::abs(qd[j] - qd_true[j]));
          max_qdd_err = std::max(max_qdd_err, std::abs(qdd[j] - qdd_true[j]));
        }
      }
    }
    std::printf("[ measured ] %-17s segment |omega| up to %.2f rad/s: max |qd - true| = %.1e rad/s, "
                "max |qdd - true| = %.1e rad/s^2\n", id.c_str(), max_segment_omega, max_qd_err, max_qdd_err);
    EXPECT_GT(max_segment_omega, 0.3);
    EXPECT_LT(max_qd_err, 1e-6) << id;
    EXPECT_LT(max_qdd_err, 1e-4) << id;
  }
}

}  // namespace
}  // namespace vertebra
