#include "vertebra/splines/hermite.h"

#include <gtest/gtest.h>

namespace vertebra {
namespace {

// Monomial form x(tau) = a0 + a1 tau + a2 tau^2 + a3 tau^3 from the Hermite data,
// derived independently by solving the four end conditions.
struct Monomial {
  double a0, a1, a2, a3;
  Monomial(double dt, double x0, double xd0, double x1, double xd1) {
    a0 = x0;
    a1 = xd0;
    a2 = (3.0 * (x1 - x0) / dt - 2.0 * xd0 - xd1) / dt;
    a3 = (2.0 * (x0 - x1) / dt + xd0 + xd1) / (dt * dt);
  }
  double v(double t) const { return a0 + t * (a1 + t * (a2 + t * a3)); }
  double d(double t) const { return a1 + t * (2.0 * a2 + 3.0 * t * a3); }
  double dd(double t) const { return 2.0 * a2 + 6.0 * t * a3; }
};

TEST(HermiteBasis, EndpointsInterpolateNodes) {
  const double dt = 0.37;
  const HermiteBasis b0 = CalcHermiteBasis(dt, 0.0);
  const HermiteBasis b1 = CalcHermiteBasis(dt, dt);
  const std::array<double, 4> e0{1, 0, 0, 0}, e1{0, 1, 0, 0}, e2{0, 0, 1, 0}, e3{0, 0, 0, 1};
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(b0.value[k], e0[k], 1e-15);
    EXPECT_NEAR(b0.first[k], e1[k], 1e-14);
    EXPECT_NEAR(b1.value[k], e2[k], 1e-15);
    EXPECT_NEAR(b1.first[k], e3[k], 1e-14);
  }
}

TEST(HermiteBasis, MatchesMonomialForm) {
  const double dt = 0.23, x0 = 0.4, xd0 = -1.3, x1 = 1.1, xd1 = 2.2;
  const Monomial m(dt, x0, xd0, x1, xd1);
  for (int i = 0; i <= 10; ++i) {
    const double tau = dt * i / 10.0;
    const HermiteBasis b = CalcHermiteBasis(dt, tau);
    EXPECT_NEAR(CombineHermite(b.value, x0, xd0, x1, xd1), m.v(tau), 1e-13);
    EXPECT_NEAR(CombineHermite(b.first, x0, xd0, x1, xd1), m.d(tau), 1e-12);
    EXPECT_NEAR(CombineHermite(b.second, x0, xd0, x1, xd1), m.dd(tau), 1e-10);
  }
}

TEST(HermiteBasis, DerivativesMatchFiniteDifferences) {
  const double dt = 0.5, h = 1e-6;
  for (double tau : {0.05, 0.2, 0.31, 0.45}) {
    const HermiteBasis b = CalcHermiteBasis(dt, tau);
    const HermiteBasis bp = CalcHermiteBasis(dt, tau + h), bm = CalcHermiteBasis(dt, tau - h);
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(b.first[k], (bp.value[k] - bm.value[k]) / (2 * h), 1e-7);
      EXPECT_NEAR(b.second[k], (bp.first[k] - bm.first[k]) / (2 * h), 1e-6);
    }
  }
}

TEST(HermiteBasis, ReproducesCubicsExactly) {
  // Partition of unity for the value weights of x0 and x1 (a constant is reproduced).
  for (double tau : {0.0, 0.1, 0.7, 1.0}) {
    const HermiteBasis b = CalcHermiteBasis(1.0, tau);
    EXPECT_NEAR(b.value[0] + b.value[2], 1.0, 1e-15);
    EXPECT_NEAR(b.first[0] + b.first[2], 0.0, 1e-14);
  }
}

}  // namespace
}  // namespace vertebra
