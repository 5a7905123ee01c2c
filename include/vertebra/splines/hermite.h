// Cubic Hermite basis of one spline piece (direct collocation, thesis Sec. 2-5-1,
// Eq. ).
//
// A piece of duration dt [s] is defined by its end nodes: value x0 and derivative
// xd0 at local time tau = 0, value x1 and derivative xd1 at tau = dt. With s = tau/dt
//
//   x(tau) = h00(s) x0 + dt h10(s) xd0 + h01(s) x1 + dt h11(s) xd1
//   h00 = 2s^3 - 3s^2 + 1,  h10 = s^3 - 2s^2 + s,  h01 = -2s^3 + 3s^2,  h11 = s^3 - s^2.
//
// HermiteBasis stores the four scalar weights of (x0, xd0, x1, xd1) -- always in this
// order -- for the value, first and second derivative wrt tau. Units: a value weight
// multiplies x [unit of x] or xd [unit of x / s]; the weights of xd carry a factor [s].
// Because x is linear in the node parameters, the Jacobian of x wrt node parameter
// block k is (weight of k) * identity; a Ceres residual uses these weights directly.
#pragma once

#include <array>

namespace vertebra {

// Index of a node quantity in HermiteBasis arrays.
enum HermiteSlot : int { kHermiteX0 = 0, kHermiteXd0 = 1, kHermiteX1 = 2, kHermiteXd1 = 3 };

struct HermiteBasis {
  std::array<double, 4> value;   // weights for x(tau)
  std::array<double, 4> first;   // weights for dx/dtau       [1/s]
  std::array<double, 4> second;  // weights for d2x/dtau2     [1/s^2]
};

// Basis at local time tau [s] of a piece of duration dt [s].
// @pre dt > 0. tau is not clamped (the polynomial extrapolates outside [0, dt]).
HermiteBasis CalcHermiteBasis(double dt, double tau);

// sum_k w[k] * a_k for the four node quantities (x0, xd0, x1, xd1); works for any
// type with scalar multiplication (double, Eigen fixed vectors, Eigen maps).
template <typename T>
inline auto CombineHermite(const std::array<double, 4>& w, const T& x0, const T& xd0,
                           const T& x1, const T& xd1) {
  return w[0] * x0 + w[1] * xd0 + w[2] * x1 + w[3] * xd1;
}

}  // namespace vertebra
