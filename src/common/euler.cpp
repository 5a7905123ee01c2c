#include "vertebra/common/euler.h"

#include <algorithm>
#include <cmath>

namespace vertebra {

Mat3 RotationFromEulerZyx(const Vec3& theta) {
  const double cr = std::cos(theta.x()), sr = std::sin(theta.x());
  const double cp = std::cos(theta.y()), sp = std::sin(theta.y());
  const double cy = std::cos(theta.z()), sy = std::sin(theta.z());
  Mat3 R;
  R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
       sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
       -sp, cp * sr, cp * cr;
  return R;
}

Vec3 EulerZyxFromRotation(const Mat3& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return Vec3(roll, pitch, yaw);
}

Mat3 EulerRateToOmegaWorld(const Vec3& theta) {
  const double cp = std::cos(theta.y()), sp = std::sin(theta.y());
  const double cy = std::cos(theta.z()), sy = std::sin(theta.z());
  Mat3 E;
  E << cy * cp, -sy, 0.0,
       sy * cp, cy, 0.0,
       -sp, 0.0, 1.0;
  return E;
}

Mat3 EulerRateToOmegaBody(const Vec3& theta) {
  const double cr = std::cos(theta.x()), sr = std::sin(theta.x());
  const double cp = std::cos(theta.y()), sp = std::sin(theta.y());
  Mat3 E;
  E << 1.0, 0.0, -sp,
       0.0, cr, sr * cp,
       0.0, -sr, cr * cp;
  return E;
}

std::array<Mat3, 3> RotationEulerDerivatives(const Vec3& theta) {
  // R = Rz Ry Rx; dR/droll = R [ex]x, dR/dpitch = Rz [ey]x Ry Rx, dR/dyaw = [ez]x R.
  const Mat3 R = RotationFromEulerZyx(theta);
  const Mat3 Rz = Eigen::AngleAxisd(theta.z(), Vec3::UnitZ()).toRotationMatrix();
  const Mat3 RyRx = Rz.transpose() * R;
  return {R * Skew(Vec3::UnitX()), Rz * Skew(Vec3::UnitY()) * RyRx, Skew(Vec3::UnitZ()) * R};
}

std::array<Mat3, 3> EulerRateToOmegaBodyDerivatives(const Vec3& theta) {
  const double cr = std::cos(theta.x()), sr = std::sin(theta.x());
  const double cp = std::cos(theta.y()), sp = std::sin(theta.y());
  Mat3 d_roll, d_pitch;
  d_roll << 0.0, 0.0, 0.0,
            0.0, -sr, cr * cp,
            0.0, -cr, -sr * cp;
  d_pitch << 0.0, 0.0, -cp,
             0.0, 0.0, -sr * sp,
             0.0, 0.0, -cr * sp;
  return {d_roll, d_pitch, Mat3::Zero()};
}

Mat3 EulerRateToOmegaBodyDot(const Vec3& theta, const Vec3& thetad) {
  const auto d = EulerRateToOmegaBodyDerivatives(theta);
  return d[0] * thetad.x() + d[1] * thetad.y();
}

EulerZyxTerms::EulerZyxTerms(const Vec3& th, bool with_rotation_derivatives) {
  cr = std::cos(th.x()), sr = std::sin(th.x());
  cp = std::cos(th.y()), sp = std::sin(th.y());
  const double cy = std::cos(th.z()), sy = std::sin(th.z());
  R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
       sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
       -sp, cp * sr, cp * cr;
  E << 1.0, 0.0, -sp,
       0.0, cr, sr * cp,
       0.0, -sr, cr * cp;
  dE[0] << 0.0, 0.0, 0.0,
           0.0, -sr, cr * cp,
           0.0, -cr, -sr * cp;
  dE[1] << 0.0, 0.0, -cp,
           0.0, 0.0, -sr * sp,
           0.0, 0.0, -cr * sp;
  dE[2].setZero();
  if (!with_rotation_derivatives) return;
  // R = Rz Ry Rx: dR/droll = R [ex]x, dR/dpitch = Rz [ey]x Rz^T R = [Rz ey]x R,
  // dR/dyaw = [ez]x R.
  dR[0] = R * Skew(Vec3::UnitX());
  dR[1] = Skew(Vec3(-sy, cy, 0.0)) * R;
  dR[2] = Skew(Vec3::UnitZ()) * R;
}

}  // namespace vertebra
