// ZYX Euler-angle maps (include/vertebra/common/euler.h): the derivative
// forms against central differences, and EulerZyxTerms against the single
// functions it fuses.
#include "vertebra/common/euler.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace vertebra {
namespace {

Vec3 RandomAngles(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return Vec3(M_PI * u(rng), 0.45 * M_PI * u(rng), M_PI * u(rng));
}

TEST(EulerTest, DerivativesMatchCentralDifferences) {
  std::mt19937 rng(11);
  const double h = 1e-6;
  double max_dR = 0.0, max_dE = 0.0, max_Edot = 0.0;
  for (int i = 0; i < 200; ++i) {
    const Vec3 th = RandomAngles(rng);
    const std::array<Mat3, 3> dR = RotationEulerDerivatives(th);
    const std::array<Mat3, 3> dE = EulerRateToOmegaBodyDerivatives(th);
    for (int k = 0; k < 3; ++k) {
      Vec3 d = Vec3::Zero();
      d[k] = h;
      const Mat3 fd_R = (RotationFromEulerZyx(th + d) - RotationFromEulerZyx(th - d)) / (2 * h);
      const Mat3 fd_E = (EulerRateToOmegaBody(th + d) - EulerRateToOmegaBody(th - d)) / (2 * h);
      max_dR = std::max(max_dR, (fd_R - dR[k]).cwiseAbs().maxCoeff());
      max_dE = std::max(max_dE, (fd_E - dE[k]).cwiseAbs().maxCoeff());
    }
    const Vec3 thd = 2.0 * RandomAngles(rng);
    const Mat3 fd_Edot =
        (EulerRateToOmegaBody(th + h * thd) - EulerRateToOmegaBody(th - h * thd)) / (2 * h);
    max_Edot = std::max(max_Edot, (fd_Edot - EulerRateToOmegaBodyDot(th, thd)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(max_dR, 1e-8);
  EXPECT_LT(max_dE, 1e-8);
  EXPECT_LT(max_Edot, 1e-8);
}

TEST(EulerTest, FusedTermsEqualTheSingleFunctions) {
  std::mt19937 rng(12);
  for (int i = 0; i < 200; ++i) {
    const Vec3 th = RandomAngles(rng);
    const EulerZyxTerms et(th);
    EXPECT_LT((et.R - RotationFromEulerZyx(th)).norm(), 1e-15);
    EXPECT_LT((et.E - EulerRateToOmegaBody(th)).norm(), 1e-15);
    const std::array<Mat3, 3> dR = RotationEulerDerivatives(th);
    const std::array<Mat3, 3> dE = EulerRateToOmegaBodyDerivatives(th);
    for (int k = 0; k < 3; ++k) {
      EXPECT_LT((et.dR[k] - dR[k]).norm(), 1e-14) << k;
      EXPECT_LT((et.dE[k] - dE[k]).norm(), 1e-15) << k;
    }
    EXPECT_EQ(et.cr, std::cos(th.x()));
    EXPECT_EQ(et.sp, std::sin(th.y()));
  }
}

}  // namespace
}  // namespace vertebra
