// Terrain: the ground surface z = h(x, y) in frame I, with the derivatives the contact
// constraints need (foot on the ground, unilateral force along the normal n, friction
// cone around n; thesis Eq. (4-2)).
//
// Conventions: (x, y, h) in [m] in frame I (z up). grad = (dh/dx, dh/dy) [-],
// hess = d2h / d(x, y)2 [1/m] (symmetric). The unit normal points up, away from the
// ground:  n = (-dh/dx, -dh/dy, 1) / sqrt(1 + |grad|^2).
// Terrains with edges (block, stairs, gap) are smoothed over a documented width so that
// h is C2 and gradients exist everywhere (analytic_terrains.h).
// All evaluation functions are const, thread-safe and allocation-free.
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

#include "vertebra/common/spatial.h"

namespace vertebra {

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;
using Mat32 = Eigen::Matrix<double, 3, 2>;

struct HeightDerivatives {
  double h = 0.0;              // height [m]
  Vec2 grad = Vec2::Zero();    // (dh/dx, dh/dy) [-]
  Mat2 hess = Mat2::Zero();    // [[h_xx, h_xy], [h_xy, h_yy]] [1/m]
};

class Terrain {
 public:
  virtual ~Terrain() = default;

  // Height and its first and second derivatives at (x, y) [m].
  virtual HeightDerivatives CalcHeightDerivatives(double x, double y) const = 0;
  // Factory name ("flat", "block", ..., "height_map").
  virtual std::string name() const = 0;

  double Height(double x, double y) const { return CalcHeightDerivatives(x, y).h; }
  Vec2 Gradient(double x, double y) const { return CalcHeightDerivatives(x, y).grad; }
  Mat2 Hessian(double x, double y) const { return CalcHeightDerivatives(x, y).hess; }

  // Unit normal n(x, y) in I, and its Jacobian dn / d(x, y) [1/m] (3 x 2).
  Vec3 Normal(double x, double y) const;
  Mat32 NormalJacobian(double x, double y) const;
  // Both from one evaluation; either output may be null.
  void CalcNormal(double x, double y, Vec3* n, Mat32* dn_dxy) const;
  // The same from already computed height derivatives.
  static void CalcNormalFromDerivatives(const HeightDerivatives& d, Vec3* n, Mat32* dn_dxy);

  // Friction coefficient mu [-] of this terrain if it sets one; otherwise the caller uses
  // the robot's default (role file friction_coefficient).
  const std::optional<double>& friction_coefficient() const { return friction_; }
  void set_friction_coefficient(std::optional<double> mu) { friction_ = mu; }

 private:
  std::optional<double> friction_;
};

}  // namespace vertebra
