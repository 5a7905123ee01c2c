// Contact force of a stance foot at one time (Eq. 4-2), along the terrain
// normal n(p_x, p_y), with f_t = f - (f.n) n the tangential part:
//   unilateral  c = -f.n / (m g)                                  <= 0
//   friction    c = (sqrt(|f_t|^2 + eps^2) - mu f.n) / (m g)      <= 0
//               (the exact cone |f_t| <= mu f.n, smoothed at its apex with
//               eps = 1 N, and conservative: it implies |f_t| < mu f.n)
//   max normal  c = (f.n - f_max) / (m g)                         <= 0
// f is the force at t or, with rate_time = tau != 0, its first-order prediction
// f(t) + tau fd(t) at t + tau: at a touch-down (tau > 0) or lift-off (tau < 0) node,
// whose force is fixed at zero, this keeps the force ramp inside the cone.
// Blocks: the force spline's blocks at t (on `side` of a phase boundary) and the
// foot's stance block.
#pragma once

#include "vertebra/problem/constraint.h"
#include "vertebra/problem/trajectory.h"
#include "vertebra/terrain/terrain.h"

namespace vertebra {

class ContactForceConstraint final : public Constraint {
 public:
  enum class Kind { kUnilateral, kFriction, kMaxNormal };
  // weight = m g [N]; mu [-]; max_normal_force [N].
  ContactForceConstraint(Kind kind, const Terrain& terrain, double weight, double mu, double max_normal_force,
                         Trajectory* trajectory, int foot, double t, Side side = Side::kAfter,
                         double rate_time = 0.0);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  Kind kind_;
  const Terrain& terrain_;
  double inv_weight_, mu_, f_max_, rate_time_;
  PhaseSample foot_, force_;
};

}  // namespace vertebra
