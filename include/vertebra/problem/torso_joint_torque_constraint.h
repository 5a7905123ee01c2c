// Torso joint torque limits at one time: the torque each torso joint must
// produce, from Newton-Euler over the TRBD segments it carries (their inertia
// and motion, gravity through the base acceleration) and the contact forces of
// the legs on those segments (legs massless, as in TRBD):
//   tau_j = S_j^T sum_{s carried by j} (I_s A_s + V_s x* I_s V_s - W_s)     [N m | N]
//   W_s = sum over stance feet on segment s of (y_i x f_B,i; f_B,i),
//   y_i = R^T (p_i - r), f_B,i = R^T f_i                  (B, about B's origin)
// (model/base_wrench.h CalcJointTorques: the non-base rows of the inverse
// dynamics whose base rows the dynamics family uses). Per torso joint with a
// finite URDF effort (times joint_limits.effort_scale):
//   c = (tau_j - tau_max) / s, (-tau_j - tau_max) / s <= 0,
// s = JointTorqueScale(model) = m g h0 (leg_joint_model.h; the same number for the
// N rows of a prismatic joint).
// Jacobian: d tau/d(q, qd, qdd, V_B, A0) from CalcJointTorques, V_B and A0
// w.r.t. Euler angles/rates/accelerations and base rates from CalcBaseMotion
// (dynamics_residual.h), and d tau_j / d W_s = -S_j^T with
//   dW/dp = (-[f_B]x R^T; 0), dW/dr = -dW/dp, dW/df = ([y]x R^T; R^T),
//   dW/dtheta_k = (dy x f_B + y x df_B; df_B), dy = dR_k^T (p - r), df_B = dR_k^T f.
// Placed at the dynamics collocation points (both sides of knots).
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "vertebra/model/base_wrench.h"
#include "vertebra/model/dynamics_residual.h"
#include "vertebra/model/robot_model.h"
#include "vertebra/problem/constraint.h"
#include "vertebra/problem/joint_limit_config.h"
#include "vertebra/problem/leg_joint_model.h"
#include "vertebra/problem/trajectory.h"

namespace vertebra {

class TorsoJointTorqueConstraint final : public Constraint {
 public:
  // Null when the trajectory has no torso joints or none has a finite effort.
  static std::unique_ptr<TorsoJointTorqueConstraint> Make(const RobotModel& model, const JointLimitConfig& config,
                                                          Trajectory* trajectory, double t, Side side);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  TorsoJointTorqueConstraint(const RobotModel& model, std::vector<int> joints, std::vector<double> effort,
                             Trajectory* trajectory, double t, Side side);
  const RigidBodyTree& tree_;
  std::vector<int> joint_;      // per row pair: torso joint
  std::vector<double> effort_;  // [N m | N] per row pair
  NodeSample pos_, eul_, torso_;
  std::array<PhaseSample, kMaxFeet> foot_, force_;
  std::array<int, kMaxFeet> segment_{};
  int num_contacts_ = 0;
  mutable DynamicsInput in_;
  mutable TreeData data_;
  mutable JointTorqueDerivatives der_;
  mutable std::vector<Vec6> W_;
  mutable Eigen::VectorXd q_, qd_, qdd_, tau_;
  mutable RowMajorMatrix w3a_, w3b_, w3c_, wqa_, wqb_, wqc_, dp_, df_;
};

}  // namespace vertebra
