// Leg joint velocity limits at one time. With r = r_SF_S and v = v_SF_S, the
// foot velocity relative to its segment S in S (foot_in_segment.h, with the
// omega x r terms of the base and of the segment), q = IK(r) and
//   qd = J(q)^-1 v                                             [rad/s]
// per joint i with a finite URDF velocity (times joint_limits.velocity_scale):
//   c = (qd_i - qd_max,i) / s,  (-qd_i - qd_max,i) / s  <= 0,   s = 1 rad/s.
// Jacobian: from J qd = v, dJ qd + J dqd = dv, and dJ qd = M dq with
// M = d(J qd)/dq at fixed qd (leg_chain.h: column k = sum_i qd_i a_min(i,k) x col_max(i,k)),
//   dqd/dx = J^-1 (dv/dx - M J^-1 dr/dx)
// (beyond the reach bounds J^-1 P in place of the second J^-1, leg_joint_model.h).
// Blocks: base position and Euler nodes, torso nodes, the foot's blocks at t.
#pragma once

#include <memory>
#include <vector>

#include "vertebra/problem/constraint.h"
#include "vertebra/problem/foot_in_segment.h"
#include "vertebra/problem/leg_joint_model.h"

namespace vertebra {

class LegJointVelocityConstraint final : public Constraint {
 public:
  static constexpr double kScale = 1.0;  // [rad/s] per residual unit
  // Returns null when no leg joint has a finite velocity limit.
  static std::unique_ptr<LegJointVelocityConstraint> Make(const RobotModel& model,
                                                          std::shared_ptr<const LegJointModel> leg,
                                                          Trajectory* trajectory, double t);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  // Whether the foot is inside the leg's workspace at these parameters (the IK
  // reaches it and J is invertible: the Jacobian above is then exact).
  bool InsideWorkspace(double const* const* parameters) const;

 private:
  LegJointVelocityConstraint(const RobotModel& model, std::shared_ptr<const LegJointModel> leg,
                             std::vector<LimitRow> rows, Trajectory* trajectory, double t);
  std::shared_ptr<const LegJointModel> leg_;
  std::vector<LimitRow> rows_;
  FootInSegment kin_;
  mutable LegJointModel::State state_;
};

}  // namespace vertebra
