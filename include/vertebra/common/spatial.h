// Spatial (6-D) algebra, angular part first (see notation.md).
// Motion vectors m = (omega; v), force vectors f = (tau; f), both in Plücker
// coordinates referred to the origin of the frame they are expressed in.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vertebra {

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat36 = Eigen::Matrix<double, 3, 6>;

// [a]x, so that Skew(a) * b == a.cross(b).
inline Mat3 Skew(const Vec3& a) {
  Mat3 s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

// Motion cross product m x m2 == CrossMotion(m) * m2.
inline Mat6 CrossMotion(const Vec6& m) {
  Mat6 x = Mat6::Zero();
  x.topLeftCorner<3, 3>() = Skew(m.head<3>());
  x.bottomRightCorner<3, 3>() = Skew(m.head<3>());
  x.bottomLeftCorner<3, 3>() = Skew(m.tail<3>());
  return x;
}

// Force cross product m x* f == CrossForce(m) * f == -CrossMotion(m)^T * f.
inline Mat6 CrossForce(const Vec6& m) {
  Mat6 x = Mat6::Zero();
  x.topLeftCorner<3, 3>() = Skew(m.head<3>());
  x.bottomRightCorner<3, 3>() = Skew(m.head<3>());
  x.topRightCorner<3, 3>() = Skew(m.tail<3>());
  return x;
}

inline Vec6 CrossMotionTimes(const Vec6& m, const Vec6& m2) {
  Vec6 r;
  r.head<3>() = m.head<3>().cross(m2.head<3>());
  r.tail<3>() = m.head<3>().cross(m2.tail<3>()) + m.tail<3>().cross(m2.head<3>());
  return r;
}

inline Vec6 CrossForceTimes(const Vec6& m, const Vec6& f) {
  Vec6 r;
  r.head<3>() = m.head<3>().cross(f.head<3>()) + m.tail<3>().cross(f.tail<3>());
  r.tail<3>() = m.head<3>().cross(f.tail<3>());
  return r;
}

// d(m x* f)/dm for fixed f: (m x* f) == CrossForceJacobianWrtMotion(f) * m.
inline Mat6 CrossForceJacobianWrtMotion(const Vec6& f) {
  Mat6 x = Mat6::Zero();
  x.topLeftCorner<3, 3>() = -Skew(f.head<3>());
  x.topRightCorner<3, 3>() = -Skew(f.tail<3>());
  x.bottomLeftCorner<3, 3>() = -Skew(f.tail<3>());
  return x;
}

// Spatial inertia about the frame origin, in that frame's coordinates:
//   [ Ibar_c + m [c]x [c]x^T   m [c]x ]
//   [ m [c]x^T                 m 1    ]
// with mass m [kg], CoM c [m] and rotational inertia about the CoM Ibar_c [kg m^2].
inline Mat6 SpatialInertia(double mass, const Vec3& com, const Mat3& inertia_com) {
  const Mat3 cx = Skew(com);
  Mat6 I;
  I.topLeftCorner<3, 3>() = inertia_com + mass * cx * cx.transpose();
  I.topRightCorner<3, 3>() = mass * cx;
  I.bottomLeftCorner<3, 3>() = mass * cx.transpose();
  I.bottomRightCorner<3, 3>() = mass * Mat3::Identity();
  return I;
}

// Adjoint of a pose X_AB = (R_AB, r_AB_A): maps a motion vector in B
// coordinates to A coordinates: m_A = MotionTransform(R_AB, r_AB) * m_B.
inline Mat6 MotionTransform(const Mat3& R_AB, const Vec3& r_AB) {
  Mat6 X = Mat6::Zero();
  X.topLeftCorner<3, 3>() = R_AB;
  X.bottomRightCorner<3, 3>() = R_AB;
  X.bottomLeftCorner<3, 3>() = Skew(r_AB) * R_AB;
  return X;
}

// Maps a force vector in B coordinates to A coordinates.
inline Mat6 ForceTransform(const Mat3& R_AB, const Vec3& r_AB) {
  Mat6 X = Mat6::Zero();
  X.topLeftCorner<3, 3>() = R_AB;
  X.bottomRightCorner<3, 3>() = R_AB;
  X.topRightCorner<3, 3>() = Skew(r_AB) * R_AB;
  return X;
}

// Spatial inertia I_B (in B) re-expressed in A for pose X_AB:
// I_A = X*_AB I_B X_BA.
inline Mat6 TransformInertia(const Mat3& R_AB, const Vec3& r_AB, const Mat6& I_B) {
  const Mat6 Xf = ForceTransform(R_AB, r_AB);
  return Xf * I_B * Xf.transpose();
}

}  // namespace vertebra
