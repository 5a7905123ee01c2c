// Near-singular straight-leg trajectory (Section 6-1, Fig. 6-1/6-2): the foot
// of a Spot-like leg moves away from the hip along a fixed direction until the
// leg is within 1 um of full extension. The plain inverse (Eq. 3-10a with J^-1)
// blows up; damped least squares with filtering (Eq. A-14) stays bounded and
// tracks exactly while sigma_min >= epsilon.
#include <cstdio>

#include <gtest/gtest.h>

#include "support/test_legs.h"
#include "vertebra/ik/differential_ik.h"
#include "vertebra/ik/leg_ik.h"

namespace vertebra {
namespace {

TEST(SingularityTest, StraightLegTrajectoryPlainInverseBlowsUpDlsStaysBounded) {
  test::TestLeg leg = test::SpotLikeLeg();
  leg.limits[2].upper = 0.5;  // let the knee straighten (the real limit stops at -0.255)
  auto ik = LegIk::Create(leg.chain, leg.nominal, leg.limits);
  ASSERT_TRUE(ik.ok());
  const DlsOptions dls_options;  // epsilon 0.04 m/rad, lambda_max 0.01, beta_max 0.04
  auto dls = LegDifferentialIk::Create(leg.chain, dls_options);
  auto plain = LegDifferentialIk::Create(leg.chain, DlsOptions::Undamped());
  ASSERT_TRUE(dls.ok() && plain.ok());
  const LegKinematics& kin = ik->kinematics();

  // HAA = 0: the leg plane. The foot moves radially from the HFE axis.
  const LegIk::PlanarGeometry& pg = ik->planar_geometry();
  const double reach = pg.l1 + pg.l2;  // [m] full extension in the plane
  const Vec3 hfe_S = leg.chain.joints[0].X_prev_joint * pg.c;  // HFE origin in S at HAA = 0
  const double psi = 0.1;                                      // [rad] direction from vertical
  const Vec3 dir(std::sin(psi), 0.0, -std::cos(psi));          // in S (plane normal is y)
  const Vec3 along(std::cos(psi), 0.0, std::sin(psi));         // in-plane, normal to dir
  const double speed = 0.5;                                    // [m/s] along dir
  const double side_speed = 0.2;                               // [m/s] along `along`
  const Vec3 v = speed * dir + side_speed * along;

  const int N = 4001;
  const double d_start = 0.45, d_end = reach - 1e-6;
  double plain_max = 0.0, dls_max = 0.0, exact_err_max = 0.0, side_err_max = 0.0;
  double fd_err_max = 0.0, sigma_min_seen = 1e9;
  int exact_samples = 0, filtered_samples = 0;
  LegVector q, qd_plain, qd_dls, q_prev, q_next;
  for (int k = 0; k < N; ++k) {
    const double d = d_start + (d_end - d_start) * k / (N - 1);
    const Vec3 p = hfe_S + d * dir;
    const LegIkResult res = ik->Solve(p, &q);
    ASSERT_TRUE(res.reached()) << "d = " << d;
    [[maybe_unused]] const DifferentialIkReport rp = plain->Calc(q, v, Vec3::Zero(), &qd_plain, nullptr);
    const DifferentialIkReport rd = dls->Calc(q, v, Vec3::Zero(), &qd_dls, nullptr);
    ASSERT_TRUE(qd_dls.allFinite() && qd_plain.allFinite());
    plain_max = std::max(plain_max, qd_plain.cwiseAbs().maxCoeff());
    dls_max = std::max(dls_max, qd_dls.cwiseAbs().maxCoeff());
    sigma_min_seen = std::min(sigma_min_seen, rd.dls.sigma_min);
    if (rd.dls.sigma_min >= dls_options.epsilon) {
      ++exact_samples;
      exact_err_max = std::max(exact_err_max, rd.velocity_error);
    } else {
      ++filtered_samples;
      // The component along the non-singular in-plane direction is still tracked.
      LegJacobian J;
      Vec3 r;
      kin.CalcFootJacobian(q, &r, &J);
      side_err_max = std::max(side_err_max, std::abs(along.dot(J * qd_dls - v)) / side_speed);
    }
    // The plain inverse is the true rate of the IK solution (finite
    // differences along the path), so the blow-up is real, not an artefact.
    // Checked next to the singularity (56 um from full extension).
    if (k == N - 2) {
      const double h = 1e-8;
      ik->Solve(p - h * v, &q_prev);
      ik->Solve(p + h * v, &q_next);
      fd_err_max = ((q_next - q_prev) / (2 * h) - qd_plain).cwiseAbs().maxCoeff() /
                   qd_plain.cwiseAbs().maxCoeff();
      std::printf("[ measured ] 56 um from extension: plain |qd| = %.1f rad/s, DLS |qd| = %.2f rad/s\n",
                  qd_plain.cwiseAbs().maxCoeff(), qd_dls.cwiseAbs().maxCoeff());
    }
  }
  std::printf("[ measured ] sigma_min down to %.2e m/rad; plain inverse max |qd| = %.1f rad/s; "
              "DLS max |qd| = %.2f rad/s (bound |v|/eps = %.2f); exact samples %d (max err %.1e m/s), "
              "filtered %d (side-direction rel. err <= %.3f); FD check rel. err %.1e\n",
              sigma_min_seen, plain_max, dls_max, v.norm() / dls_options.epsilon, exact_samples,
              exact_err_max, filtered_samples, side_err_max, fd_err_max);
  EXPECT_LT(sigma_min_seen, 1e-3);
  EXPECT_GT(plain_max, 300.0);                             // plain inverse blows up
  EXPECT_LT(dls_max, 14.0);                                // DLS stays bounded
  EXPECT_LE(dls_max, v.norm() / dls_options.epsilon + 1e-9);
  EXPECT_GT(exact_samples, 3500);
  EXPECT_LT(exact_err_max, 1e-12);                         // exact away from the singularity
  EXPECT_GT(filtered_samples, 20);
  EXPECT_LT(side_err_max, 0.05);                           // non-singular direction still tracked
  EXPECT_LT(fd_err_max, 1e-4);                             // relative
}

}  // namespace
}  // namespace vertebra
