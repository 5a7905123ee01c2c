// Smoothed edges for terrains. A step of unit height at z = 0 is replaced by the quintic
// smoothstep S(u) = 10u^3 - 15u^4 + 6u^5, u = z / w + 1/2 clamped to [0, 1], i.e. the rise
// happens over z in [-w/2, w/2] (width w [m], centred on the nominal edge). S is C2, so a
// terrain built from it has a continuous gradient and Hessian. SmoothRamp is the integral
// of SmoothStep: a C3 max(0, z) whose kink is rounded over the same width.
#pragma once

namespace vertebra {

struct SmoothValue {
  double v = 0.0;    // value
  double d = 0.0;    // d/dz
  double dd = 0.0;   // d2/dz2
};

// 0 for z <= -w/2, 1 for z >= w/2.  @pre w > 0.
inline SmoothValue SmoothStep(double z, double w) {
  double u = z / w + 0.5;
  if (u <= 0.0) return {0.0, 0.0, 0.0};
  if (u >= 1.0) return {1.0, 0.0, 0.0};
  const double u2 = u * u;
  return {u2 * u * (10.0 - 15.0 * u + 6.0 * u2), 30.0 * u2 * (1.0 - u) * (1.0 - u) / w,
          60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (w * w)};
}

// 0 for z <= -w/2, z for z >= w/2, C3 in between (derivative is SmoothStep).  @pre w > 0.
inline SmoothValue SmoothRamp(double z, double w) {
  const double u = z / w + 0.5;
  if (u <= 0.0) return {0.0, 0.0, 0.0};
  if (u >= 1.0) return {z, 1.0, 0.0};
  const double u2 = u * u, u4 = u2 * u2;
  const SmoothValue s = SmoothStep(z, w);
  return {w * (u4 * u2 - 3.0 * u4 * u + 2.5 * u4), s.v, s.d};
}

}  // namespace vertebra
