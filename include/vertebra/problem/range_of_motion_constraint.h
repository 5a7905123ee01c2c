// Range of motion, Eq. (4-5)/(4-6): the foot, expressed in the frame S of the
// torso segment that carries its leg, stays inside its box:
//
//   r_SF_S = R_BS(phi)^T ( R_IB(theta)^T (p - r_IB) - r_BS(phi) )
//   c = [ (r_SF_S - center) - half ;  -(r_SF_S - center) - half ] / 0.1 m  <= 0
//
// Six inequality rows. Blocks: base position and Euler nodes, torso nodes (if
// the trajectory has torso joints; otherwise the torso is at its nominal
// posture), the foot's blocks at t. The kinematics and its derivatives are
// FootInSegment's (foot_in_segment.h).
#pragma once

#include "vertebra/model/robot_model.h"
#include "vertebra/problem/constraint.h"
#include "vertebra/problem/foot_in_segment.h"
#include "vertebra/problem/trajectory.h"

namespace vertebra {

class RangeOfMotionConstraint final : public Constraint {
 public:
  static constexpr double kScale = 0.1;  // [m] per residual unit
  RangeOfMotionConstraint(const RobotModel& model, int foot, Trajectory* trajectory, double t);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  RomBox box_;
  FootInSegment kin_;
};

}  // namespace vertebra
