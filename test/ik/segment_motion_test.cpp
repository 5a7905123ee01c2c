// SegmentMotionCalculator against finite differences of the segment poses
// along a real plan, and against the full-tree forward kinematics.
#include "vertebra/ik/segment_motion.h"

#include <cmath>
#include <cstdlib>

#include <gtest/gtest.h>

#include "support/plan_fixture.h"
#include "vertebra/common/euler.h"
#include "vertebra/model/kinematics.h"

namespace vertebra {
namespace {

BaseState BaseOf(const TrajectorySample& s) {
  BaseState b;
  b.r = s.r, b.r_d = s.r_d, b.r_dd = s.r_dd;
  b.theta = s.theta, b.theta_d = s.theta_d, b.theta_dd = s.theta_dd;
  return b;
}

// rotation vector of R (log map)
Vec3 Log(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

TEST(SegmentMotionTest, MatchesFiniteDifferencesAlongPlan) {
  const PlanJobResult* job = testing_support::BoundPlan();
  ASSERT_NE(job, nullptr);
  const RobotModelPtr model = testing_support::SpotArticulated();
  const Trajectory& tr = job->problem->trajectory();
  ASSERT_EQ(tr.num_torso_joints(), 2);
  const RigidBodyTree& tree = model->trbd_tree();
  SegmentMotionCalculator calc(tree), plus(tree), minus(tree);
  const double h = 1e-5;
  double max_w = 0, max_v = 0, max_wd = 0, max_vd = 0, max_fk = 0;
  int n = 0;
  KinematicsData kin(*model);
  // Times away from spline nodes (every 0.1 s), where accelerations jump.
  for (double t = 0.037; t < tr.duration() - 0.01; t += 0.05) {
    TrajectorySample s, sp, sm;
    tr.Sample(t, &s);
    tr.Sample(t + h, &sp);
    tr.Sample(t - h, &sm);
    ASSERT_TRUE(calc.Calc(BaseOf(s), s.q, s.q_d, s.q_dd).ok());
    ASSERT_TRUE(plus.Calc(BaseOf(sp), sp.q, sp.q_d, sp.q_dd).ok());
    ASSERT_TRUE(minus.Calc(BaseOf(sm), sm.q, sm.q_d, sm.q_dd).ok());
    // Forward kinematics of the full tree gives the same segment poses.
    Eigen::VectorXd q = model->nominal_joint_positions();
    q.head(2) = s.q;
    CalcForwardKinematics(*model, s.theta, s.r, q, &kin);
    for (int k = 0; k < calc.num_segments(); ++k) {
      const SegmentMotion& m = calc.segments()[k];
      const Mat3 R = m.X_IS.linear();
      const Mat3 Rp = plus.segments()[k].X_IS.linear(), Rm = minus.segments()[k].X_IS.linear();
      const Vec3 w_fd = (Log(R.transpose() * Rp) - Log(R.transpose() * Rm)) / (2 * h);
      const Vec3 v_fd = R.transpose() *
                        (plus.segments()[k].X_IS.translation() -
                         minus.segments()[k].X_IS.translation()) / (2 * h);
      const Vec6 A_fd = (plus.segments()[k].V_IS_S - minus.segments()[k].V_IS_S) / (2 * h);
      max_w = std::max(max_w, (m.V_IS_S.head<3>() - w_fd).norm());
      max_v = std::max(max_v, (m.V_IS_S.tail<3>() - v_fd).norm());
      max_wd = std::max(max_wd, (m.A_IS_S.head<3>() - A_fd.head<3>()).norm());
      max_vd = std::max(max_vd, (m.A_IS_S.tail<3>() - A_fd.tail<3>()).norm());
      const int body = model->full_tree().FindBody(tree.body(k).name);
      ASSERT_GE(body, 0);
      const Eigen::Isometry3d X = BodyPose(kin, body);
      max_fk = std::max(max_fk, (X.matrix() - m.X_IS.matrix()).cwiseAbs().maxCoeff());
    }
    ++n;
  }
  std::printf("segment motion vs FD over %d samples: omega %.2e rad/s, v %.2e m/s, "
              "omegad %.2e rad/s^2, vd %.2e m/s^2; pose vs FK %.2e\n",
              n, max_w, max_v, max_wd, max_vd, max_fk);
  EXPECT_GT(n, 30);
  EXPECT_LT(max_w, 1e-6);
  EXPECT_LT(max_v, 1e-6);
  EXPECT_LT(max_wd, 1e-4);
  EXPECT_LT(max_vd, 1e-4);
  EXPECT_LT(max_fk, 1e-12);
}

TEST(SegmentMotionTest, RejectsWrongSizesAndNaN) {
  const RobotModelPtr model = testing_support::SpotArticulated();
  SegmentMotionCalculator calc(model->trbd_tree());
  BaseState b;
  Eigen::VectorXd q2 = Eigen::VectorXd::Zero(2), q3 = Eigen::VectorXd::Zero(3);
  EXPECT_TRUE(calc.Calc(b, q2, q2, q2).ok());
  EXPECT_FALSE(calc.Calc(b, q3, q2, q2).ok());
  b.theta.x() = std::nan("");
  EXPECT_FALSE(calc.Calc(b, q2, q2, q2).ok());
}

// The fused base kinematics equals the euler.h forms it inlines.
TEST(SegmentMotionTest, BaseTwistMatchesEulerForms) {
  std::srand(7);
  for (int i = 0; i < 100; ++i) {
    BaseState b;
    b.theta = Vec3::Random();
    b.theta_d = 3.0 * Vec3::Random();
    b.theta_dd = 10.0 * Vec3::Random();
    b.r_d = Vec3::Random();
    b.r_dd = 5.0 * Vec3::Random();
    Mat3 R;
    Vec6 V, A;
    CalcBaseTwistAndAcceleration(b, &R, &V, &A);
    const Mat3 R_ref = RotationFromEulerZyx(b.theta);
    const Mat3 E = EulerRateToOmegaBody(b.theta);
    const Vec3 w = E * b.theta_d;
    const Vec3 wd = E * b.theta_dd + EulerRateToOmegaBodyDot(b.theta, b.theta_d) * b.theta_d;
    const Vec3 v = R_ref.transpose() * b.r_d;
    EXPECT_LT((R - R_ref).norm(), 1e-14);
    EXPECT_LT((V.head<3>() - w).norm(), 1e-13);
    EXPECT_LT((V.tail<3>() - v).norm(), 1e-13);
    EXPECT_LT((A.head<3>() - wd).norm(), 1e-12);
    EXPECT_LT((A.tail<3>() - (R_ref.transpose() * b.r_dd - w.cross(v))).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace vertebra
