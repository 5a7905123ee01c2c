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

}  // namespace vertebra
