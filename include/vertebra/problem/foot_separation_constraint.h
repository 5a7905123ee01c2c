// Front and hind feet on one side must not cross (thesis section 7-3): along
// the robot's forward direction u (unit, horizontal, from the hind to the
// front nominal foot in B, turned by the base yaw psi),
//   c = (d_min - u(psi) . (p_front - p_hind)) / 0.01 m <= 0.
#pragma once

#include "vertebra/problem/constraint.h"
#include "vertebra/problem/trajectory.h"

namespace vertebra {

class FootSeparationConstraint final : public Constraint {
 public:
  static constexpr double kScale = 0.01;
  // forward_B: horizontal unit vector in B. front/hind: foot indices.
  FootSeparationConstraint(const Eigen::Vector2d& forward_B, double d_min, int front, int hind,
                           Trajectory* trajectory, double t);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  Eigen::Vector2d forward_;
  double d_min_;
  NodeSample eul_;
  PhaseSample front_, hind_;
};

}  // namespace vertebra
