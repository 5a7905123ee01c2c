#include "vertebra/terrain/analytic_terrains.h"

#include <cmath>

#include "vertebra/terrain/smooth_step.h"

namespace vertebra {
namespace {

// Height profile depending on x only: h = a * f(x).
HeightDerivatives AlongX(double h, double dh, double ddh) {
  HeightDerivatives d;
  d.h = h;
  d.grad = Vec2(dh, 0.0);
  d.hess << ddh, 0.0, 0.0, 0.0;
  return d;
}

// Indicator of [a, b] smoothed at both ends.
SmoothValue Window(double x, double a, double b, double w) {
  const SmoothValue s0 = SmoothStep(x - a, w), s1 = SmoothStep(x - b, w);
  return {s0.v - s1.v, s0.d - s1.d, s0.dd - s1.dd};
}

}  // namespace

HeightDerivatives FlatTerrain::CalcHeightDerivatives(double, double) const {
  return AlongX(p_.height, 0.0, 0.0);
}

HeightDerivatives BlockTerrain::CalcHeightDerivatives(double x, double) const {
  const SmoothValue w = Window(x, p_.start, p_.start + p_.length, p_.smoothing);
  return AlongX(p_.height * w.v, p_.height * w.d, p_.height * w.dd);
}

HeightDerivatives StairsTerrain::CalcHeightDerivatives(double x, double) const {
  double h = 0.0, dh = 0.0, ddh = 0.0;
  const int n = static_cast<int>(std::lround(p_.num_steps));
  for (int k = 0; k < n; ++k) {
    const SmoothValue s = SmoothStep(x - (p_.start + k * p_.step_length), p_.smoothing);
    h += s.v;
    dh += s.d;
    ddh += s.dd;
  }
  return AlongX(p_.step_height * h, p_.step_height * dh, p_.step_height * ddh);
}

HeightDerivatives GapTerrain::CalcHeightDerivatives(double x, double) const {
  const SmoothValue w = Window(x, p_.start, p_.start + p_.width, p_.smoothing);
  return AlongX(-p_.depth * w.v, -p_.depth * w.d, -p_.depth * w.dd);
}

HeightDerivatives SlopeTerrain::CalcHeightDerivatives(double x, double) const {
  const double g = std::tan(p_.angle);
  const SmoothValue r0 = SmoothRamp(x - p_.start, p_.smoothing);
  const SmoothValue r1 = SmoothRamp(x - (p_.start + p_.length), p_.smoothing);
  return AlongX(g * (r0.v - r1.v), g * (r0.d - r1.d), g * (r0.dd - r1.dd));
}

HeightDerivatives ChimneyTerrain::CalcHeightDerivatives(double x, double y) const {
  // h = W(x) * V(y), W the smoothed x window, V the two walls.
  const double g = std::tan(p_.angle);
  const SmoothValue W = Window(x, p_.start, p_.start + p_.length, p_.smoothing);
  const SmoothValue left = SmoothRamp(y - p_.half_width, p_.smoothing);
  const SmoothValue right = SmoothRamp(-y - p_.half_width, p_.smoothing);
  const double V = g * (left.v + right.v);
  const double dV = g * (left.d - right.d);
  const double ddV = g * (left.dd + right.dd);
  HeightDerivatives d;
  d.h = W.v * V;
  d.grad = Vec2(W.d * V, W.v * dV);
  d.hess << W.dd * V, W.d * dV, W.d * dV, W.v * ddV;
  return d;
}

}  // namespace vertebra
