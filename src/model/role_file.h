// Internal: the parsed role file (config/robots/README.md), before it is
// checked against the URDF.
#pragma once

#include <array>
#include <map>
#include <set>
#include <optional>
#include <string>
#include <vector>

#include "vertebra/common/spatial.h"
#include "vertebra/common/status.h"
#include "vertebra/model/robot_model.h"

namespace vertebra::internal {

struct LimitOverride {
  std::optional<double> lower, upper, velocity, acceleration, effort;
};

struct LegSpec {
  std::vector<std::string> joints;
  std::vector<double> nominal;
  std::string foot_link;
  Vec3 foot_offset = Vec3::Zero();
  RomBox rom;
};

struct RoleSpec {
  std::string path;       // the role file
  std::string text;       // its contents (for the model hash)
  std::string urdf_path;  // resolved
  std::string base_link;
  std::vector<std::string> torso_joints;
  std::vector<double> torso_nominal;
  std::array<LegSpec, kNumFeet> legs;
  double friction = 0.8;
  double max_normal_force = 0.0;
  std::map<std::string, LimitOverride> limits;
  std::map<std::string, double> lumped_positions;
  // Links whose URDF inertia is accepted although its principal moments
  // violate the triangle inequality (published URDFs with dummy or rounded
  // inertias); still positive semi-definite and bounded.
  std::set<std::string> inertia_exceptions;
};

Result<RoleSpec> ParseRoleFile(const std::string& path);

}  // namespace vertebra::internal
