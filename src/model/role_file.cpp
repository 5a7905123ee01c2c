#include "role_file.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "vertebra/common/read_file.h"
#include "../common/yaml_reader.h"
#include "vertebra/common/limits.h"

namespace vertebra::internal {
namespace {

using Reader = YamlReader;

// Keys of a name -> value mapping must be scalars.
Status CheckScalarKeys(const Reader& r, const YAML::Node& map, const std::string& where) {
  for (const auto& kv : map)
    if (!kv.first.IsScalar()) return r.Error(where, "keys must be joint names, not lists or mappings");
  return Status::Ok();
}

// Each |v[i]| <= bound.
Status CheckBound(const Reader& r, const std::string& field, const Vec3& v, double bound, const char* unit) {
  for (int i = 0; i < 3; ++i)
    if (!(std::abs(v[i]) <= bound))
      return r.Error(field, "must be within [-" + std::to_string(static_cast<long>(bound)) + ", " +
                                std::to_string(static_cast<long>(bound)) + "] " + unit);
  return Status::Ok();
}

Status CheckBound(const Reader& r, const std::string& field, const std::vector<double>& v, double bound,
                  const char* unit) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!(std::abs(v[i]) <= bound))
      return r.Error(field + "[" + std::to_string(i) + "]", "must be within [-" + std::to_string(static_cast<long>(bound)) +
                                                            ", " + std::to_string(static_cast<long>(bound)) + "] " + unit);
  return Status::Ok();
}

}  // namespace

