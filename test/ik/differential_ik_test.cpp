#include "vertebra/ik/differential_ik.h"

#include <cstdio>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "support/test_legs.h"
#include "vertebra/common/euler.h"
#include "vertebra/ik/leg_ik.h"

namespace vertebra {
namespace {

using test::TestLeg;

LegDifferentialIk MakeDiffIk(const TestLeg& leg, const DlsOptions& o = {}) {
  auto r = LegDifferentialIk::Create(leg.chain, o);
  EXPECT_TRUE(r.ok()) << r.status().message();
  return std::move(*r);
}

LegIk MakeIk(const TestLeg& leg) {
  auto r = LegIk::Create(leg.chain, leg.nominal, leg.limits);
  EXPECT_TRUE(r.ok()) << r.status().message();
  return std::move(*r);
}

// Eq. A-14 evaluated literally: J^T (J J^T + lambda^2 I + sum beta_i^2 u_i u_i^T)^-1 b.
TEST(DampedLeastSquaresTest, MatchesEquationA14) {
  const TestLeg leg = test::SpotLikeLeg();
  auto kin = LegKinematics::Create(leg.chain);
  const DlsOptions o;
  DampedLeastSquares dls(o);
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> knee(-0.3, 0.3);
  int filtered = 0;
  for (int k = 0; k < 200; ++k) {
    const LegVector q = test::Vec({0.1, 0.3, knee(rng)});  // straight-ish: often singular region
    LegJacobian J;
    Vec3 r;
    kin->CalcFootJacobian(q, &r, &J);
    const DlsReport& rep = dls.Factorize(J);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Vec3 s = svd.singularValues();
    const Mat3 U = svd.matrixU();
    double lambda2 = 0.0;
    if (s[2] < o.epsilon) lambda2 = (1 - std::pow(s[2] / o.epsilon, 2)) * o.lambda_max * o.lambda_max;
    Mat3 M = J * J.transpose() + lambda2 * Mat3::Identity();
    for (int i = 0; i < 3; ++i) {
      if (s[i] < o.epsilon) {
        M += (1 - std::pow(s[i] / o.epsilon, 2)) * o.beta_max * o.beta_max * U.col(i) * U.col(i).transpose();
      }
    }
    const Vec3 b(0.3, -0.2, 0.5);
    const Vec3 expected = J.transpose() * M.inverse() * b;
    LegVector x;
    dls.Solve(b, &x);
    EXPECT_LT((x - expected).norm(), 1e-9 * (1.0 + expected.norm()));
    EXPECT_NEAR(rep.lambda * rep.lambda, lambda2, 1e-15);
    EXPECT_NEAR(rep.manipulability, std::sqrt((J * J.transpose()).determinant()), 1e-12);
    EXPECT_NEAR(rep.condition_number, s[0] / s[2], 1e-6 * s[0] / s[2]);
    filtered += rep.num_filtered > 0;
  }
  EXPECT_GT(filtered, 20);  // the filter branch was exercised
}

// Outside the singular region DLS is the exact inverse.
TEST(DampedLeastSquaresTest, ExactInverseAwayFromSingularity) {
  const TestLeg leg = test::SpotLikeLeg();
  auto kin = LegKinematics::Create(leg.chain);
  DampedLeastSquares dls;
  LegJacobian J;
  Vec3 r;
  kin->CalcFootJacobian(leg.nominal, &r, &J);
  const DlsReport& rep = dls.Factorize(J);
  EXPECT_GT(rep.sigma_min, dls.options().epsilon);
  EXPECT_EQ(rep.lambda, 0.0);
  EXPECT_EQ(rep.num_filtered, 0);
  const Vec3 v(0.4, -0.1, 0.7);
  LegVector qd;
  dls.Solve(v, &qd);
  const Eigen::Matrix3d Jsq = J;
  EXPECT_LT((qd - Jsq.inverse() * v).norm(), 1e-12);
}

// With lambda_max^2 + beta_max^2 >= epsilon^2 (the defaults), the gain along
// every singular direction is at most 1/epsilon: |qd| <= |v| / epsilon.
TEST(DampedLeastSquaresTest, GainBoundedByInverseEpsilon) {
  const DlsOptions o;
  ASSERT_GE(o.lambda_max * o.lambda_max + o.beta_max * o.beta_max, o.epsilon * o.epsilon);
  DampedLeastSquares dls(o), plain(DlsOptions::Undamped());
  double max_gain = 0.0, max_plain = 0.0;
  for (int k = 1; k <= 1000; ++k) {
    const double s = 1e-6 * std::pow(1e5, k / 1000.0);  // 1e-6 .. 0.1 m/rad
    LegJacobian J(3, 3);
    J << 0.5, 0, 0, 0, 0.3, 0, 0, 0, s;
    dls.Factorize(J);
    plain.Factorize(J);
    LegVector x, xp;
    dls.Solve(Vec3::UnitZ(), &x);
    plain.Solve(Vec3::UnitZ(), &xp);
    max_gain = std::max(max_gain, x.norm());
    max_plain = std::max(max_plain, xp.norm());
  }
  EXPECT_LE(max_gain, 1.0 / o.epsilon + 1e-9);
  EXPECT_GT(max_plain, 1e5);
}

// Two-joint leg: rank-2 Jacobian; in-plane velocities are tracked exactly,
// the out-of-plane part gets zero gain; measures ignore the structural zero.
TEST(DampedLeastSquaresTest, TwoJointLegUsesItsTwoSingularValues) {
  const TestLeg leg = test::PlanarLeg();
  const LegDifferentialIk dik = MakeDiffIk(leg);
  LegVector qd;
  const Vec3 v(0.3, 0.2, -0.4);  // y is out of plane
  const DifferentialIkReport rep = dik.Calc(leg.nominal, v, Vec3::Zero(), &qd, nullptr);
  ASSERT_EQ(qd.size(), 2);
  EXPECT_GT(rep.dls.sigma_min, 0.1);
  EXPECT_TRUE(std::isfinite(rep.dls.condition_number));
  EXPECT_NEAR(rep.velocity_error, 0.2, 1e-12);  // exactly the out-of-plane component
}

TEST(DifferentialIkTest, CalcFootMotionInSegmentZeroForPointFixedInSegment) {
  // A point fixed in S moves in I only through the segment's motion; its
  // relative velocity and acceleration must vanish.
  auto pose = [](double t) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = RotationFromEulerZyx(Vec3(0.4 * std::sin(2 * t), 0.3 * t, 0.7 * std::cos(t)));
    X.translation() = Vec3(0.5 * t, std::sin(t), 0.3 * t * t);
    return X;
  };
  const Vec3 r_SF(0.3, 0.2, -0.5);
  const double t = 0.7, h = 1e-4;
  auto world = [&](double tt) { return Vec3(pose(tt) * r_SF); };
  const Vec3 rd = (world(t + h) - world(t - h)) / (2 * h);
  const Vec3 rdd = (world(t + h) - 2 * world(t) + world(t - h)) / (h * h);
  // Segment twist and its rate from Euler angles (notation.md).
  const Vec3 th(0.4 * std::sin(2 * t), 0.3 * t, 0.7 * std::cos(t));
  const Vec3 thd(0.8 * std::cos(2 * t), 0.3, -0.7 * std::sin(t));
  const Vec3 thdd(-1.6 * std::sin(2 * t), 0.0, -0.7 * std::cos(t));
  const Mat3 R = RotationFromEulerZyx(th);
  SegmentMotion seg;
  seg.X_IS = pose(t);
  const Vec3 omega = EulerRateToOmegaBody(th) * thd;
  const Vec3 omegad = EulerRateToOmegaBody(th) * thdd + EulerRateToOmegaBodyDot(th, thd) * thd;
  const Vec3 rd_IS(0.5, std::cos(t), 0.6 * t), rdd_IS(0.0, -std::sin(t), 0.6);
  const Vec3 v = R.transpose() * rd_IS;
  seg.V_IS_S << omega, v;
  seg.A_IS_S << omegad, R.transpose() * rdd_IS - omega.cross(v);
  const FootMotionInSegment m = CalcFootMotionInSegment(seg, world(t), rd, rdd);
  EXPECT_LT((m.r_SF_S - r_SF).norm(), 1e-14);
  EXPECT_LT(m.v_SF_S.norm(), 1e-7);
  EXPECT_LT(m.a_SF_S.norm(), 1e-5);
  EXPECT_GT(rdd.norm(), 0.5);  // the segment really accelerates
}

// A smooth foot trajectory while the segment translates and rotates: the
// joint rates and accelerations from differential IK equal finite differences
// of the position IK along the trajectory. Dropping the omega terms of the
// world-to-segment conversion breaks the agreement by orders of magnitude.
TEST(DifferentialIkTest, MatchesFiniteDifferencesOfIkWithRotatingSegment) {
  for (const TestLeg& leg : {test::SpotLikeLeg(), test::HyqLikeHindLeg(), test::AnymalLikeLeg()}) {
    const LegIk ik = MakeIk(leg);
    const LegDifferentialIk dik = MakeDiffIk(leg);
    const LegKinematics& kin = ik.kinematics();
    // Segment: Euler angles and position as smooth functions of t.
    auto theta = [](double t) { return Vec3(0.3 * std::sin(1.3 * t), 0.2 * std::sin(0.9 * t + 0.4), 0.8 * t); };
    auto r_IS = [](double t) { return Vec3(0.5 * t, 0.1 * std::sin(2 * t), 0.5 + 0.05 * std::cos(3 * t)); };
    auto X_IS = [&](double t) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = RotationFromEulerZyx(theta(t));
      X.translation() = r_IS(t);
      return X;
    };
    // Foot in S: FK of a smooth joint path around nominal (so it is reachable).
    auto q_ref = [&](double t) {
      LegVector q = ik.nominal();
      q[0] += 0.15 * std::sin(2.1 * t);
      q[1] += 0.25 * std::sin(1.7 * t + 0.3);
      q[2] += 0.3 * std::sin(2.5 * t + 1.0);
      return q;
    };
    auto r_IF = [&](double t) { return Vec3(X_IS(t) * kin.CalcFootPosition(q_ref(t))); };
    auto ik_at = [&](double t) {
      LegVector q;
      const LegIkResult res = ik.Solve(X_IS(t).inverse() * r_IF(t), &q);
      EXPECT_TRUE(res.reached());
      return q;
    };
    const double h = 1e-4;
    double max_qd_err = 0, max_qdd_err = 0, naive_qd_err = 0, naive_qdd_err = 0;
    double no_coriolis_qdd_err = 0;
    for (int k = 0; k < 50; ++k) {
      const double t = 0.1 * k;
      // Segment twist and rate in S (notation.md conventions).
      const double e = 1e-5;
      const Vec3 th = theta(t), thd = (theta(t + e) - theta(t - e)) / (2 * e);
      const Vec3 thdd = (theta(t + e) - 2 * th + theta(t - e)) / (e * e);
      const Mat3 R = RotationFromEulerZyx(th);
      const Vec3 rd_IS = (r_IS(t + e) - r_IS(t - e)) / (2 * e);
      const Vec3 rdd_IS = (r_IS(t + e) - 2 * r_IS(t) + r_IS(t - e)) / (e * e);
      SegmentMotion seg;
      seg.X_IS = X_IS(t);
      const Vec3 omega = EulerRateToOmegaBody(th) * thd;
      const Vec3 v = R.transpose() * rd_IS;
      seg.V_IS_S << omega, v;
      seg.A_IS_S << EulerRateToOmegaBody(th) * thdd + EulerRateToOmegaBodyDot(th, thd) * thd,
          R.transpose() * rdd_IS - omega.cross(v);
      // World foot velocity and acceleration.
      const Vec3 rd_IF = (r_IF(t + h) - r_IF(t - h)) / (2 * h);
      const Vec3 rdd_IF = (r_IF(t + h) - 2 * r_IF(t) + r_IF(t - h)) / (h * h);

      const LegVector q = ik_at(t);
      LegVector qd, qdd;
      const DifferentialIkReport rep = dik.CalcFromWorld(q, seg, r_IF(t), rd_IF, rdd_IF, &qd, &qdd);
      ASSERT_EQ(rep.dls.lambda, 0.0);  // away from singularity: exact inverse
      const LegVector qm = ik_at(t - h), qp = ik_at(t + h);
      const LegVector qd_fd = (qp - qm) / (2 * h);
      const LegVector qdd_fd = (qp - 2 * q + qm) / (h * h);
      max_qd_err = std::max(max_qd_err, (qd - qd_fd).cwiseAbs().maxCoeff());
      max_qdd_err = std::max(max_qdd_err, (qdd - qdd_fd).cwiseAbs().maxCoeff());

      // The thesis shorthand: v_jee = v_ee - v_tj, no omega terms.
      const Vec3 v_naive = R.transpose() * (rd_IF - rd_IS);
      const Vec3 a_naive = R.transpose() * (rdd_IF - rdd_IS);
      LegVector qd_n, qdd_n;
      dik.Calc(q, v_naive, a_naive, &qd_n, &qdd_n);
      naive_qd_err = std::max(naive_qd_err, (qd_n - qd_fd).cwiseAbs().maxCoeff());
      naive_qdd_err = std::max(naive_qdd_err, (qdd_n - qdd_fd).cwiseAbs().maxCoeff());
      // Only the Coriolis term 2 omega x v_SF dropped.
      const FootMotionInSegment m = CalcFootMotionInSegment(seg, r_IF(t), rd_IF, rdd_IF);
      LegVector qd_c, qdd_c;
      dik.Calc(q, m.v_SF_S, m.a_SF_S + 2.0 * omega.cross(m.v_SF_S), &qd_c, &qdd_c);
      no_coriolis_qdd_err = std::max(no_coriolis_qdd_err, (qdd_c - qdd_fd).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(max_qd_err, 1e-6) << leg.name;
    EXPECT_LT(max_qdd_err, 1e-4) << leg.name;
    // The same checks would fail, by orders of magnitude, without the omega terms.
    EXPECT_GT(naive_qd_err, 1e5 * 1e-6) << leg.name;
    EXPECT_GT(naive_qdd_err, 1000 * 1e-4) << leg.name;
    EXPECT_GT(no_coriolis_qdd_err, 1000 * 1e-4) << leg.name;
    std::printf("[ measured ] %-14s max |qd - fd| = %.1e rad/s, max |qdd - fd| = %.1e rad/s^2; "
                "without omega terms max error %.2f rad/s, %.2f rad/s^2; without 2 omega x v %.2f rad/s^2\n",
                leg.name.c_str(), max_qd_err, max_qdd_err, naive_qd_err, naive_qdd_err,
                no_coriolis_qdd_err);
  }
}

// Eq. 3-10b: qdd from the bias term matches finite differences of DLS rates
// along a joint path (no segment motion).
TEST(DifferentialIkTest, AccelerationUsesJacobianRate) {
  const TestLeg leg = test::AnymalLikeLeg();
  const LegDifferentialIk dik = MakeDiffIk(leg);
  const LegKinematics& kin = dik.kinematics();
  auto q_of = [&](double t) {
    LegVector q = leg.nominal;
    q[0] += 0.2 * std::sin(3 * t);
    q[1] += 0.3 * std::cos(2 * t);
    q[2] += 0.4 * std::sin(2.5 * t);
    return q;
  };
  const double t = 0.4, h = 1e-5;
  const LegVector qd_true = (q_of(t + h) - q_of(t - h)) / (2 * h);
  const LegVector qdd_true = (q_of(t + h) - 2 * q_of(t) + q_of(t - h)) / (h * h);
  LegJacobian J;
  Vec3 r;
  kin.CalcFootJacobian(q_of(t), &r, &J);
  const Vec3 v = J * qd_true;
  const Vec3 a = J * qdd_true + kin.CalcFootBias(q_of(t), qd_true);
  LegVector qd, qdd;
  dik.Calc(q_of(t), v, a, &qd, &qdd);
  EXPECT_LT((qd - qd_true).norm(), 1e-9);
  EXPECT_LT((qdd - qdd_true).norm(), 1e-4);
  // Without the bias term the answer is visibly wrong.
  LegVector qdd_wrong;
  dik.Calc(q_of(t), v, J * qdd_true, &qd, &qdd_wrong);
  EXPECT_GT((qdd_wrong - qdd_true).norm(), 0.5);
}

}  // namespace
}  // namespace vertebra
