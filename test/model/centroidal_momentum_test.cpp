// Centroidal momentum matrix: Ad_G against finite differences of A_G along a
// motion integrated on SE(3), h_G's linear part against m * d/dt r_IG, and the
// free-flight invariants.
#include <gtest/gtest.h>

#include "random_tree.h"
#include "vertebra/common/euler.h"
#include "vertebra/model/centroidal_momentum.h"
#include "vertebra/model/dynamics_residual.h"
#include "vertebra/model/tree_kinematics.h"

namespace vertebra {
namespace {

using testing::RandomTree;
using testing::RandomVec;
using testing::RandomRotation;

Mat3 ExpSO3(const Vec3& w) {
  const double a = w.norm();
  if (a < 1e-15) return Mat3::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

struct Cmm {
  Eigen::MatrixXd A, Ad;
  Vec3 com_B;
  double mass;
};

Cmm Compute(const RigidBodyTree& tree, const Mat3& R, const Vec3& w, const Eigen::VectorXd& q,
            const Eigen::VectorXd& qd) {
  TreeData d(tree);
  CalcTreePositions(tree, q, &d);
  CalcTreeVelocities(tree, qd, &d);
  Cmm out{Eigen::MatrixXd(6, tree.nv()), Eigen::MatrixXd(6, tree.nv()), d.com_total, d.mass};
  CalcCentroidalMomentumMatrix(tree, &d, R, w, out.A, out.Ad);
  return out;
}

class CmmTest : public ::testing::TestWithParam<int> {};

// Ad_G w == d/dt (A_G) w for a random w != qd. The base turns with its body
// angular velocity: R(t) = R Exp(omega_B t); joints move with qd.
TEST_P(CmmTest, DerivativeMatchesFiniteDifferenceAlongMotion) {
  const int n = GetParam();
  std::mt19937 rng(42 + n);
  for (int trial = 0; trial < 100; ++trial) {
    const RigidBodyTree tree = RandomTree(rng, n, n >= 2 ? 2u : 0u);
    const Mat3 R = RandomRotation(rng);
    const Vec3 w = RandomVec(rng, 2.0);
    const Eigen::VectorXd q = Eigen::VectorXd::Random(n), qd = Eigen::VectorXd::Random(n) * 2.0;
    const Eigen::VectorXd wv = Eigen::VectorXd::Random(6 + n);
    const double h = 1e-6;
    const Cmm c0 = Compute(tree, R, w, q, qd);
    const Cmm cp = Compute(tree, R * ExpSO3(w * h), w, q + qd * h, qd);
    const Cmm cm = Compute(tree, R * ExpSO3(-w * h), w, q - qd * h, qd);
    const Eigen::VectorXd fd = (cp.A - cm.A) * wv / (2 * h);
    const Eigen::VectorXd an = c0.Ad * wv;
    ASSERT_LT((fd - an).norm(), 1e-6 * std::max(1.0, fd.norm())) << "trial " << trial;
  }
}

// Linear momentum is m times the CoM velocity (CoM differentiated in I).
TEST_P(CmmTest, LinearMomentumIsMassTimesComVelocity) {
  const int n = GetParam();
  std::mt19937 rng(7 + n);
  for (int trial = 0; trial < 100; ++trial) {
    const RigidBodyTree tree = RandomTree(rng, n);
    const Vec3 theta(0.3, -0.4, 1.0), thetad = RandomVec(rng, 1.0), r = RandomVec(rng, 1.0),
        rd = RandomVec(rng, 1.0);
    const Eigen::VectorXd q = Eigen::VectorXd::Random(n), qd = Eigen::VectorXd::Random(n);
    auto com_I = [&](double t) {
      TreeData d(tree);
      CalcTreePositions(tree, q + qd * t, &d);
      return Vec3(r + rd * t + RotationFromEulerZyx(theta + thetad * t) * d.com_total);
    };
    const double h = 1e-6;
    const Vec3 cdot = (com_I(h) - com_I(-h)) / (2 * h);
    const Mat3 R = RotationFromEulerZyx(theta);
    const Vec3 w = EulerRateToOmegaBody(theta) * thetad;
    const Cmm c = Compute(tree, R, w, q, qd);
    Eigen::VectorXd v(6 + n);
    v << w, R.transpose() * rd, qd;
    const Vec6 hG = c.A * v;
    ASSERT_LT((hG.tail<3>() - c.mass * cdot).norm(), 1e-6 * std::max(1.0, hG.norm()));
  }
}

INSTANTIATE_TEST_SUITE_P(JointCounts, CmmTest, ::testing::Values(0, 1, 2, 3, 6));

// Free flight with the torso joints moving: base accelerations solved from the
// model (Eq. 6-5), integrated with RK4. The CoM must fall with g and the
// angular momentum about the CoM must stay constant.
TEST(FreeFlight, ComFallsWithGravityAndAngularMomentumIsConstant) {
  std::mt19937 rng(5);
  for (int n : {1, 2, 3}) {
    const RigidBodyTree tree = RandomTree(rng, n, n == 3 ? 4u : 0u, true);
    DynamicsData data(tree);
    // State: theta, r, thetad, rd; joints follow q(t) = a sin(w t).
    Eigen::VectorXd amp = Eigen::VectorXd::Random(n) * 0.5, freq = Eigen::VectorXd::Random(n).cwiseAbs() * 6.0;
    auto joints = [&](double t, Eigen::VectorXd* q, Eigen::VectorXd* qd, Eigen::VectorXd* qdd) {
      *q = (amp.array() * (freq.array() * t).sin()).matrix();
      *qd = (amp.array() * freq.array() * (freq.array() * t).cos()).matrix();
      *qdd = (-amp.array() * freq.array().square() * (freq.array() * t).sin()).matrix();
    };
    using State = Eigen::Matrix<double, 12, 1>;
    auto deriv = [&](double t, const State& x) {
      Eigen::VectorXd q, qd, qdd;
      joints(t, &q, &qd, &qdd);
      DynamicsInput in;
      in.theta = x.segment<3>(0);
      in.r = x.segment<3>(3);
      in.theta_d = x.segment<3>(6);
      in.r_d = x.segment<3>(9);
      in.q = q.data();
      in.q_d = qd.data();
      in.q_dd = qdd.data();
      in.num_feet = 0;
      const Vec6 acc = SolveBaseAcceleration(tree, in, &data);
      State dx;
      dx << x.segment<3>(6), x.segment<3>(9), acc;
      return dx;
    };
    auto momentum = [&](double t, const State& x, Vec3* com) {
      Eigen::VectorXd q, qd, qdd;
      joints(t, &q, &qd, &qdd);
      const Mat3 R = RotationFromEulerZyx(x.segment<3>(0));
      const Vec3 w = EulerRateToOmegaBody(x.segment<3>(0)) * x.segment<3>(6);
      const Cmm c = Compute(tree, R, w, q, qd);
      Eigen::VectorXd v(6 + n);
      v << w, R.transpose() * x.segment<3>(9), qd;
      *com = x.segment<3>(3) + R * c.com_B;
      return Vec6(c.A * v);
    };
    State x;
    x << 0.1, -0.2, 0.3, 0, 0, 1, 0.5, -0.3, 0.2, 1.0, 0.2, 2.0;
    Vec3 c0;
    const Vec6 h0 = momentum(0.0, x, &c0);
    const double dt = 1e-3;
    double t = 0.0;
    for (int k = 0; k < 500; ++k) {
      const State k1 = deriv(t, x), k2 = deriv(t + dt / 2, x + dt / 2 * k1),
                  k3 = deriv(t + dt / 2, x + dt / 2 * k2), k4 = deriv(t + dt, x + dt * k3);
      x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      t += dt;
    }
    Vec3 c1;
    const Vec6 h1 = momentum(t, x, &c1);
    const double mass = tree.total_mass();
    const Vec3 expected_com = c0 + h0.tail<3>() / mass * t + 0.5 * Vec3(0, 0, -kGravity) * t * t;
    EXPECT_LT((c1 - expected_com).norm(), 1e-8) << "joints " << n;
    EXPECT_LT((h1.head<3>() - h0.head<3>()).norm(), 1e-8 * std::max(1.0, h0.head<3>().norm())) << "joints " << n;
  }
}

}  // namespace
}  // namespace vertebra
