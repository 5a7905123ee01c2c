// CalcJointTorques (the non-base rows of the TRBD inverse dynamics) against
// independent figures on random trees, base at rest in an inertial frame:
//  - power: qd . tau = dT/dt along q(t) = q + qd t + qdd t^2 / 2, with the
//    kinetic energy T = 1/2 sum V_s^T I_s V_s from the tree's own velocities
//    (central differences in t), without gravity and external wrenches;
//  - gravity: tau = dU/dq, U = -sum m_s g . com_s (central differences in q);
//  - an external wrench W on body s: tau_j changes by -S_j^T W for the joints above s;
// and the analytic derivatives against central differences; and the frames-only
// kinematics (CalcTreeFrames) against the full CalcTreePositions.
#include <gtest/gtest.h>

#include <random>

#include "random_tree.h"
#include "vertebra/model/base_wrench.h"
#include "vertebra/model/tree_kinematics.h"

namespace vertebra {
namespace {

Eigen::VectorXd Torques(const RigidBodyTree& tree, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                        const Eigen::VectorXd& qdd, const Vec6& V_B, const Vec6& A0, const std::vector<Vec6>* W,
                        JointTorqueDerivatives* der = nullptr) {
  TreeData d(tree);
  CalcTreePositions(tree, q, &d);
  CalcBaseWrench(tree, &d, V_B, A0, qd, qdd, nullptr);
  Eigen::VectorXd tau(tree.num_joints());
  CalcJointTorques(tree, d, V_B, W, tau, der);
  return tau;
}

double KineticEnergy(const RigidBodyTree& tree, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  TreeData d(tree);
  CalcTreePositions(tree, q, &d);
  CalcTreeVelocities(tree, qd, &d);
  double T = 0.0;
  for (int s = 0; s < tree.num_bodies(); ++s) T += 0.5 * d.V_rel[s].dot(d.I[s] * d.V_rel[s]);
  return T;
}

double Potential(const RigidBodyTree& tree, const Eigen::VectorXd& q, const Vec3& g) {
  TreeData d(tree);
  CalcTreePositions(tree, q, &d);
  double U = 0.0;
  for (int s = 0; s < tree.num_bodies(); ++s) U -= tree.body(s).mass * g.dot(d.com[s]);
  return U;
}

TEST(JointTorques, PowerGravityAndExternalWrench) {
  std::mt19937 rng(11);
  std::normal_distribution<double> nd(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 1 + trial % 4;
    const RigidBodyTree tree = testing::RandomTree(rng, n, trial % 3 == 0 ? 0b10u : 0u);
    Eigen::VectorXd q(n), qd(n), qdd(n);
    for (int i = 0; i < n; ++i) q[i] = nd(rng), qd[i] = nd(rng), qdd[i] = nd(rng);
    // Power balance without gravity.
    const Eigen::VectorXd tau = Torques(tree, q, qd, qdd, Vec6::Zero(), Vec6::Zero(), nullptr);
    const double h = 1e-5;
    auto path = [&](double t, Eigen::VectorXd* qt, Eigen::VectorXd* qdt) {
      *qt = q + qd * t + 0.5 * qdd * t * t;
      *qdt = qd + qdd * t;
    };
    Eigen::VectorXd qp, qdp, qm, qdm;
    path(h, &qp, &qdp);
    path(-h, &qm, &qdm);
    const double dT = (KineticEnergy(tree, qp, qdp) - KineticEnergy(tree, qm, qdm)) / (2 * h);
    EXPECT_NEAR(qd.dot(tau), dT, 1e-6 * std::max(1.0, std::abs(dT))) << "trial " << trial;
    // Gravity at rest: accelerating the base up by g.
    const Vec3 g(0.3, -0.2, -9.81);
    Vec6 A0;
    A0 << Vec3::Zero(), -g;
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    const Eigen::VectorXd tau_g = Torques(tree, q, zero, zero, Vec6::Zero(), A0, nullptr);
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd a = q, b = q;
      a[i] += h;
      b[i] -= h;
      EXPECT_NEAR(tau_g[i], (Potential(tree, a, g) - Potential(tree, b, g)) / (2 * h), 1e-6) << "trial " << trial;
    }
    // External wrench on the last body.
    std::vector<Vec6> W(tree.num_bodies(), Vec6::Zero());
    const int s = tree.num_bodies() - 1;
    for (int k = 0; k < 6; ++k) W[s][k] = nd(rng);
    const Eigen::VectorXd tau_w = Torques(tree, q, qd, qdd, Vec6::Zero(), Vec6::Zero(), &W);
    TreeData d(tree);
    CalcTreePositions(tree, q, &d);
    for (int j = 0; j < n; ++j) {
      const int cj = tree.body_of_joint(j);
      const double expect = tree.IsAncestorOrSelf(cj, s) ? -d.S[cj].dot(W[s]) : 0.0;
      EXPECT_NEAR(tau_w[j] - tau[j], expect, 1e-9);
    }
  }
}

TEST(JointTorques, DerivativesMatchCentralDifferences) {
  std::mt19937 rng(5);
  std::normal_distribution<double> nd(0.0, 1.0);
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 1 + trial % 4;
    const RigidBodyTree tree = testing::RandomTree(rng, n, trial % 3 == 1 ? 0b1u : 0u);
    Eigen::VectorXd q(n), qd(n), qdd(n);
    for (int i = 0; i < n; ++i) q[i] = nd(rng), qd[i] = nd(rng), qdd[i] = nd(rng);
    Vec6 V, A;
    for (int k = 0; k < 6; ++k) V[k] = nd(rng), A[k] = nd(rng);
    std::vector<Vec6> W(tree.num_bodies(), Vec6::Zero());
    for (int k = 0; k < 6; ++k) W.back()[k] = 10 * nd(rng);
    JointTorqueDerivatives der(n);
    Torques(tree, q, qd, qdd, V, A, &W, &der);
    const double h = 1e-6;
    auto fd = [&](auto perturb) {
      auto [qp, qdp, qddp, Vp, Ap] = perturb(h);
      auto [qm, qdm, qddm, Vm, Am] = perturb(-h);
      return Eigen::VectorXd((Torques(tree, qp, qdp, qddp, Vp, Ap, &W) - Torques(tree, qm, qdm, qddm, Vm, Am, &W)) / (2 * h));
    };
    using Tup = std::tuple<Eigen::VectorXd, Eigen::VectorXd, Eigen::VectorXd, Vec6, Vec6>;
    for (int k = 0; k < n; ++k) {
      Eigen::VectorXd e = Eigen::VectorXd::Unit(n, k);
      EXPECT_LT((fd([&](double t) { return Tup{q + t * e, qd, qdd, V, A}; }) - der.d_q.col(k)).norm(), 1e-5);
      EXPECT_LT((fd([&](double t) { return Tup{q, qd + t * e, qdd, V, A}; }) - der.d_qd.col(k)).norm(), 1e-5);
      EXPECT_LT((fd([&](double t) { return Tup{q, qd, qdd + t * e, V, A}; }) - der.d_qdd.col(k)).norm(), 1e-5);
    }
    for (int k = 0; k < 6; ++k) {
      const Vec6 e = Vec6::Unit(k);
      EXPECT_LT((fd([&](double t) { return Tup{q, qd, qdd, V + t * e, A}; }) - der.d_V.col(k)).norm(), 1e-5);
      EXPECT_LT((fd([&](double t) { return Tup{q, qd, qdd, V, A + t * e}; }) - der.d_A.col(k)).norm(), 1e-5);
    }
  }
}

