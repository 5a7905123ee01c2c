// The joint-space families' building blocks on real robots: the closed-form IK
// in model/ (FK(IK(r)) = r), dq/dr = J^-1, the reach gradient, and the
// Jacobian-derivative matrices M and N of leg_chain.h, against central
// differences; near the joint limits and near the straight-leg singularity.
#include <gtest/gtest.h>

#include <random>

#include "vertebra/model/robot_model.h"
#include "vertebra/problem/leg_joint_model.h"

namespace vertebra {
namespace {

RobotModelPtr Load(const std::string& robot) {
  auto m = LoadRobot(std::string(VERTEBRA_CONFIG_DIR_FOR_TESTS) + "/robots/" + robot + ".yaml");
  EXPECT_TRUE(m.ok()) << m.status().message();
  return m.ok() ? *m : nullptr;
}

class LegJointModelTest : public ::testing::TestWithParam<const char*> {};

TEST_P(LegJointModelTest, InverseKinematicsAndDerivatives) {
  RobotModelPtr model = Load(GetParam());
  ASSERT_TRUE(model);
  JointLimitConfig cfg;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int foot = 0; foot < kNumFeet; ++foot) {
    auto leg = LegJointModel::Make(*model, foot, cfg);
    ASSERT_TRUE(leg) << "foot " << foot;
    int checked = 0;
    const LegClosedFormIk::PlanarGeometry& pg = leg->ik.planar();
    for (int trial = 0; trial < 60; ++trial) {
      // Joint positions around nominal; every third trial near the straight leg
      // (thigh-shank angle just above min_knee_bend, the reach bound), every
      // third one with HFE or HAA at a URDF position limit.
      LegVector q0(3);
      for (int i = 0; i < 3; ++i) q0[i] = leg->nominal[i] + 0.4 * u(rng);
      if (trial % 3 == 1) {
        const double beta = pg.branch * (cfg.min_knee_bend + 0.02 * (1.0 + u(rng)));
        q0[2] = pg.kfe_sign * (beta - pg.alpha0);
      } else if (trial % 3 == 2) {
        const int j = trial % 2;
        q0[j] = u(rng) > 0 ? leg->upper[j] - 1e-3 : leg->lower[j] + 1e-3;
        if (!std::isfinite(q0[j])) q0[j] = leg->nominal[j];
      }
      const Vec3 r = leg->kin.CalcFootPosition(q0);
      LegJointModel::State s;
      leg->Solve(r, &s);
      if (!s.exact) continue;
      ++checked;
      if (trial % 3 == 1) {
        EXPECT_NEAR(s.reach.value, leg->reach_max, 0.02) << "near the straight leg";
      }
      EXPECT_LT((leg->kin.CalcFootPosition(s.q) - r).norm(), 1e-9);
      // dq/dr and d|y|/dr by central differences.
      const double h = 1e-6;
      Mat3 fd;
      Eigen::RowVector3d fd_reach;
      for (int c = 0; c < 3; ++c) {
        LegJointModel::State sp, sm;
        Vec3 rp = r, rm = r;
        rp[c] += h;
        rm[c] -= h;
        leg->Solve(rp, &sp);
        leg->Solve(rm, &sm);
        fd.col(c) = (Vec3(sp.q) - Vec3(sm.q)) / (2 * h);
        fd_reach[c] = (sp.reach.value - sm.reach.value) / (2 * h);
      }
      EXPECT_LT((fd - s.J_inv).norm(), 1e-5 * std::max(1.0, fd.norm())) << "foot " << foot << "\n" << fd << "\n" << s.J_inv;
      EXPECT_LT((fd_reach - s.reach.d_r).norm(), 1e-6) << fd_reach << " vs " << s.reach.d_r;
      // M = d(J v)/dq and N = d(J^T f)/dq.
      const Vec3 v(u(rng), u(rng), u(rng)), f(30 * u(rng), 30 * u(rng), 100 * u(rng));
      LegJacobian M;
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxLegJoints, kMaxLegJoints> N;
      CalcJacobianRateMatrix(s.frames, s.J, v, &M);
      CalcJacobianForceMatrix(s.frames, s.J, f, &N);
      Mat3 fdM, fdN;
      for (int k = 0; k < 3; ++k) {
        LegVector qp = s.q, qm = s.q;
        qp[k] += h;
        qm[k] -= h;
        Vec3 rr;
        LegJacobian Jp, Jm;
        leg->kin.CalcFootJacobian(qp, &rr, &Jp);
        leg->kin.CalcFootJacobian(qm, &rr, &Jm);
        fdM.col(k) = (Mat3(Jp) - Mat3(Jm)) * v / (2 * h);
        fdN.col(k) = (Mat3(Jp).transpose() - Mat3(Jm).transpose()) * f / (2 * h);
      }
      EXPECT_LT((fdM - Mat3(M)).norm(), 1e-6);
      EXPECT_LT((fdN - Mat3(N)).norm(), 1e-5 * std::max(1.0, fdN.norm()));
    }
    EXPECT_GT(checked, 45) << "foot " << foot;
  }
}

// Beyond the reach bounds (leg_joint_model.h): the target moves along the
// reach's radial direction onto the nearest bound, q stays finite with an exactly
// inverted J there, the reach itself is unprojected, and dq/dr = J^-1 P matches
// central differences of q to first order in the distance beyond the bound.
TEST_P(LegJointModelTest, BeyondTheReachBoundsTheTargetIsProjectedOntoTheBound) {
  RobotModelPtr model = Load(GetParam());
  ASSERT_TRUE(model);
  JointLimitConfig cfg;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int foot = 0; foot < kNumFeet; ++foot) {
    auto leg = LegJointModel::Make(*model, foot, cfg);
    ASSERT_TRUE(leg) << "foot " << foot;
    int checked = 0;
    for (int trial = 0; trial < 40; ++trial) {
      LegVector q0(3);
      for (int i = 0; i < 3; ++i) q0[i] = leg->nominal[i] + 0.3 * u(rng);
      const Vec3 r0 = leg->kin.CalcFootPosition(q0);
      const LegClosedFormIk::Reach reach0 = leg->ik.CalcReach(r0);
      ASSERT_FALSE(reach0.radial.isZero());
      EXPECT_NEAR(reach0.d_r.dot(reach0.radial), 1.0, 1e-9);
      // A finite move along radial changes the reach by exactly its length.
      const double lambda = 0.05 * u(rng);
      EXPECT_NEAR(leg->ik.CalcReach(r0 + lambda * reach0.radial).value, reach0.value + lambda, 1e-9);
      // Beyond the outer bound (trials even) or inside the inner one (odd).
      const bool outer = trial % 2 == 0;
      const double bound = outer ? leg->reach_max : leg->reach_min;
      if (!outer && bound < 0.05) continue;
      const double beyond = outer ? 1e-4 + 0.05 * (1.0 + u(rng)) : -(1e-4 + 0.25 * bound * (1.0 + u(rng)));
      const Vec3 r = r0 + (bound + beyond - reach0.value) * reach0.radial;
      LegJointModel::State s;
      leg->Solve(r, &s);
      ASSERT_NEAR(s.reach.value, bound + beyond, 1e-8) << "the reach is of the target itself";
      ASSERT_TRUE(s.projected);
      EXPECT_FALSE(s.exact);
      EXPECT_TRUE(s.q.allFinite());
      // q is the IK of the projected target: its FK has the bound's reach.
      EXPECT_NEAR(leg->ik.CalcReach(leg->kin.CalcFootPosition(s.q)).value, bound, 1e-9);
      EXPECT_LT((s.J_inv * Mat3(s.J) - Mat3::Identity()).norm(), 1e-9) << "J is inverted exactly on the bound";
      // Radially q does not move; dq/dr against central differences.
      EXPECT_LT((s.dq_dr * s.reach.radial).norm(), 1e-9);
      const double h = 1e-7;
      Mat3 fd;
      for (int c = 0; c < 3; ++c) {
        LegJointModel::State sp, sm;
        Vec3 rp = r, rm = r;
        rp[c] += h;
        rm[c] -= h;
        leg->Solve(rp, &sp);
        leg->Solve(rm, &sm);
        fd.col(c) = (Vec3(sp.q) - Vec3(sm.q)) / (2 * h);
      }
      // The knee row is exactly zero (the knee angle is fixed on the bound); the
      // omitted terms, (|y| - R) dw/dr with |dw/dr| ~ 1 / |y|, are first order in
      // the relative distance beyond the bound.
      EXPECT_LT(fd.row(2).norm(), 1e-6);
      EXPECT_LT(s.dq_dr.row(2).norm(), 1e-9);
      EXPECT_LT((fd - s.dq_dr).norm(), (1e-4 + 2.0 * std::abs(beyond) / bound) * std::max(1.0, fd.norm()))
          << "foot " << foot << " beyond " << beyond << "\n" << fd << "\n" << s.dq_dr;
      ++checked;
    }
    EXPECT_GT(checked, 15) << "foot " << foot;
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, LegJointModelTest,
                         ::testing::Values("spot_articulated", "anymal_c", "../../test/data/robots/spot_prismatic"),
                         [](const auto& param_info) { return std::string(param_info.index == 0 ? "spot" : param_info.index == 1 ? "anymal" : "prismatic"); });

}  // namespace
}  // namespace vertebra

