// Forward kinematics of one leg chain (see LegChain in robot_model.h): the
// foot point r_SF_S [m] in the frame of the torso segment S that carries the
// leg, its 3 x n position Jacobian J_r_SF [m/rad or m/m] in S, and the bias
// Jd * qd [m/s^2] in S. All outputs are expressed in S.
//
// LegKinematics copies the chain once at construction; after that no call
// allocates (joint vectors and Jacobians use fixed-capacity Eigen storage).
#pragma once

#include <array>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vertebra/common/spatial.h"
#include "vertebra/common/status.h"
#include "vertebra/model/robot_model.h"

namespace vertebra {

// Largest number of joints in one leg that the fixed-capacity workspaces hold.
constexpr int kMaxLegJoints = 6;

// Leg joint vectors (positions [rad] or [m], rates, ...), hip to foot.
// Dynamic size up to kMaxLegJoints, stored inline: never heap-allocates.
using LegVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxLegJoints, 1>;
// 3 x n foot-position Jacobian, stored inline.
using LegJacobian =
    Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, kMaxLegJoints>;

// Joint frames of one leg at some q, all in S: origin p_i [m] and unit axis
// a_i of joint i (before its own motion), and the foot point r_SF_S [m]. One
// forward-kinematics pass fills it; the Jacobian and the bias are read from it.
struct LegFrames {
  std::array<Vec3, kMaxLegJoints> origin_S;
  std::array<Vec3, kMaxLegJoints> axis_S;
  Vec3 r_SF_S = Vec3::Zero();
};

// Checks that the chain has 1..kMaxLegJoints joints, nonzero finite axes and
// finite transforms. The message names the joint index and the offending value.
Status ValidateLegChain(const LegChain& chain);

// Derivatives of the foot Jacobian J(q) of an ALL-REVOLUTE chain, from the
// joint frames and J at q (no forward kinematics). Column i of J is
// col_i = a_i x (r_F - p_i). Turning joint k rotates everything after it
// about the line (p_k, a_k): for k < i it moves a_i, p_i and r_F, for k > i
// only r_F (by col_k), for k = i only r_F. With the Jacobi identity
// (a_k x a_i) x d + a_i x (a_k x d) = a_k x (a_i x d) this gives one rule:
//     d col_i / d q_k = a_min(i,k) x col_max(i,k)                [m/rad^2]
// (symmetric in i, k: the Hessian of the foot position).
//
// CalcJacobianRateMatrix: M (3 x n) with column k = (dJ/dq_k) v for a joint
// vector v, i.e. M = d(J v)/dq at fixed v; M v = Jd(q, v) v (the bias).
// CalcJacobianForceMatrix: N (n x n) with N(i, k) = f . d col_i / d q_k, i.e.
// N = d(J^T f)/dq at fixed f (symmetric).
void CalcJacobianRateMatrix(const LegFrames& frames, const LegJacobian& J,
                            const Eigen::Ref<const Eigen::VectorXd>& v, LegJacobian* M);
void CalcJacobianForceMatrix(const LegFrames& frames, const LegJacobian& J, const Vec3& f,
                             Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                                           kMaxLegJoints, kMaxLegJoints>* N);

class LegKinematics {
 public:
  // Validates the chain (ValidateLegChain) and stores a copy with normalised axes.
  static Result<LegKinematics> Create(const LegChain& chain);

  int num_joints() const { return n_; }
  const LegChain& chain() const { return chain_; }

  // Foot point r_SF_S [m] for joint positions q (size num_joints()).
  Vec3 CalcFootPosition(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  // The same for an all-revolute chain given cos(q_i), sin(q_i) as
  // cos_sin[2 i], cos_sin[2 i + 1] (no trigonometric calls).
  Vec3 CalcFootPositionFromSinCos(const double* cos_sin) const;

  // Foot point r_SF_S [m] and, if J != nullptr, its Jacobian J_r_SF (3 x n),
  // column i = d r_SF_S / d q_i, in S. J is resized to 3 x num_joints().
  void CalcFootJacobian(const Eigen::Ref<const Eigen::VectorXd>& q, Vec3* r_SF_S,
                        LegJacobian* J) const;

  // Bias acceleration Jd(q, qd) * qd [m/s^2] in S: the foot acceleration
  // relative to S when qdd = 0. Optionally also returns r_SF_S and J.
  Vec3 CalcFootBias(const Eigen::Ref<const Eigen::VectorXd>& q,
                    const Eigen::Ref<const Eigen::VectorXd>& qd, Vec3* r_SF_S = nullptr,
                    LegJacobian* J = nullptr) const;

  // The Jacobian and the bias from joint frames already computed by
  // CalcJointAxes (no forward kinematics): for callers that need both.
  void CalcFootJacobianFromAxes(const std::array<Vec3, kMaxLegJoints>& origin_S,
                                const std::array<Vec3, kMaxLegJoints>& axis_S,
                                const Vec3& r_SF_S, LegJacobian* J) const;
  Vec3 CalcFootBiasFromAxes(const std::array<Vec3, kMaxLegJoints>& origin_S,
                            const std::array<Vec3, kMaxLegJoints>& axis_S, const Vec3& r_SF_S,
                            const Eigen::Ref<const Eigen::VectorXd>& qd) const;

  // Joint frames at q: origin p_i [m] and unit axis a_i of joint i, in S
  // (the frame of joint i before its own motion; its axis is invariant under it).
  void CalcJointAxes(const Eigen::Ref<const Eigen::VectorXd>& q,
                     std::array<Vec3, kMaxLegJoints>* origin_S,
                     std::array<Vec3, kMaxLegJoints>* axis_S, Vec3* r_SF_S) const;
  void CalcJointFrames(const Eigen::Ref<const Eigen::VectorXd>& q, LegFrames* frames) const {
    CalcJointAxes(q, &frames->origin_S, &frames->axis_S, &frames->r_SF_S);
  }
  // The same for an all-revolute chain from cos(q_i), sin(q_i) (layout of
  // CalcFootPositionFromSinCos; no trigonometric calls).
  void CalcJointFramesFromSinCos(const double* cos_sin, LegFrames* frames) const;

 private:
  LegKinematics() = default;
  LegChain chain_;
  int n_ = 0;
  // Per joint, set at construction for fast forward kinematics: the axis is
  // +-e_k (axis_index_ = k, axis_sign_ = +-1) or general (axis_index_ = -1);
  // X_prev_joint has no rotation.
  std::array<int, kMaxLegJoints> axis_index_{};
  std::array<double, kMaxLegJoints> axis_sign_{};
  std::array<bool, kMaxLegJoints> prev_no_rotation_{};
  friend struct LegKinematicsAccess;
};

}  // namespace vertebra
