// g_d (Eq. 4-8): analytic Jacobians against central differences, and the
// residual against A_G qdd + Ad_G qd - w_G built from the momentum matrix.
#include <gtest/gtest.h>

#include "dynamics_test_util.h"
#include "vertebra/common/euler.h"
#include "vertebra/model/centroidal_momentum.h"
#include "vertebra/model/tree_kinematics.h"

namespace vertebra {
namespace {

using testing::CheckJacobian;
using testing::PackJacobian;
using testing::RandomState;
using testing::RandomTree;

struct TreeCase {
  const char* name;
  int joints;
  unsigned prismatic_mask;
  bool chain;
};

class DynamicsJacobianTest : public ::testing::TestWithParam<TreeCase> {};

TEST_P(DynamicsJacobianTest, MatchesCentralDifferences) {
  const TreeCase c = GetParam();
  std::mt19937 rng(1234 + c.joints);
  double worst = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    const RigidBodyTree tree = RandomTree(rng, c.joints, c.prismatic_mask, c.chain);
    const auto s = RandomState(rng, c.joints);
    DynamicsData data(tree);
    DynamicsJacobians J(c.joints);
    CalcDynamicsResidual(tree, s.Input(), &data, &J);
    const auto check = CheckJacobian(tree, s, PackJacobian(J, c.joints));
    worst = std::max(worst, check.worst);
    ASSERT_LT(check.worst, 1e-6) << c.name << " trial " << trial << " block " << check.worst_block;
  }
  RecordProperty("worst_block_error", std::to_string(worst));
}

INSTANTIATE_TEST_SUITE_P(Trees, DynamicsJacobianTest,
                         ::testing::Values(TreeCase{"rigid", 0, 0u, false},
                                           TreeCase{"one_joint", 1, 0u, false},
                                           TreeCase{"two_joints", 2, 0u, false},
                                           TreeCase{"three_joint_chain", 3, 0u, true},
                                           TreeCase{"prismatic", 2, 1u, false},
                                           TreeCase{"mixed_tree", 5, 0b01010u, false}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

// The checker itself must be able to fail: corrupt one entry.
TEST(DynamicsJacobianChecker, DetectsAWrongEntry) {
  std::mt19937 rng(7);
  const RigidBodyTree tree = RandomTree(rng, 2);
  const auto s = RandomState(rng, 2);
  DynamicsData data(tree);
  DynamicsJacobians J(2);
  CalcDynamicsResidual(tree, s.Input(), &data, &J);
  Eigen::MatrixXd packed = PackJacobian(J, 2);
  EXPECT_LT(CheckJacobian(tree, s, packed).worst, 1e-6);
  packed(2, s.offset_q() + 1) += 1e-3 * std::max(1.0, packed.col(s.offset_q() + 1).norm());
  EXPECT_GT(CheckJacobian(tree, s, packed).worst, 1e-5);
}

// g_d equals A_G qdd + Ad_G qd - w_G with qd, qdd from Eq. (4-7).
TEST(DynamicsResidual, EqualsMomentumRateMinusExternalWrench) {
  std::mt19937 rng(99);
  for (int trial = 0; trial < 100; ++trial) {
    const int n = trial % 4;
    const RigidBodyTree tree = RandomTree(rng, n, trial % 3 == 0 ? 1u : 0u);
    const auto s = RandomState(rng, n);
    const DynamicsInput in = s.Input();
    DynamicsData data(tree);
    const Vec6 g = CalcDynamicsResidual(tree, in, &data, nullptr);

    const Mat3 R = RotationFromEulerZyx(in.theta);
    const Mat3 E = EulerRateToOmegaBody(in.theta);
    const Vec3 w = E * in.theta_d;
    const Vec3 wd = E * in.theta_dd + EulerRateToOmegaBodyDot(in.theta, in.theta_d) * in.theta_d;
    const Vec3 v = R.transpose() * in.r_d;
    const Vec3 vd = R.transpose() * in.r_dd - w.cross(v);
    Eigen::VectorXd qd(6 + n), qdd(6 + n);
    qd << w, v, Eigen::Map<const Eigen::VectorXd>(in.q_d, n);
    qdd << wd, vd, Eigen::Map<const Eigen::VectorXd>(in.q_dd, n);

    TreeData td(tree);
    CalcTreePositions(tree, Eigen::Map<const Eigen::VectorXd>(in.q, n), &td);
    CalcTreeVelocities(tree, Eigen::Map<const Eigen::VectorXd>(in.q_d, n), &td);
    Eigen::MatrixXd A(6, 6 + n), Ad(6, 6 + n);
    CalcCentroidalMomentumMatrix(tree, &td, R, w, A, Ad);
    const Vec3 c_I = in.r + R * td.com_total;
    Vec6 w_G = Vec6::Zero();
    for (int i = 0; i < 4; ++i) {
      w_G.head<3>() += (in.p[i] - c_I).cross(in.f[i]);
      w_G.tail<3>() += in.f[i];
    }
    w_G.tail<3>() += td.mass * Vec3(0, 0, -kGravity);
    const Vec6 expected = A * qdd + Ad * qd - w_G;
    ASSERT_LT((g - expected).norm(), 1e-9 * std::max(1.0, expected.norm())) << "trial " << trial;
  }
}

}  // namespace
}  // namespace vertebra