Result<RoleSpec> ParseRoleFile(const std::string& path) {
  RoleSpec spec;
  spec.path = path;
  VERTEBRA_RETURN_IF_ERROR(ReadRegularFile(path, limits::kMaxRoleFileBytes, "role file", &spec.text));
  YAML::Node root;
  VERTEBRA_RETURN_IF_ERROR(LoadYaml(spec.text, path, &root));
  Reader r(path);
  if (!root.IsMap()) return InvalidArgument(path + ": expected a YAML mapping at the top level");
  VERTEBRA_RETURN_IF_ERROR(CheckKeys(r, root, "",
      {"schema_version", "urdf", "base_link", "torso_joints", "torso_nominal", "legs",
       "friction_coefficient", "max_normal_force", "joint_limits", "lumped_joint_positions",
       "inertia_exceptions", "description"}));
  try {
    if (root["schema_version"]) {
      double version;
      VERTEBRA_RETURN_IF_ERROR(r.Double(root["schema_version"], "schema_version", &version));
      if (version != 1.0) return r.Error("schema_version", "unsupported version (expected 1)");
    }
    std::string urdf;
    VERTEBRA_RETURN_IF_ERROR(r.String(root["urdf"], "urdf", &urdf));
    std::filesystem::path up(urdf);
    if (up.is_relative()) up = std::filesystem::path(path).parent_path() / up;
    spec.urdf_path = up.lexically_normal().string();
    VERTEBRA_RETURN_IF_ERROR(r.String(root["base_link"], "base_link", &spec.base_link));
    if (root["torso_joints"]) {
      VERTEBRA_RETURN_IF_ERROR(r.Strings(root["torso_joints"], "torso_joints", &spec.torso_joints));
    }
    if (root["torso_nominal"]) {
      VERTEBRA_RETURN_IF_ERROR(r.Doubles(root["torso_nominal"], "torso_nominal", &spec.torso_nominal));
      VERTEBRA_RETURN_IF_ERROR(CheckBound(r, "torso_nominal", spec.torso_nominal, limits::kMaxAngle, "rad"));
      if (spec.torso_nominal.size() != spec.torso_joints.size())
        return r.Error("torso_nominal", "expected " + std::to_string(spec.torso_joints.size()) +
                                            " values (one per torso joint), got " +
                                            std::to_string(spec.torso_nominal.size()));
    } else {
      spec.torso_nominal.assign(spec.torso_joints.size(), 0.0);
    }
    const YAML::Node legs = root["legs"];
    if (!legs || !legs.IsMap()) return r.Error("legs", "expected a mapping with keys LF, RF, LH, RH");
    VERTEBRA_RETURN_IF_ERROR(CheckKeys(r, legs, "legs", {"LF", "RF", "LH", "RH"}));
    for (int foot = 0; foot < kNumFeet; ++foot) {
      const std::string f = std::string("legs.") + FootName(foot);
      const YAML::Node leg = legs[FootName(foot)];
      if (!leg || !leg.IsMap()) return r.Error(f, "missing (every robot needs LF, RF, LH and RH)");
      VERTEBRA_RETURN_IF_ERROR(CheckKeys(r, leg, f, {"joints", "nominal", "foot", "range_of_motion"}));
      LegSpec& ls = spec.legs[foot];
      VERTEBRA_RETURN_IF_ERROR(r.Strings(leg["joints"], f + ".joints", &ls.joints));
      if (ls.joints.size() < 2)
        return r.Error(f + ".joints", "a leg needs at least 2 joints, got " + std::to_string(ls.joints.size()));
      VERTEBRA_RETURN_IF_ERROR(r.Doubles(leg["nominal"], f + ".nominal", &ls.nominal));
      VERTEBRA_RETURN_IF_ERROR(CheckBound(r, f + ".nominal", ls.nominal, limits::kMaxAngle, "rad"));
      if (ls.nominal.size() != ls.joints.size())
        return r.Error(f + ".nominal", "expected " + std::to_string(ls.joints.size()) +
                                           " values (one per leg joint), got " +
                                           std::to_string(ls.nominal.size()));
      const YAML::Node foot_node = leg["foot"];
      if (!foot_node || !foot_node.IsMap()) return r.Error(f + ".foot", "expected a mapping with 'link'");
      VERTEBRA_RETURN_IF_ERROR(CheckKeys(r, foot_node, f + ".foot", {"link", "offset"}));
      VERTEBRA_RETURN_IF_ERROR(r.String(foot_node["link"], f + ".foot.link", &ls.foot_link));
      if (foot_node["offset"])
        VERTEBRA_RETURN_IF_ERROR(r.Vector3(foot_node["offset"], f + ".foot.offset", &ls.foot_offset));
      VERTEBRA_RETURN_IF_ERROR(CheckBound(r, f + ".foot.offset", ls.foot_offset, limits::kMaxRobotLength, "m"));
      const YAML::Node rom = leg["range_of_motion"];
      if (!rom || !rom.IsMap())
        return r.Error(f + ".range_of_motion", "expected a mapping with 'center' and 'half_extents'");
      VERTEBRA_RETURN_IF_ERROR(CheckKeys(r, rom, f + ".range_of_motion", {"center", "half_extents"}));
      VERTEBRA_RETURN_IF_ERROR(r.Vector3(rom["center"], f + ".range_of_motion.center", &ls.rom.center));
      VERTEBRA_RETURN_IF_ERROR(
          r.Vector3(rom["half_extents"], f + ".range_of_motion.half_extents", &ls.rom.half_extents));
      VERTEBRA_RETURN_IF_ERROR(
          CheckBound(r, f + ".range_of_motion.center", ls.rom.center, limits::kMaxRobotLength, "m"));
      VERTEBRA_RETURN_IF_ERROR(
          CheckBound(r, f + ".range_of_motion.half_extents", ls.rom.half_extents, limits::kMaxRobotLength, "m"));
      if ((ls.rom.half_extents.array() <= 0.0).any())
        return r.Error(f + ".range_of_motion.half_extents", "every half extent must be > 0");
    }
    if (root["friction_coefficient"]) {
      VERTEBRA_RETURN_IF_ERROR(r.Double(root["friction_coefficient"], "friction_coefficient", &spec.friction));
    }
    if (!(spec.friction > 0.0) || spec.friction > limits::kMaxFriction)
      return r.Error("friction_coefficient", "must be > 0 and at most " + std::to_string(static_cast<int>(limits::kMaxFriction)));
    VERTEBRA_RETURN_IF_ERROR(r.Double(root["max_normal_force"], "max_normal_force", &spec.max_normal_force));
    if (!(spec.max_normal_force > 0.0) || spec.max_normal_force > limits::kMaxPlanValue)
      return r.Error("max_normal_force", "must be > 0 and at most 1e9 [N]");
    if (const YAML::Node lim = root["joint_limits"]) {
      if (!lim.IsMap()) return r.Error("joint_limits", "expected a mapping from joint name to limits");
      VERTEBRA_RETURN_IF_ERROR(CheckScalarKeys(r, lim, "joint_limits"));
      for (const auto& kv : lim) {
        const std::string name = kv.first.as<std::string>();
        const std::string f = "joint_limits." + name;
        if (!kv.second.IsMap()) return r.Error(f, "expected a mapping of lower/upper/velocity/acceleration/effort");
        VERTEBRA_RETURN_IF_ERROR(CheckKeys(r, kv.second, f, {"lower", "upper", "velocity", "acceleration", "effort"}));
        LimitOverride o;
        auto read = [&](const char* key, std::optional<double>* dst) -> Status {
          if (!kv.second[key]) return Status::Ok();
          double v;
          VERTEBRA_RETURN_IF_ERROR(r.Double(kv.second[key], f + "." + key, &v));
          *dst = v;
          return Status::Ok();
        };
        VERTEBRA_RETURN_IF_ERROR(read("lower", &o.lower));
        VERTEBRA_RETURN_IF_ERROR(read("upper", &o.upper));
        VERTEBRA_RETURN_IF_ERROR(read("velocity", &o.velocity));
        VERTEBRA_RETURN_IF_ERROR(read("acceleration", &o.acceleration));
        VERTEBRA_RETURN_IF_ERROR(read("effort", &o.effort));
        for (auto* v : {&o.lower, &o.upper, &o.velocity, &o.acceleration, &o.effort})
          if (*v && std::abs(**v) > limits::kMaxPlanValue) return r.Error(f, "limits must be within [-1e9, 1e9]");
        if (o.lower && o.upper && *o.lower > *o.upper) return r.Error(f, "lower must be <= upper");
        for (auto* pos : {&o.velocity, &o.acceleration, &o.effort})
          if (*pos && !(**pos > 0.0)) return r.Error(f, "velocity, acceleration and effort limits must be > 0");
        spec.limits[name] = o;
      }
    }
    if (root["inertia_exceptions"]) {
      std::vector<std::string> links;
      VERTEBRA_RETURN_IF_ERROR(r.Strings(root["inertia_exceptions"], "inertia_exceptions", &links));
      spec.inertia_exceptions.insert(links.begin(), links.end());
    }
    if (const YAML::Node lumped = root["lumped_joint_positions"]) {
      if (!lumped.IsMap()) return r.Error("lumped_joint_positions", "expected a mapping from joint name to position");
      VERTEBRA_RETURN_IF_ERROR(CheckScalarKeys(r, lumped, "lumped_joint_positions"));
      for (const auto& kv : lumped) {
        const std::string name = kv.first.as<std::string>();
        double v;
        VERTEBRA_RETURN_IF_ERROR(r.Double(kv.second, "lumped_joint_positions." + name, &v));
        if (std::abs(v) > limits::kMaxAngle)
          return r.Error("lumped_joint_positions." + name, "must be within [-100, 100] rad or m");
        spec.lumped_positions[name] = v;
      }
    }
  } catch (const YAML::Exception& e) {
    return InvalidArgument(path + ": malformed role file: " + e.what());
  }
  return spec;
}

}  // namespace vertebra::internal
