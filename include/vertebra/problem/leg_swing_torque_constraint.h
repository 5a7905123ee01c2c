// Leg joint torque limits of a SWING leg, with the leg's own inertia: the
// torque each leg joint must produce to move the leg's links (full tree, every
// link of the leg with its URDF mass and inertia) along the planned foot motion
// while the torso moves as planned (no contact force in swing):
//   tau = M_leg(q) qdd + c(q, qd, V_S) + g(q)   (minus J^T f, f = 0 in swing)  [N m]
// computed by recursive Newton-Euler over the chain
//   B -> torso joints on the path to the segment S -> the leg's links,
// in B coordinates about B's origin, exactly as the full-body inverse dynamics
// of vertebra-ik (model/inverse_dynamics.h) computes the leg rows:
//   V_0 = V_B = (omega; v),  A_0 = A0 = (omegad; R^T (rdd - g_I) - omega x v),
//   V_k = V_p + S_k qd_k,  A_k = A_p + S_k qdd_k + V_k x (S_k qd_k),
//   F_k = (n_k; f_k) about B's origin: f_k = m_k a_c,k,  n_k = I_c,k alpha_k +
//         omega_k x I_c,k omega_k + c_k x f_k  (a_c,k the CoM's acceleration,
//         gravity included through A0),
//   tau_j = S_j . (sum of F_k over the bodies at and below joint j)
// with omega = E_B(theta) thetad, omegad = E_B thetadd + Edot_B thetad,
// v = R^T rd, R = R_IB(theta) (notation.md). The leg joint motion comes from the
// foot motion relative to S:
//   q   = IK(r_SF_S),  r_SF_S = R_BS^T (R^T (p - r) - r_BS)         (leg_joint_model.h)
//   qd  = J_B^-1 (R^T pd - v_0),             v_0 = V_S.v + V_S.omega x x_F
//   qdd = J_B^-1 (R^T (pdd - g_I) - a_0),    a_0 = A_0F.v + A_0F.omega x x_F + omega_F x (V_F.v + omega_F x x_F)
// where x_F = FK(q) is the foot point in B, J_B = R_BS J(q) its Jacobian in B
// (column k = S_k.v + S_k.omega x x_F), V_S the absolute twist of S, and
// (V_F, A_0F) the twist and acceleration of the foot body with the leg's qdd = 0
// (so a_0 holds the segment's angular terms and Jdot qd). qd equals the
// velocity family's J^-1 v_SF_S; qdd = J^-1 (a_SF_S - Jdot qd) with the omega x
// r and omega x (omega x r) terms of B and S. Per joint i with a finite URDF
// effort (times joint_limits.effort_scale):
//   c = (tau_i - tau_max,i) / s,  (-tau_i - tau_max,i) / s  <= 0,  s = m g h0.
//
// Jacobian: forward-mode automatic differentiation (ceres::Jet) of the
// function above, exact to rounding, with one derivative per sampled input:
// theta, thetad, thetadd, d = p - r, rd, rdd, pd, pdd (3 each) and q, qd, qdd
// of the torso joints on the path B -> S (kMaxPath each); the spline weights
// (spline_access.h) chain these onto the parameter blocks. The IK enters by the
// implicit-function theorem: the Jet of q carries dq/dr = J^-1 (J^-1 P beyond the
// reach bounds, leg_joint_model.h) times the Jet of r_SF_S; J, qd, qdd are then
// Jets of that q. Where the leg model falls back to the damped inverse (outside
// the workspace) the derivative is an approximation, as in the other leg families.
//
// Placed at the leg range-of-motion times where the foot swings (the swing side
// at a phase switch). Legs with more than kMaxPath torso joints between B and S,
// or not HAA-HFE-KFE, get none.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include <ceres/jet.h>

#include "vertebra/model/robot_model.h"
#include "vertebra/problem/constraint.h"
#include "vertebra/problem/leg_joint_model.h"
#include "vertebra/problem/trajectory.h"

