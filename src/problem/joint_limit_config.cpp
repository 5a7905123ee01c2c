#include "vertebra/problem/joint_limit_config.h"

#include <cmath>

#include <yaml-cpp/yaml.h>

#include "../common/yaml_reader.h"

namespace vertebra {

Status JointLimitConfig::Validate() const {
  auto err = [](const std::string& key, const std::string& what) {
    return InvalidArgument("field 'joint_limits." + key + "': " + what);
  };
  auto positive = [&](const char* key, double v, double max) -> Status {
    if (!std::isfinite(v) || !(v > 0.0) || v > max)
      return err(key, "must be a finite number in (0, " + std::to_string(max) + "], got " + std::to_string(v));
    return Status::Ok();
  };
  VERTEBRA_RETURN_IF_ERROR(positive("effort_scale", effort_scale, 100.0));
  VERTEBRA_RETURN_IF_ERROR(positive("velocity_scale", velocity_scale, 100.0));
  if (!std::isfinite(position_margin) || position_margin < 0.0 || position_margin > 0.5)
    return err("position_margin", "must be in [0, 0.5] rad, got " + std::to_string(position_margin));
  if (!std::isfinite(min_knee_bend) || min_knee_bend < 0.01 || min_knee_bend > 1.0)
    return err("min_knee_bend", "must be in [0.01, 1] rad, got " + std::to_string(min_knee_bend));
  VERTEBRA_RETURN_IF_ERROR(positive("dense_tolerance.position", dense_tol_position, 1.0));
  VERTEBRA_RETURN_IF_ERROR(positive("dense_tolerance.velocity", dense_tol_velocity, 100.0));
  VERTEBRA_RETURN_IF_ERROR(positive("dense_tolerance.torque", dense_tol_torque, 1e4));
  return Status::Ok();
}

Status ParseJointLimitConfig(const YAML::Node& n, const std::string& file, JointLimitConfig* c) {
  internal::YamlReader r(file);
  if (!n.IsMap()) return r.Error("joint_limits", "expected a mapping");
  VERTEBRA_RETURN_IF_ERROR(internal::CheckKeys(r, n, "joint_limits",
      {"leg_position", "leg_velocity", "leg_torque", "torso_torque", "effort_scale", "velocity_scale",
       "position_margin", "min_knee_bend", "dense_tolerance"}));
  auto boolean = [&](const char* key, bool* v) -> Status {
    if (!n[key]) return Status::Ok();
    try {
      *v = n[key].as<bool>();
    } catch (const YAML::Exception&) {
      return r.Error(std::string("joint_limits.") + key, "expected true or false");
    }
    return Status::Ok();
  };
  auto num = [&](const YAML::Node& m, const std::string& field, double* v) -> Status {
    if (!m) return Status::Ok();
    return r.Double(m, field, v);
  };
  VERTEBRA_RETURN_IF_ERROR(boolean("leg_position", &c->leg_position));
  VERTEBRA_RETURN_IF_ERROR(boolean("leg_velocity", &c->leg_velocity));
  VERTEBRA_RETURN_IF_ERROR(boolean("leg_torque", &c->leg_torque));
  VERTEBRA_RETURN_IF_ERROR(boolean("torso_torque", &c->torso_torque));
  VERTEBRA_RETURN_IF_ERROR(num(n["effort_scale"], "joint_limits.effort_scale", &c->effort_scale));
  VERTEBRA_RETURN_IF_ERROR(num(n["velocity_scale"], "joint_limits.velocity_scale", &c->velocity_scale));
  VERTEBRA_RETURN_IF_ERROR(num(n["position_margin"], "joint_limits.position_margin", &c->position_margin));
  VERTEBRA_RETURN_IF_ERROR(num(n["min_knee_bend"], "joint_limits.min_knee_bend", &c->min_knee_bend));
  if (const YAML::Node t = n["dense_tolerance"]) {
    VERTEBRA_RETURN_IF_ERROR(
        internal::CheckKeys(r, t, "joint_limits.dense_tolerance", {"position", "velocity", "torque"}));
    VERTEBRA_RETURN_IF_ERROR(num(t["position"], "joint_limits.dense_tolerance.position", &c->dense_tol_position));
    VERTEBRA_RETURN_IF_ERROR(num(t["velocity"], "joint_limits.dense_tolerance.velocity", &c->dense_tol_velocity));
    VERTEBRA_RETURN_IF_ERROR(num(t["torque"], "joint_limits.dense_tolerance.torque", &c->dense_tol_torque));
  }
  return Status::Ok();
}

}  // namespace vertebra
