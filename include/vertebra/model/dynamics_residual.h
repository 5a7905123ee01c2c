// The dynamics residual of Eq. (4-8) in the planner's variables:
//
//   g_d = A_G qdd + Ad_G qd - w_G                                [N m; N]
//
// for any tree (TRBD segments, SRBD single body, or the full CD tree), as a
// function of the base position r_IB and ZYX Euler angles theta_IB with their
// first and second time derivatives, the tree's joint positions, rates and
// accelerations, and per foot the position p_i and the contact force f_i, all
// in I. Rows are (angular about the CoM; linear), expressed in I (frame G).
// The value is computed as Rbar X*_CB G with G the Newton-Euler base wrench
// (base_wrench.h), which equals A_G qdd + Ad_G qd - (0; m g_I); every
// Jacobian block below is analytic.
#pragma once

#include <array>

#include <Eigen/Core>

#include "vertebra/model/base_wrench.h"
#include "vertebra/model/rigid_body_tree.h"
#include "vertebra/model/tree_data.h"

namespace vertebra {

constexpr double kGravity = 9.81;  // [m/s^2], g_I = (0, 0, -kGravity)
constexpr int kMaxFeet = 4;

// Inputs of g_d. Joint vectors are views; sizes must equal tree.num_joints().
struct DynamicsInput {
  Vec3 theta, theta_d, theta_dd;  // [rad], [rad/s], [rad/s^2]
  Vec3 r, r_d, r_dd;              // [m], [m/s], [m/s^2] base position in I
  const double* q = nullptr;      // joint positions
  const double* q_d = nullptr;    // joint rates
  const double* q_dd = nullptr;   // joint accelerations
  std::array<Vec3, kMaxFeet> p;   // [m] foot positions in I
  std::array<Vec3, kMaxFeet> f;   // [N] contact forces in I
  int num_feet = kMaxFeet;
};

// d g_d / d input, one block per input.
struct DynamicsJacobians {
  explicit DynamicsJacobians(int num_joints)
      : d_q(6, num_joints), d_q_d(6, num_joints), d_q_dd(6, num_joints) {}
  Eigen::Matrix<double, 6, 3> d_theta, d_theta_d, d_theta_dd, d_r, d_r_d, d_r_dd;
  Eigen::Matrix<double, 6, Eigen::Dynamic> d_q, d_q_d, d_q_dd;
  std::array<Eigen::Matrix<double, 6, 3>, kMaxFeet> d_p, d_f;
};

// Workspace for one tree.
struct DynamicsData {
  explicit DynamicsData(const RigidBodyTree& body_tree)
      : tree(body_tree), wrench(body_tree.num_joints()), q(body_tree.num_joints()), q_d(body_tree.num_joints()),
        q_dd(body_tree.num_joints()) {}
  TreeData tree;
  BaseWrenchDerivatives wrench;
  Eigen::VectorXd q, q_d, q_dd;
  // Filled by CalcDynamicsResidual: the base twist and acceleration it used.
  Mat3 R_IB = Mat3::Identity();
  Vec3 omega_IB_B = Vec3::Zero(), v_IB_B = Vec3::Zero();
  Vec3 r_IG = Vec3::Zero();  // [m] CoM in I
};

// Returns g_d; fills `jacobians` when not null. No allocation.
Vec6 CalcDynamicsResidual(const RigidBodyTree& tree, const DynamicsInput& in, DynamicsData* data,
                          DynamicsJacobians* jacobians);

// The base twist V_B = (omega_IB_B; v_IB_B) and acceleration A0 = (omegad_IB_B;
// d/dt v_IB_B - R_IB^T g_I) that CalcDynamicsResidual builds from the Euler
// angles and the base position's derivatives (Eq. 4-7), with their Jacobians:
//   omega = E thetad, omegad = E thetadd + Edot thetad, v = R^T rd,
//   d/dt v = R^T rdd - omega x v.
struct BaseMotion {
  Vec6 V = Vec6::Zero(), A = Vec6::Zero();
  Eigen::Matrix<double, 6, 3> dV_theta, dV_theta_d, dA_theta, dA_theta_d, dA_theta_dd;
  Eigen::Matrix<double, 6, 3> dV_r_d, dA_r_d, dA_r_dd;
};
BaseMotion CalcBaseMotion(const DynamicsInput& in, bool with_derivatives);

// Base-acceleration error of a residual (natural units of the dynamics
// family): the change of base acceleration (omegad_IB_B [rad/s^2];
// d/dt v_IB_B [m/s^2]) that would make g_d zero with everything else fixed,
// i.e. (A_G's base columns)^-1 g_d. Requires a prior CalcDynamicsResidual on data.
Vec6 BaseAccelerationError(const DynamicsData& data, const Vec6& g_d);

}  // namespace vertebra

namespace vertebra {

// Base motion that the model predicts (Eq. 6-5): the base acceleration that
// makes g_d = 0 for the given state, joint accelerations and contact forces
// (in.theta_dd and in.r_dd are ignored). Returns (thetadd [rad/s^2];
// rdd_IB [m/s^2]) and, if requested, (omegad_IB_B; d/dt v_IB_B).
Vec6 SolveBaseAcceleration(const RigidBodyTree& tree, const DynamicsInput& in, DynamicsData* data,
                           Vec6* spatial_acceleration_B = nullptr);

}  // namespace vertebra
