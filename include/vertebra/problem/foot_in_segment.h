// Foot kinematics relative to the torso segment S that carries its leg, at
// one time of the trajectory, with analytic derivatives w.r.t. the spline
// samples: the shared front end of the range-of-motion and joint-space
// families. Notation: R = R_IB(theta), (R_BS, r_BS) the pose of S in B at the
// torso joint positions q_t, S_j (omega; v) the motion axis of torso joint j in
// B about B's origin, V_S = (omega_BS; v_o) the twist of S relative to B.
//
// Position:   y = R^T (p - r)                       foot in B   [m]
//             r_SF_S = R_BS^T (y - r_BS)                        [m]
//   d/dp = R_BS^T R^T,  d/dr = -R_BS^T R^T,  d/dtheta_k = R_BS^T dR_k^T (p - r),
//   d/dq_j = -R_BS^T (S_j.omega x y + S_j.v)   (j above S, else 0).
// Velocity relative to S, in S (with the omega x r terms of B and of S):
//   u = R^T (pd - rd) - omega x y - (v_o + omega_BS x y),   omega = E(theta) thetad
//   v_SF_S = R_BS^T u                                                  [m/s]
//   d/dpd = R_BS^T R^T, d/drd = -R_BS^T R^T, d/dthetad = R_BS^T [y]x E,
//   d/dqd_j = d r_SF_S / dq_j (the same column),
//   d/dp = -R_BS^T [omega + omega_BS]x R^T, d/dr = -d/dp,
//   d/dtheta_k = R_BS^T (dR_k^T (pd - rd) - (dE_k thetad) x y - (omega + omega_BS) x dR_k^T (p - r)),
//   d/dq_j = -R_BS^T (S_j.omega x u + X.v + X.omega x y),  X = S_j x (V_S - V_cj)
//     (cj the body below joint j; the spatial cross product: the subtree below
//     j turns about S_j, so every joint axis below it, and V_S, turn with it).
// Contact force in S:  f_S = R_BS^T R^T f                              [N]
//   d/df = R_BS^T R^T, d/dtheta_k = R_BS^T dR_k^T f, d/dq_j = -R_BS^T (S_j.omega x R^T f).
//
// Without torso joints in the trajectory the torso is at its nominal posture.
// Evaluate and AddJacobian never allocate (workspaces sized at construction).
#pragma once

#include <optional>

#include "vertebra/model/robot_model.h"
#include "vertebra/model/tree_data.h"
#include "vertebra/problem/spline_access.h"
#include "vertebra/problem/trajectory.h"

namespace vertebra {

class FootInSegment {
 public:
  static constexpr int kMaxRows = 8;
  enum Parts : int { kPosition = 1, kVelocity = 2, kForce = 4 };
  // Registers the needed samples in params. parts: a combination of Parts.
  FootInSegment(const RobotModel& model, int foot, Trajectory* trajectory, double t, ParameterList* params,
                int parts = kPosition, Side side = Side::kAfter);

  // Values (and, if with_derivatives, the derivatives above) at the parameters.
  void Evaluate(double const* const* parameters, bool with_derivatives) const;
  const Vec3& r_SF_S() const { return r_SF_; }
  const Vec3& v_SF_S() const { return v_SF_; }  // needs kVelocity
  const Vec3& f_S() const { return f_S_; }      // needs kForce

  // jacobians += Dr d r_SF_S/dx + Dv d v_SF_S/dx + Df d f_S/dx for each
  // parameter block x. Dr, Dv, Df: row-major rows x 3 (any may be null;
  // rows <= kMaxRows). Requires Evaluate(..., true).
  void AddJacobian(int rows, const double* Dr, const double* Dv, const double* Df, double** jacobians) const;

 private:
  const RigidBodyTree& tree_;
  int segment_;
  int parts_;
  NodeSample pos_, eul_;
  std::optional<NodeSample> torso_;
  PhaseSample foot_;
  std::optional<PhaseSample> force_;
  mutable TreeData data_;
  mutable Eigen::VectorXd q_, qd_;
  // Values.
  mutable Vec3 r_SF_ = Vec3::Zero(), v_SF_ = Vec3::Zero(), f_S_ = Vec3::Zero();
  // Derivatives (3 x 3 blocks, and 3 x nt for the torso).
  mutable Mat3 P_p_, P_th_, V_p_, V_pd_, V_th_, V_thd_, F_f_, F_th_;
  mutable Eigen::Matrix<double, 3, Eigen::Dynamic> P_q_, V_q_, F_q_;
  // AddJacobian scratch.
  mutable Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> work_q_, work_qd_;
};

}  // namespace vertebra
