// Everything that defines one planning problem, with embedded defaults: the
// thesis's example plan (articulated bound, 2.5 m in 3 s, flat ground).
// YAML files in config/problems/ override any subset of the fields; the
// schema is documented in config/problems/README.md.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vertebra/common/spatial.h"
#include "vertebra/common/status.h"
#include "vertebra/problem/joint_limit_config.h"
#include "vertebra/problem/problem_options.h"
#include "vertebra/terrain/terrain_factory.h"

namespace vertebra {

struct ReferencePoint {
  double t = 0.0;                  // [s]
  Vec3 position = Vec3::Zero();    // r_IB [m]
  std::optional<Vec3> euler;       // theta_IB [rad]
};

struct ProblemConfig {
  // Every scalar option (problem_options.h: path, unit, default, bounds, doc).
#define VERTEBRA_OPTION_FIELD(type, member, path, default_value, unit, bounds, doc) type member = default_value;
  VERTEBRA_PROBLEM_OPTIONS(VERTEBRA_OPTION_FIELD)
#undef VERTEBRA_OPTION_FIELD

  // Structured keys, handled by hand next to the option visitor (problem_config.cpp).
  // Goal base position (x, y) [m] reached at T (key goal.x / goal.y; either one
  // replaces `distance`, the other defaults to 0); z = terrain + nominal height.
  std::optional<Eigen::Vector2d> goal_xy;
  // Key `terrain`: a name, or a mapping with `name`, numeric parameters, and
  // `file` or an inline `grid` for a height map.
  std::string terrain = "flat";
  TerrainParams terrain_params;
  std::vector<ReferencePoint> reference;  // key reference.points: optional reference base path
  // Key `joint_limits`: the options of the joint-space families, rows of the
  // option table like the scalars above (VERTEBRA_JOINT_LIMIT_OPTIONS).
  JointLimitConfig joint_limits;

  // Checks every field; messages name the field.
  Status Validate() const;
};

// Applies a YAML file's fields on top of `config`. Errors name the file and field.
Status LoadProblemFile(const std::string& path, ProblemConfig* config);
// The same for YAML text; `source` names it in errors and is the directory
// base of relative file names in it (gaits_file, a height map's file).
Status ParseProblemYaml(const std::string& text, const std::string& source, ProblemConfig* config);

// `config` as problem-file YAML that ParseProblemYaml reads back to the same
// config (every option, absent optionals left out; numbers in their shortest
// exact form). A height map must be inline (terrain_params.grid), not a file.
std::string ProblemConfigToYaml(const ProblemConfig& config);

}  // namespace vertebra
