// Dynamics, Eq. (4-8): the TRBD (or SRBD) residual g_d at one collocation
// time, in base-acceleration units:
//
//   c = S Rbar^T g_d / g,   S = diag(Ibar_C^-1 [1/(kg m^2)], 1/m [1/kg])
//
// with Ibar_C the composite rotational inertia about the CoM at the nominal
// torso posture, in B. c * g is the base acceleration error (rad/s^2; m/s^2)
// to first order; the report uses the exact (A_G base columns)^-1 g_d.
// Blocks: base position and Euler nodes of the piece on `side` of t, torso
// nodes (if any), and per foot in stance at t (on the same side of a phase
// switch) its position block and force node blocks.
#pragma once

#include <array>
#include <optional>

#include "vertebra/model/dynamics_residual.h"
#include "vertebra/problem/constraint.h"
#include "vertebra/problem/trajectory.h"

namespace vertebra {

class DynamicsConstraint final : public Constraint {
 public:
  // `tree` is the TRBD tree (or the SRBD tree in rigid mode); its joint count
  // must equal the trajectory's torso joints. `inertia_com_B` is Ibar_C.
  DynamicsConstraint(const RigidBodyTree& tree, const Mat3& inertia_com_B, Trajectory* trajectory, double t,
                     Side side = Side::kAfter);

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

  // Exact base-acceleration error (rad/s^2; m/s^2) at the given parameters.
  Vec6 BaseAccelerationErrorAt(double const* const* parameters) const;

  // max |BaseAccelerationErrorAt| over the 6 components (+inf when not finite).
  double NaturalViolation(double const* const* parameters) const override;

 private:
  Vec6 Residual(double const* const* parameters, bool with_jacobians) const;

  const RigidBodyTree& tree_;
  Mat3 W_ang_;
  double inv_mass_;
  NodeSample pos_, eul_;
  std::optional<NodeSample> torso_;
  int num_contacts_ = 0;
  std::array<PhaseSample, kNumFeet> foot_, force_;
  mutable DynamicsInput in_;
  mutable DynamicsData data_;
  mutable DynamicsJacobians jac_;
  mutable Eigen::VectorXd q_, q_d_, q_dd_;
  mutable Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor> tmp_q_, tmp_qd_, tmp_qdd_;
};

}  // namespace vertebra
