// Positions and velocities of every body of a tree relative to its base B.
#pragma once

#include <Eigen/Core>

#include "vertebra/model/rigid_body_tree.h"
#include "vertebra/model/tree_data.h"

namespace vertebra {

// Fills R_BS, r_BS and S only (no mass properties) for joint positions q (size
// tree.num_joints(), [rad] or [m]): for callers that need the frames of the bodies.
void CalcTreeFrames(const RigidBodyTree& tree, const Eigen::Ref<const Eigen::VectorXd>& q, TreeData* data);

// Fills V_rel and S_dot only for joint rates qd. Requires CalcTreeFrames (or
// CalcTreePositions).
void CalcTreeFrameVelocities(const RigidBodyTree& tree, const Eigen::Ref<const Eigen::VectorXd>& qd,
                             TreeData* data);

// CalcTreeFrames, then I, I_sub, com, mc_sub, mass, com_total for joint
// positions q (size tree.num_joints(), [rad] or [m]).
void CalcTreePositions(const RigidBodyTree& tree, const Eigen::Ref<const Eigen::VectorXd>& q,
                       TreeData* data);

// Fills V_rel, S_dot and com_total_dot for joint rates qd. Requires positions.
void CalcTreeVelocities(const RigidBodyTree& tree, const Eigen::Ref<const Eigen::VectorXd>& qd,
                        TreeData* data);

// Pose of a body's joint: X_BJ after the joint's motion, as (R_BJ, r_BJ).
// Requires positions. For the base, returns identity.
void CalcJointFrame(const RigidBodyTree& tree, const TreeData& data, int body,
                    double q, Mat3* R_BJ, Vec3* r_BJ);

// Linear Jacobian in B of a point fixed in body `body` (position r_BP_B [m])
// with respect to the tree's joints: d r_BP_B / dq, a 3 x num_joints block
// written into J (pre-sized). Requires positions.
void CalcPointJacobianInBase(const RigidBodyTree& tree, const TreeData& data, int body,
                             const Vec3& r_BP_B, Eigen::Ref<Eigen::MatrixXd> J);

}  // namespace vertebra