namespace vertebra {

// The sampled quantities the swing torque depends on (all in I, SI units).
template <typename T>
struct SwingTorqueInput {
  using V3 = Eigen::Matrix<T, 3, 1>;
  V3 theta, theta_d, theta_dd;  // base Euler angles [rad] and rates
  V3 d;                          // p - r: foot relative to the base origin [m]
  V3 r_d, r_dd;                  // base velocity [m/s], acceleration [m/s^2]
  V3 p_d, p_dd;                  // foot velocity, acceleration
  std::array<T, 3> q{}, q_d{}, q_dd{};  // torso joints on the path B -> S (LegSwingDynamics::path_joints)
};

// The leg's swing dynamics (the equations above) for one foot; shared by the
// constraint and the dense check.
class LegSwingDynamics {
 public:
  static constexpr int kMaxPath = 2;  // 24 + 3 kMaxPath = 30 derivatives: an even count vectorizes
  // One derivative per input: theta, theta_d, theta_dd, d, r_d, r_dd, p_d, p_dd
  // (3 each, in this order), then (q, q_d, q_dd) of each path joint.
  static constexpr int kNumInputs = 24 + 3 * kMaxPath;
  using Jet = ceres::Jet<double, kNumInputs>;
  static std::optional<LegSwingDynamics> Make(const RobotModel& model, std::shared_ptr<const LegJointModel> leg);

  const LegJointModel& leg() const { return *leg_; }
  // Torso joint indices (trajectory torso order) on the path B -> S, base first.
  const std::vector<int>& path_joints() const { return path_joint_; }

  // tau of the three leg joints [N m]; `state` receives the IK solve. T = double
  // or ceres::Jet.
  template <typename T>
  void Calc(const SwingTorqueInput<T>& in, LegJointModel::State* state, Eigen::Matrix<T, 3, 1>* tau) const;
  // The same from a trajectory sample (torso at its nominal posture when the
  // sample has no torso joints).
  Vec3 CalcFromSample(const TrajectorySample& s, LegJointModel::State* state) const;

 private:
  struct Body {
    int parent = -1;      // index into bodies_ (-1: the base B)
    TreeJoint joint;
    int q_slot = -1;      // path: index into path_joint_; leg: 0..2
    bool leg = false;
    double mass = 0.0;
    Vec3 com = Vec3::Zero();
    Mat3 inertia_com = Mat3::Zero();
  };
  LegSwingDynamics() = default;
  std::shared_ptr<const LegJointModel> leg_;
  std::vector<int> path_joint_;
  std::vector<Body> bodies_;     // path bodies (base excluded), then the leg's subtree, topological
  int segment_ = -1;             // index into bodies_ of S (-1: S is the base)
  int foot_body_ = 0;            // index into bodies_
  Vec3 foot_in_body_ = Vec3::Zero();
  std::array<int, 3> leg_body_{};  // index into bodies_ of each leg joint's child
  std::vector<char> below_;        // below_[j * n + k]: body k at or below leg joint j's body
  Eigen::VectorXd q_nominal_;      // torso nominal positions
};

class LegSwingTorqueConstraint final : public Constraint {
 public:
  // Null when no leg joint has a finite effort or the leg has no swing dynamics.
  static std::unique_ptr<LegSwingTorqueConstraint> Make(const RobotModel& model,
                                                        std::shared_ptr<const LegJointModel> leg,
                                                        Trajectory* trajectory, double t, Side side);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  // Residual first (inequality-only, Constraint::PreferResidualFirst): the Jet
  // Jacobian costs about 30 residuals, and most swing points are inactive.
  // Whether the foot is inside the leg's workspace (the Jacobian is then exact).
  bool InsideWorkspace(double const* const* parameters) const;

 private:
  LegSwingTorqueConstraint(const RobotModel& model, LegSwingDynamics dyn, std::vector<LimitRow> rows,
                           Trajectory* trajectory, double t, Side side);
  template <typename T>
  void Sample(double const* const* p, SwingTorqueInput<T>* in) const;
  LegSwingDynamics dyn_;
  std::vector<LimitRow> rows_;
  NodeSample pos_, eul_;
  std::optional<NodeSample> torso_;
  PhaseSample foot_;
  int nt_ = 0;
  mutable LegJointModel::State state_;
  mutable Eigen::VectorXd q_, qd_, qdd_;
  mutable RowMajorMatrix wq_, wqd_, wqdd_;
};

}  // namespace vertebra
