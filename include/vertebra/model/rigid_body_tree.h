// A kinematic tree of rigid bodies rooted at the base link B, with revolute
// and prismatic joints. The same structure carries the full robot (CD), the
// torso segments with lumped legs (TRBD) and the single lumped body (SRBD).
//
// Bodies are stored in topological order: body 0 is the base, and every body's
// parent index is smaller than its own. Body k > 0 hangs from its parent
// through exactly one joint. All algorithms work in base coordinates (B).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "vertebra/common/spatial.h"

namespace vertebra {

enum class JointType { kRevolute, kPrismatic };

// The joint between a body and its tree parent. The pose of the child in the
// parent frame is   X_parent_child(q) = X_parent_pre * M(sign * q) * X_post_child,
// where M is a rotation about `axis` [rad] or a translation along it [m].
// A URDF joint traversed from URDF child to URDF parent (after re-rooting)
// has sign = -1 and swapped fixed transforms, so q keeps its URDF meaning.
struct TreeJoint {
  std::string name;
  JointType type = JointType::kRevolute;
  Eigen::Isometry3d X_parent_pre = Eigen::Isometry3d::Identity();
  Vec3 axis = Vec3::UnitZ();            // unit vector, in the joint frame
  double sign = 1.0;                    // +1 along the URDF axis, -1 reversed
  Eigen::Isometry3d X_post_child = Eigen::Isometry3d::Identity();
  int q_index = -1;                     // index into the tree's joint vector
};

struct TreeBody {
  std::string name;        // the URDF link whose frame is this body's frame
  int parent = -1;         // -1 for the base
  TreeJoint joint;         // unused for the base
  double mass = 0.0;       // [kg]
  Vec3 com = Vec3::Zero(); // [m], in the body frame
  Mat3 inertia_com = Mat3::Zero();  // [kg m^2] about the CoM, body axes
  Mat6 spatial_inertia = Mat6::Zero();  // about the body origin, body frame
};

class RigidBodyTree {
 public:
  RigidBodyTree() = default;

  // Appends a body. Precondition: `body.parent` is an existing index (or -1
  // for the first body only) and joint q indices are 0..num_joints-1 once all
  // bodies are added. Validate() checks this.
  void AddBody(TreeBody body);
  // Checks structural invariants; returns an empty string when they hold.
  std::string Validate() const;

  int num_bodies() const { return static_cast<int>(bodies_.size()); }
  int num_joints() const { return num_joints_; }
  int nv() const { return 6 + num_joints_; }
  const TreeBody& body(int i) const { return bodies_[i]; }
  const std::vector<TreeBody>& bodies() const { return bodies_; }
  double total_mass() const { return total_mass_; }
  // Body moved by joint q (its child body).
  int body_of_joint(int q) const { return joint_body_[q]; }
  // True when body `a` is body `b` or one of its ancestors.
  bool IsAncestorOrSelf(int a, int b) const { return ancestor_[a * bodies_.size() + b]; }
  int FindBody(const std::string& name) const;

 private:
  std::vector<TreeBody> bodies_;
  std::vector<int> joint_body_;
  std::vector<char> ancestor_;
  int num_joints_ = 0;
  double total_mass_ = 0.0;
};

}  // namespace vertebra
