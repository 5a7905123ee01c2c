// The constant robot model: built once from a URDF and a YAML role file by a
// validating factory, then shared read-only (std::shared_ptr<const RobotModel>)
// by every solve, IK query and thread. Workspaces live in *Data classes.
//
// Joint vector ordering (see include/vertebra/notation.md): torso joints in
// role-file order, then leg joints foot by foot (LF RF LH RH), hip to foot.
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "vertebra/common/spatial.h"
#include "vertebra/common/status.h"
#include "vertebra/model/rigid_body_tree.h"

namespace vertebra {

constexpr int kNumFeet = 4;
enum Foot : int { kLF = 0, kRF = 1, kLH = 2, kRH = 3 };
inline const char* FootName(int foot) {
  static const char* names[kNumFeet] = {"LF", "RF", "LH", "RH"};
  return names[foot];
}

struct JointLimits {
  double lower = -std::numeric_limits<double>::infinity();  // [rad] or [m]
  double upper = std::numeric_limits<double>::infinity();
  double velocity = std::numeric_limits<double>::infinity();      // [rad/s] or [m/s]
  double acceleration = std::numeric_limits<double>::infinity();  // [rad/s^2] or [m/s^2]
  double effort = std::numeric_limits<double>::infinity();        // [N m] or [N]
};

struct JointInfo {
  std::string name;
  JointType type = JointType::kRevolute;
  bool continuous = false;  // URDF "continuous": no position limits
  JointLimits limits;
};

// Range of motion (Eq. 4-6): an axis-aligned box, constant in the frame of the
// torso segment S that carries the leg; the foot must satisfy
// |r_SF_S - center| <= half_extents component-wise.
struct RomBox {
  Vec3 center = Vec3::Zero();        // [m], in S
  Vec3 half_extents = Vec3::Zero();  // [m], > 0
};

// One joint of a leg chain, for inverse kinematics. The pose of the frame
// after joint i is  X_S_after(i) = X_S_after(i-1) * X_prev_joint * M(q_i),
// with X_S_after(-1) = identity (the segment frame S) and M a rotation about
// (or translation along) `axis` in the joint frame.
struct LegChainJoint {
  Eigen::Isometry3d X_prev_joint = Eigen::Isometry3d::Identity();
  Vec3 axis = Vec3::UnitZ();
  JointType type = JointType::kRevolute;
};

struct LegChain {
  std::vector<LegChainJoint> joints;  // hip to foot
  Vec3 r_last_foot = Vec3::Zero();    // [m] foot point in the frame after the last joint
};

struct LegInfo {
  std::string foot_link;            // URDF link (or fixed frame) of the foot
  Vec3 foot_offset = Vec3::Zero();  // [m] foot point in foot_link's frame
  std::vector<int> joints;          // indices into the full joint vector
  Eigen::VectorXd nominal;          // nominal leg joint positions, hip to foot
  int segment = 0;                  // TRBD body (torso segment) carrying the leg
  RomBox rom;
  LegChain chain;                   // from the segment frame to the foot point
  Vec3 r_SF_nominal = Vec3::Zero(); // [m] foot at nominal posture, in the segment frame
};

class RobotModel {
 public:
  const std::string& id() const { return id_; }
  // FNV-1a hash of the URDF and role file contents, as 16 hex digits.
  const std::string& hash() const { return hash_; }
  const std::string& urdf_path() const { return urdf_path_; }
  const std::string& role_path() const { return role_path_; }
  const std::string& base_link() const { return base_link_; }

  int num_torso_joints() const { return num_torso_joints_; }
  int num_leg_joints() const { return static_cast<int>(joints_.size()) - num_torso_joints_; }
  int num_joints() const { return static_cast<int>(joints_.size()); }
  // 6 + num_joints: size of qd for the full tree.
  int nv() const { return 6 + num_joints(); }
  const std::vector<JointInfo>& joints() const { return joints_; }
  const JointInfo& joint(int i) const { return joints_[i]; }
  std::vector<std::string> joint_names() const;
  int FindJoint(const std::string& name) const;

  const LegInfo& leg(int foot) const { return legs_[foot]; }
  // Nominal joint vector: torso joints at torso_nominal, legs at their nominal.
  const Eigen::VectorXd& nominal_joint_positions() const { return q_nominal_; }
  Eigen::VectorXd nominal_torso_positions() const { return q_nominal_.head(num_torso_joints_); }

  double total_mass() const { return full_tree_.total_mass(); }
  double friction_coefficient() const { return friction_; }
  double max_normal_force() const { return max_normal_force_; }  // [N] per foot
  // Base height above the ground at nominal standing posture [m] (feet at z=0).
  double nominal_base_height() const { return nominal_base_height_; }

  // Full tree (CD): every link, all torso and leg joints movable; joint q index
  // equals the index in joints().
  const RigidBodyTree& full_tree() const { return full_tree_; }
  // TRBD tree: torso segments, legs lumped at nominal; q index = torso joint index.
  const RigidBodyTree& trbd_tree() const { return trbd_tree_; }
  // SRBD tree: one body, torso locked at its nominal positions.
  const RigidBodyTree& srbd_tree() const { return srbd_tree_; }
  // Foot point as (full-tree body, position in that body's frame [m]).
  int foot_body(int foot) const { return foot_body_[foot]; }
  const Vec3& foot_in_body(int foot) const { return foot_in_body_[foot]; }

 private:
  friend class RobotModelBuilder;
  std::string id_, hash_, urdf_path_, role_path_, base_link_;
  int num_torso_joints_ = 0;
  std::vector<JointInfo> joints_;
  std::array<LegInfo, kNumFeet> legs_;
  Eigen::VectorXd q_nominal_;
  double friction_ = 0.8;
  double max_normal_force_ = std::numeric_limits<double>::infinity();
  double nominal_base_height_ = 0.0;
  RigidBodyTree full_tree_, trbd_tree_, srbd_tree_;
  std::array<int, kNumFeet> foot_body_{};
  std::array<Vec3, kNumFeet> foot_in_body_{};
};

using RobotModelPtr = std::shared_ptr<const RobotModel>;

// Resolves a robot given by id (a role file name in <config>/robots/, e.g.
// "spot_articulated") or by a path to a role file. The config directory
// (DefaultConfigDir) is $VERTEBRA_CONFIG_DIR if set; else the source tree's
// config/ when libvertebra runs from its build tree; else the
// share/vertebra/config installed next to the library (found from the
// library's own location, so an installed binary never reads the source tree).
Result<std::string> ResolveRobotRoleFile(const std::string& id_or_path);
std::string DefaultConfigDir();

// Loads and validates a robot. Errors name the file and the element.
Result<RobotModelPtr> LoadRobot(const std::string& id_or_path);
Result<RobotModelPtr> LoadRobotFromRoleFile(const std::string& role_path);

}  // namespace vertebra
