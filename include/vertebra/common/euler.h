// ZYX Euler angles theta = (roll, pitch, yaw) [rad]:
//   R_IB = Rz(yaw) * Ry(pitch) * Rx(roll)                       (Appendix A-1)
// and the maps from Euler rates thetad [rad/s] to angular velocity:
//   omega_IB_I = E_I(theta) * thetad,   omega_IB_B = E_B(theta) * thetad.
#pragma once

#include <array>

#include "vertebra/common/spatial.h"

namespace vertebra {

Mat3 RotationFromEulerZyx(const Vec3& theta);

// Inverse of RotationFromEulerZyx with pitch in [-pi/2, pi/2].
Vec3 EulerZyxFromRotation(const Mat3& R_IB);

// Columns are the world-frame axes of the roll, pitch and yaw rotations.
Mat3 EulerRateToOmegaWorld(const Vec3& theta);

// E_B = R_IB^T E_I.
Mat3 EulerRateToOmegaBody(const Vec3& theta);

// dR_IB/dtheta_k for k = roll, pitch, yaw.
std::array<Mat3, 3> RotationEulerDerivatives(const Vec3& theta);

// dE_B/dtheta_k for k = roll, pitch, yaw.
std::array<Mat3, 3> EulerRateToOmegaBodyDerivatives(const Vec3& theta);

// d/dt E_B(theta(t)) for a rate thetad.
Mat3 EulerRateToOmegaBodyDot(const Vec3& theta, const Vec3& thetad);

// R_IB, E_B and their derivatives with respect to the Euler angles from one
// set of sines and cosines (the same values as RotationFromEulerZyx,
// EulerRateToOmegaBody, EulerRateToOmegaBodyDerivatives and
// RotationEulerDerivatives), for code that needs several of them per call.
struct EulerZyxTerms {
  // with_rotation_derivatives: also fill dR (three 3x3 products).
  explicit EulerZyxTerms(const Vec3& theta, bool with_rotation_derivatives = true);
  double cr, sr, cp, sp;   // cos / sin of roll and pitch
  Mat3 R, E;               // R_IB, E_B
  std::array<Mat3, 3> dE;  // dE_B/dtheta_k (dE[2] = 0)
  std::array<Mat3, 3> dR;  // dR_IB/dtheta_k (if requested)
};

}  // namespace vertebra
