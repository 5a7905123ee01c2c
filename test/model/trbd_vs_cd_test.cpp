// TRBD equals CD when the legs are locked at nominal and leg velocities are
// zero (Eq. 3-26); SRBD equals TRBD with the torso locked (Eq. 3-21).
#include <gtest/gtest.h>

#include <random>

#include "robots.h"
#include "vertebra/common/euler.h"
#include "vertebra/model/centroidal_momentum.h"
#include "vertebra/model/tree_kinematics.h"

namespace vertebra {
namespace {

struct Centroidal {
  Eigen::MatrixXd A, Ad;
  Eigen::VectorXd h, hd;
};

Centroidal Compute(const RigidBodyTree& tree, const Mat3& R, const Eigen::VectorXd& q,
                   const Eigen::VectorXd& v, const Eigen::VectorXd& a) {
  TreeData d(tree);
  CalcTreePositions(tree, q, &d);
  CalcTreeVelocities(tree, v.tail(tree.num_joints()), &d);
  Centroidal c{Eigen::MatrixXd(6, tree.nv()), Eigen::MatrixXd(6, tree.nv()), {}, {}};
  CalcCentroidalMomentumMatrix(tree, &d, R, v.head<3>(), c.A, c.Ad);
  c.h = c.A * v;
  c.hd = c.A * a + c.Ad * v;
  return c;
}

double RelErr(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1e-300, b.cwiseAbs().maxCoeff());
}

class TrbdVsCd : public ::testing::TestWithParam<std::string> {};

TEST_P(TrbdVsCd, AgreeWithLegsLockedAtNominal) {
  const RobotModelPtr model = testing::Load(GetParam());
  ASSERT_TRUE(model);
  const int nt = model->num_torso_joints(), nj = model->num_joints();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    const Vec3 theta(0.5 * u(rng), 0.5 * u(rng), 3.0 * u(rng));
    const Mat3 R = RotationFromEulerZyx(theta);
    Eigen::VectorXd q_full = model->nominal_joint_positions();
    Eigen::VectorXd q_t(nt), v_t(6 + nt), a_t(6 + nt);
    for (int t = 0; t < nt; ++t) {
      const auto& lim = model->joint(t).limits;
      q_t[t] = 0.5 * (lim.lower + lim.upper) + 0.5 * (lim.upper - lim.lower) * u(rng);
      q_full[t] = q_t[t];
    }
    for (int i = 0; i < 6 + nt; ++i) {
      v_t[i] = 2.0 * u(rng);
      a_t[i] = 5.0 * u(rng);
    }
    Eigen::VectorXd v_full = Eigen::VectorXd::Zero(6 + nj), a_full = Eigen::VectorXd::Zero(6 + nj);
    v_full.head(6 + nt) = v_t;
    a_full.head(6 + nt) = a_t;
    const Centroidal cd = Compute(model->full_tree(), R, q_full, v_full, a_full);
    const Centroidal tr = Compute(model->trbd_tree(), R, q_t, v_t, a_t);
    const double e = std::max({RelErr(tr.A, cd.A.leftCols(6 + nt)), RelErr(tr.Ad, cd.Ad.leftCols(6 + nt)),
                               RelErr(tr.h, cd.h), RelErr(tr.hd, cd.hd)});
    worst = std::max(worst, e);
    ASSERT_LT(e, 1e-9) << GetParam() << " trial " << trial;
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
}

INSTANTIATE_TEST_SUITE_P(Robots, TrbdVsCd,
                         ::testing::Values("spot_articulated", "spot_rigid", "sparc_spined_dog", "a1",
                                           "anymal_b", "anymal_c", "go1", "hyq", "mini_cheetah", "solo12"),
                         [](const auto& param_info) { return param_info.param; });

TEST(SrbdVsTrbd, AgreeWithTorsoLocked) {
  for (const char* id : {"spot_articulated", "sparc_spined_dog"}) {
    const RobotModelPtr model = testing::Load(id);
    ASSERT_TRUE(model);
    const int nt = model->num_torso_joints();
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 100; ++trial) {
      const Mat3 R = RotationFromEulerZyx(Vec3(u(rng), 0.5 * u(rng), 3 * u(rng)));
      Eigen::VectorXd v_t = Eigen::VectorXd::Zero(6 + nt), a_t = Eigen::VectorXd::Zero(6 + nt);
      for (int i = 0; i < 6; ++i) {
        v_t[i] = u(rng);
        a_t[i] = u(rng);
      }
      const Centroidal tr = Compute(model->trbd_tree(), R, model->nominal_torso_positions(), v_t, a_t);
      const Centroidal sr = Compute(model->srbd_tree(), R, Eigen::VectorXd(0), v_t.head<6>(), a_t.head<6>());
      ASSERT_LT(RelErr(sr.A, tr.A.leftCols<6>()), 1e-12) << id;
      ASSERT_LT(RelErr(sr.h, tr.h), 1e-12) << id;
      ASSERT_LT(RelErr(sr.hd, tr.hd), 1e-12) << id;
    }
  }
}

TEST(RigidVariant, MatchesArticulatedRobotWithTorsoLocked) {
  const RobotModelPtr art = testing::Load("spot_articulated");
  const RobotModelPtr rig = testing::Load("spot_rigid");
  ASSERT_TRUE(art && rig);
  EXPECT_EQ(rig->num_torso_joints(), 0);
  EXPECT_NEAR(art->total_mass(), rig->total_mass(), 1e-12);
  const Centroidal a = Compute(art->srbd_tree(), Mat3::Identity(), Eigen::VectorXd(0), Vec6::Ones(), Vec6::Ones());
  const Centroidal r = Compute(rig->trbd_tree(), Mat3::Identity(), Eigen::VectorXd(0), Vec6::Ones(), Vec6::Ones());
  EXPECT_LT(RelErr(a.A, r.A), 1e-12);
}

}  // namespace
}  // namespace vertebra
