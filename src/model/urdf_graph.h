// Internal: a URDF read with urdfdom after a structural and numeric check of
// the XML (so errors name the element), as an undirected graph of links.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "vertebra/common/spatial.h"
#include "vertebra/common/status.h"

namespace vertebra::internal {

enum class UrdfJointType { kFixed, kRevolute, kContinuous, kPrismatic };

struct UrdfJoint {
  std::string name;
  UrdfJointType type = UrdfJointType::kFixed;
  std::string parent, child;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // X_parent_jointframe
  Vec3 axis = Vec3::UnitX();                                   // unit, in the joint frame
  bool has_limit = false;
  double lower = 0.0, upper = 0.0, velocity = 0.0, effort = 0.0;
  bool movable() const { return type != UrdfJointType::kFixed; }
};

struct UrdfLink {
  std::string name;
  double mass = 0.0;             // [kg]
  Vec3 com = Vec3::Zero();       // [m] in the link frame
  Mat3 inertia = Mat3::Zero();   // [kg m^2] about the CoM, link axes
};

struct UrdfGraph {
  std::string path;
  std::string text;
  std::string root_link;
  std::vector<UrdfLink> links;
  std::vector<UrdfJoint> joints;
  std::map<std::string, int> link_index, joint_index;
  // Per link: (joint index, neighbour link index).
  std::vector<std::vector<std::pair<int, int>>> adjacency;
};

// `inertia_exceptions`: links exempt from the triangle-inequality check
// (RoleSpec::inertia_exceptions).
Result<UrdfGraph> LoadUrdfGraph(const std::string& path,
                                const std::set<std::string>& inertia_exceptions = {});

}  // namespace vertebra::internal
