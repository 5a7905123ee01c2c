// Workspace for the algorithms on one RigidBodyTree: sized once in the
// constructor, reused for every evaluation (no allocation afterwards).
// All vectors are expressed in base coordinates B and, for spatial vectors,
// referred to B's origin. Body-indexed arrays use the tree's body order.
#pragma once

#include <vector>

#include "vertebra/common/spatial.h"
#include "vertebra/model/rigid_body_tree.h"

namespace vertebra {

struct TreeData {
  explicit TreeData(const RigidBodyTree& tree);

  // --- CalcTreePositions ---------------------------------------------------
  std::vector<Mat3> R_BS;     // orientation of body S in B
  std::vector<Vec3> r_BS;     // [m] origin of body S in B
  std::vector<Vec6> S;        // motion axis of the joint above body S (zero for the base)
  std::vector<Mat6> I;        // spatial inertia of body S, in B about B's origin
  std::vector<Mat6> I_sub;    // composite inertia of the subtree rooted at S
  std::vector<Vec3> com;      // [m] CoM of body S, in B
  std::vector<Vec3> mc_sub;   // [kg m] sum of m*com over the subtree rooted at S
  std::vector<double> m_sub;  // [kg] mass of the subtree rooted at S
  double mass = 0.0;          // [kg]
  Vec3 com_total = Vec3::Zero();  // [m] whole-tree CoM r_BG, in B

  // --- CalcTreeVelocities --------------------------------------------------
  std::vector<Vec6> V_rel;    // twist of S relative to B, in B
  std::vector<Vec6> S_dot;    // time derivative of the B components of S (= V_rel x S)
  Vec3 com_total_dot = Vec3::Zero();  // [m/s] d/dt of com_total's B components

  // --- CalcBaseWrench scratch ---------------------------------------------
  std::vector<Vec6> V;        // twist of S relative to I, in B
  std::vector<Vec6> A;        // spatial acceleration of S (gravity folded in), in B
  std::vector<Vec6> IV;       // I * V
  std::vector<Mat6> I_dot_sub;  // d/dt of I_sub B components (relative motion only)
};

}  // namespace vertebra
