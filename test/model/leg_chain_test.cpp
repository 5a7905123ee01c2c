#include "vertebra/model/leg_chain.h"

#include <random>

#include <gtest/gtest.h>

#include "support/test_legs.h"

namespace vertebra {
namespace {

using test::TestLeg;

std::vector<TestLeg> AllLegs() {
  std::vector<TestLeg> legs = test::ClosedFormLegs();
  legs.push_back(test::SkewedKneeLeg());
  // A leg with a prismatic (telescopic) knee and rotated frames.
  TestLeg tele = test::SpotLikeLeg();
  tele.name = "telescopic";
  tele.chain.joints[1].X_prev_joint = test::Origin(0.0, 0.1, 0.0, 0.3, -0.2, 0.5);
  tele.chain.joints[2].type = JointType::kPrismatic;
  tele.chain.joints[2].axis = Vec3(0.1, -0.2, -1.0);
  tele.nominal = test::Vec({0.1, 0.5, 0.05});
  tele.sample_lower = test::Vec({-0.5, -0.5, -0.1});
  tele.sample_upper = test::Vec({0.5, 1.0, 0.1});
  legs.push_back(tele);
  return legs;
}

// Largest |J(:, i) - (FK(q + h e_i) - FK(q - h e_i)) / 2h| [m/rad].
double MaxJacobianFdError(const LegKinematics& kin, const LegVector& q, const LegJacobian& J) {
  const double h = 1e-6;
  double err = 0.0;
  for (int i = 0; i < kin.num_joints(); ++i) {
    LegVector qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    const Vec3 fd = (kin.CalcFootPosition(qp) - kin.CalcFootPosition(qm)) / (2.0 * h);
    err = std::max(err, (J.col(i) - fd).norm());
  }
  return err;
}

TEST(LegChainTest, SpotFootPositionMatchesHandComposedTransforms) {
  const TestLeg leg = test::SpotLikeLeg();
  auto kin = LegKinematics::Create(leg.chain);
  ASSERT_TRUE(kin.ok()) << kin.status().message();
  std::mt19937 rng(1);
  double max_err = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const LegVector q = test::SampleInBox(leg, rng);
    const Mat3 Rx = Eigen::AngleAxisd(q[0], Vec3::UnitX()).toRotationMatrix();
    const Mat3 Ry1 = Eigen::AngleAxisd(q[1], Vec3::UnitY()).toRotationMatrix();
    const Mat3 Ry2 = Eigen::AngleAxisd(q[2], Vec3::UnitY()).toRotationMatrix();
    const Vec3 expected =
        Vec3(0.29785, 0.055, 0.0) +
        Rx * (Vec3(0.0, 0.110945, 0.0) +
              Ry1 * (Vec3(0.025, 0.0, -0.3205) + Ry2 * Vec3(0.0, 0.0, -0.35)));
    max_err = std::max(max_err, (kin->CalcFootPosition(q) - expected).norm());
  }
  EXPECT_LT(max_err, 1e-14);
}

TEST(LegChainTest, JacobianMatchesCentralDifferences) {
  std::mt19937 rng(2);
  for (const TestLeg& leg : AllLegs()) {
    auto kin = LegKinematics::Create(leg.chain);
    ASSERT_TRUE(kin.ok()) << leg.name;
    double max_err = 0.0;
    for (int k = 0; k < 200; ++k) {
      const LegVector q = test::SampleInBox(leg, rng);
      Vec3 r;
      LegJacobian J;
      kin->CalcFootJacobian(q, &r, &J);
      ASSERT_EQ(J.cols(), kin->num_joints());
      EXPECT_LT((r - kin->CalcFootPosition(q)).norm(), 1e-15) << leg.name;
      max_err = std::max(max_err, MaxJacobianFdError(*kin, q, J));
    }
    EXPECT_LT(max_err, 1e-8) << leg.name;
  }
}

// The finite-difference check above is sharp enough to catch a wrong column:
// the Jacobian of the chain with the knee axis flipped differs by ~0.7 m/rad.
TEST(LegChainTest, JacobianCheckCatchesWrongJacobian) {
  const TestLeg leg = test::SpotLikeLeg();
  TestLeg wrong = leg;
  wrong.chain.joints[2].axis = -wrong.chain.joints[2].axis;
  auto kin = LegKinematics::Create(leg.chain);
  auto kin_wrong = LegKinematics::Create(wrong.chain);
  LegJacobian J_wrong;
  Vec3 r;
  const LegVector q = leg.nominal;
  // Evaluate the wrong chain's Jacobian at the q where it puts the foot where
  // the right chain does (knee angle negated), so positions agree but J does not.
  LegVector q_wrong = q;
  q_wrong[2] = -q[2];
  kin_wrong->CalcFootJacobian(q_wrong, &r, &J_wrong);
  ASSERT_LT((r - kin->CalcFootPosition(q)).norm(), 1e-14);
  EXPECT_GT(MaxJacobianFdError(*kin, q, J_wrong), 0.1);
}

// Jd qd == d/dt (J(q + t qd)) qd at t = 0, by central differences.
TEST(LegChainTest, BiasMatchesJacobianRate) {
  std::mt19937 rng(3);
  std::normal_distribution<double> nd(0.0, 3.0);
  for (const TestLeg& leg : AllLegs()) {
    auto kin = LegKinematics::Create(leg.chain);
    double max_err = 0.0, max_bias = 0.0;
    for (int k = 0; k < 200; ++k) {
      const LegVector q = test::SampleInBox(leg, rng);
      LegVector qd(q.size());
      for (int i = 0; i < qd.size(); ++i) qd[i] = nd(rng);
      const double h = 1e-6;
      LegJacobian Jp, Jm;
      kin->CalcFootJacobian(q + h * qd, nullptr, &Jp);
      kin->CalcFootJacobian(q - h * qd, nullptr, &Jm);
      const Vec3 fd = (Jp - Jm) / (2.0 * h) * qd;
      const Vec3 bias = kin->CalcFootBias(q, qd);
      max_err = std::max(max_err, (bias - fd).norm() / (1.0 + fd.norm()));
      max_bias = std::max(max_bias, bias.norm());
    }
    EXPECT_LT(max_err, 1e-7) << leg.name;
    EXPECT_GT(max_bias, 1.0) << leg.name;  // the check is not vacuous
  }
}

TEST(LegChainTest, ValidationRejectsBadChains) {
  LegChain empty;
  EXPECT_FALSE(LegKinematics::Create(empty).ok());
  TestLeg leg = test::SpotLikeLeg();
  leg.chain.joints[1].axis = Vec3::Zero();
  auto r = LegKinematics::Create(leg.chain);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("joint 1"), std::string::npos) << r.status().message();
  LegChain too_long;
  too_long.joints.resize(kMaxLegJoints + 1);
  EXPECT_FALSE(LegKinematics::Create(too_long).ok());
  TestLeg nan_leg = test::SpotLikeLeg();
  nan_leg.chain.r_last_foot.x() = std::nan("");
  EXPECT_FALSE(LegKinematics::Create(nan_leg.chain).ok());
}

}  // namespace
}  // namespace vertebra