// CalcTreeFrames / CalcTreeFrameVelocities (the frames only, for FootInSegment) fill
// R_BS, r_BS, S, V_rel and S_dot bit for bit as CalcTreePositions / CalcTreeVelocities.
TEST(TreeKinematics, FramesOnlyEqualTheFullComputation) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const RigidBodyTree tree = testing::RandomTree(rng, 1 + trial % 6, trial % 3 == 0 ? 0x5u : 0u);
    Eigen::VectorXd q(tree.num_joints()), qd(tree.num_joints());
    for (int j = 0; j < tree.num_joints(); ++j) q[j] = n(rng), qd[j] = n(rng);
    TreeData full(tree), frames(tree);
    CalcTreePositions(tree, q, &full);
    CalcTreeVelocities(tree, qd, &full);
    CalcTreeFrames(tree, q, &frames);
    CalcTreeFrameVelocities(tree, qd, &frames);
    for (int s = 0; s < tree.num_bodies(); ++s) {
      EXPECT_TRUE(frames.R_BS[s] == full.R_BS[s]) << "body " << s;
      EXPECT_TRUE(frames.r_BS[s] == full.r_BS[s]) << "body " << s;
      EXPECT_TRUE(frames.S[s] == full.S[s]) << "body " << s;
      EXPECT_TRUE(frames.V_rel[s] == full.V_rel[s]) << "body " << s;
      EXPECT_TRUE(frames.S_dot[s] == full.S_dot[s]) << "body " << s;
    }
  }
}

}  // namespace
}  // namespace vertebra
