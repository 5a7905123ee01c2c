// Leg joint torque limits at one time (legs massless, as in TRBD): the torque
// that holds the planned contact force f at the foot,
//   tau = -J(q)^T f_S                                          [N m]
// with f_S = R_BS^T R_IB^T f the force in the segment frame (foot_in_segment.h)
// and q = IK(r_SF_S). Per joint i with a finite URDF effort (times
// joint_limits.effort_scale):
//   c = (tau_i - tau_max,i) / s,  (-tau_i - tau_max,i) / s  <= 0,
// s = JointTorqueScale(model) = m g h0 [N m] (leg_joint_model.h).
// Jacobian: d(J^T f) = N dq + J^T df with N = d(J^T f)/dq at fixed f
// (leg_chain.h: N_ik = f . a_min(i,k) x col_max(i,k)), so
//   dtau/dx = -N J^-1 dr/dx - J^T df_S/dx
// (beyond the reach bounds J^-1 P in place of J^-1, leg_joint_model.h).
// Placed at stance times only (the force is zero in swing). Blocks: base
// position and Euler nodes, torso nodes, the foot's and the force's blocks at t.
#pragma once

#include <memory>
#include <vector>

#include "vertebra/problem/constraint.h"
#include "vertebra/problem/foot_in_segment.h"
#include "vertebra/problem/leg_joint_model.h"

namespace vertebra {

class LegJointTorqueConstraint final : public Constraint {
 public:
  // Returns null when no leg joint has a finite effort limit.
  static std::unique_ptr<LegJointTorqueConstraint> Make(const RobotModel& model,
                                                        std::shared_ptr<const LegJointModel> leg,
                                                        Trajectory* trajectory, double t, Side side = Side::kAfter);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  // Whether the foot is inside the leg's workspace at these parameters (the IK
  // reaches it and J is invertible: the Jacobian above is then exact).
  bool InsideWorkspace(double const* const* parameters) const;

 private:
  LegJointTorqueConstraint(const RobotModel& model, std::shared_ptr<const LegJointModel> leg,
                           std::vector<LimitRow> rows, Trajectory* trajectory, double t, Side side);
  std::shared_ptr<const LegJointModel> leg_;
  std::vector<LimitRow> rows_;
  FootInSegment kin_;
  mutable LegJointModel::State state_;
};

}  // namespace vertebra
