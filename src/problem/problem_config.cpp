#include "vertebra/problem/problem_config.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "vertebra/common/read_file.h"
#include "../common/yaml_reader.h"
#include "vertebra/common/limits.h"
#include "vertebra/common/time_grid.h"

namespace vertebra {
namespace {

// Shortest decimal that reads back to v ("1e+308", not 309 digits).
std::string Num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

using internal::Clip;

Status FieldError(const std::string& field, const std::string& what) {
  return InvalidArgument("field '" + field + "': " + what);
}

Status Positive(const std::string& field, double v) {
  if (!std::isfinite(v) || !(v > 0.0)) return FieldError(field, "must be a finite number > 0, got " + Num(v));
  return Status::Ok();
}

Status Finite(const std::string& field, double v) {
  if (!std::isfinite(v)) return FieldError(field, "must be finite, got " + Num(v));
  return Status::Ok();
}

}  // namespace

Status ProblemConfig::Validate() const {
  using namespace limits;
  auto name = [](const char* field, const std::string& v) -> Status {
    if (v.empty()) return FieldError(field, "must not be empty");
    if (v.size() > kMaxNameLength)
      return FieldError(field, std::to_string(v.size()) + " characters, expected at most " +
                                   std::to_string(kMaxNameLength));
    return Status::Ok();
  };
  // |v| <= bound (and finite).
  auto within = [](const std::string& field, double v, double bound, const char* unit) -> Status {
    VERTEBRA_RETURN_IF_ERROR(Finite(field, v));
    if (std::abs(v) > bound) return FieldError(field, "must be within [-" + Num(bound) + ", " + Num(bound) + "] " + unit + ", got " + Num(v));
    return Status::Ok();
  };
  auto at_most = [](const std::string& field, double v, double bound, const char* unit) -> Status {
    if (v > bound) return FieldError(field, "must be at most " + Num(bound) + " " + unit + ", got " + Num(v));
    return Status::Ok();
  };
  VERTEBRA_RETURN_IF_ERROR(name("robot", robot));
  VERTEBRA_RETURN_IF_ERROR(name("gait", gait));
  VERTEBRA_RETURN_IF_ERROR(name("terrain", terrain));
  VERTEBRA_RETURN_IF_ERROR(Positive("duration", duration));
  VERTEBRA_RETURN_IF_ERROR(at_most("duration", duration, kMaxDuration, "s"));
  VERTEBRA_RETURN_IF_ERROR(within("distance", distance, kMaxDistance, "m"));
  for (int i = 0; i < 3; ++i) {
    VERTEBRA_RETURN_IF_ERROR(within("initial.position", initial_position[i], kMaxCoordinate, "m"));
    VERTEBRA_RETURN_IF_ERROR(within("initial.velocity", initial_velocity[i], kMaxBaseSpeed, "m/s"));
  }
  VERTEBRA_RETURN_IF_ERROR(within("initial.yaw", initial_yaw, kMaxAngle, "rad"));
  if (goal_xy) {
    VERTEBRA_RETURN_IF_ERROR(within("goal.x", goal_xy->x(), kMaxCoordinate, "m"));
    VERTEBRA_RETURN_IF_ERROR(within("goal.y", goal_xy->y(), kMaxCoordinate, "m"));
  }
  if (goal_yaw) VERTEBRA_RETURN_IF_ERROR(within("goal.yaw", *goal_yaw, kMaxAngle, "rad"));
  if (friction_coefficient) {
    VERTEBRA_RETURN_IF_ERROR(Positive("friction_coefficient", *friction_coefficient));
    VERTEBRA_RETURN_IF_ERROR(at_most("friction_coefficient", *friction_coefficient, kMaxFriction, ""));
  }
  // Each spacing: at least kMinDiscretizationDt, at most T, and at most
  // kMaxPointsPerFamily points over T (each point costs constraint rows).
  for (const auto& [field, dt] : {std::pair<const char*, double>{"discretization.base_node_dt", base_node_dt},
                                  {"discretization.dynamics_dt", dynamics_dt},
                                  {"discretization.rom_dt", rom_dt},
                                  {"discretization.contact_dt", contact_dt}}) {
    VERTEBRA_RETURN_IF_ERROR(Positive(field, dt));
    if (dt < kMinDiscretizationDt)
      return FieldError(field, "must be at least " + Num(kMinDiscretizationDt) + " s, got " + Num(dt));
    if (dt > duration)
      return FieldError(field, "must not exceed the duration (" + Num(duration) + " s), got " + Num(dt));
    if (duration / dt > kMaxPointsPerFamily)
      return FieldError(field, Num(dt) + " s gives " + Num(std::ceil(duration / dt)) + " points over " +
                                   Num(duration) + " s, at most " + Num(kMaxPointsPerFamily) + " allowed");
  }
  if (swing_pieces < 1 || swing_pieces > kMaxPieces)
    return FieldError("discretization.swing_pieces", "must be in 1.." + std::to_string(kMaxPieces));
  if (stance_force_pieces < 1 || stance_force_pieces > kMaxPieces)
    return FieldError("discretization.stance_force_pieces", "must be in 1.." + std::to_string(kMaxPieces));
  if (cycle_rule != "speed_adaptive" && cycle_rule != "fixed")
    return FieldError("gait_cycle.rule", "must be 'speed_adaptive' or 'fixed', got '" + cycle_rule + "'");
  if (!std::isfinite(cycle_box_fraction) || cycle_box_fraction < 0.1 || cycle_box_fraction > 1.0)
    return FieldError("gait_cycle.box_fraction", "must be in [0.1, 1]");
  if (!IsOnTickGrid(duration)) return FieldError("duration", "must be a multiple of the 0.1 ms time grid");
  if (collocation_midpoints < 0 || collocation_midpoints > 5)
    return FieldError("discretization.collocation_midpoints", "must be in 0..5");
  if (max_refinements < 0 || max_refinements > 10) return FieldError("solver.max_refinements", "must be in 0..10");
  VERTEBRA_RETURN_IF_ERROR(Positive("dense_check.rate", dense_rate));
  if (dense_rate > 10000.0) return FieldError("dense_check.rate", "must be at most 10000 Hz");
  for (const auto& [f, v] : {std::pair<const char*, double>{"dense_check.tolerance.dynamics_linear", dense_tol_dynamics_linear},
                             {"dense_check.tolerance.dynamics_angular", dense_tol_dynamics_angular},
                             {"dense_check.tolerance.force", dense_tol_force},
                             {"dense_check.tolerance.position", dense_tol_position},
                             {"dense_check.tolerance.angle", dense_tol_angle},
                             {"dense_check.tolerance.torso_velocity", dense_tol_torso_velocity},
                             {"dense_check.tolerance.torso_acceleration", dense_tol_torso_acceleration}})
    VERTEBRA_RETURN_IF_ERROR(Positive(f, v));
  VERTEBRA_RETURN_IF_ERROR(Positive("bounds.base_height_min", base_height_min));
  VERTEBRA_RETURN_IF_ERROR(Positive("bounds.base_height_max", base_height_max));
  VERTEBRA_RETURN_IF_ERROR(at_most("bounds.base_height_max", base_height_max, kMaxHeightFraction, "(fraction of nominal)"));
  if (base_height_min >= base_height_max)
    return FieldError("bounds.base_height_min", "must be below bounds.base_height_max");
  VERTEBRA_RETURN_IF_ERROR(Positive("bounds.roll_max", roll_max));
  VERTEBRA_RETURN_IF_ERROR(Positive("bounds.pitch_max", pitch_max));
  if (roll_max >= kMaxTiltBound) return FieldError("bounds.roll_max", "must be below " + Num(kMaxTiltBound) + " rad");
  if (pitch_max >= kMaxTiltBound) return FieldError("bounds.pitch_max", "must be below " + Num(kMaxTiltBound) + " rad");
  VERTEBRA_RETURN_IF_ERROR(within("bounds.foot_separation_min", foot_separation_min, kMaxBoundLength, "m"));
  VERTEBRA_RETURN_IF_ERROR(within("bounds.swing_clearance", swing_clearance, kMaxBoundLength, "m"));
  VERTEBRA_RETURN_IF_ERROR(Positive("bounds.max_stance_slope", max_stance_slope));
  if (max_stance_slope >= kMaxTiltBound)
    return FieldError("bounds.max_stance_slope", "must be below " + Num(kMaxTiltBound) + " rad");
  for (const auto& [f, v] : {std::pair<const char*, double>{"costs.force_smoothness", force_smoothness},
                             {"costs.base_smoothness", base_smoothness},
                             {"costs.acceleration_jump", acceleration_jump},
                             {"costs.swing_smoothness", swing_smoothness},
                             {"reference.position_weight", reference_position_weight},
                             {"reference.orientation_weight", reference_orientation_weight}}) {
    if (!std::isfinite(v) || v < 0.0 || v > kMaxWeight)
      return FieldError(f, "must be a finite number in [0, " + Num(kMaxWeight) + "], got " + Num(v));
  }
  if (reference.size() > kMaxReferencePoints)
    return FieldError("reference.points", std::to_string(reference.size()) + " points, expected at most " +
                                              std::to_string(kMaxReferencePoints));
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const std::string f = "reference.points[" + std::to_string(i) + "]";
    if (!std::isfinite(reference[i].t) || reference[i].t < 0 || reference[i].t > duration)
      return FieldError(f + ".t", "must lie within [0, duration]");
    for (int a = 0; a < 3; ++a) {
      VERTEBRA_RETURN_IF_ERROR(within(f + ".position", reference[i].position[a], kMaxCoordinate, "m"));
      if (reference[i].euler) VERTEBRA_RETURN_IF_ERROR(within(f + ".euler", (*reference[i].euler)[a], kMaxAngle, "rad"));
    }
    if (i > 0 && !(reference[i].t > reference[i - 1].t)) return FieldError(f + ".t", "times must increase");
  }
  VERTEBRA_RETURN_IF_ERROR(Positive("solver.tolerance", tolerance));
  VERTEBRA_RETURN_IF_ERROR(at_most("solver.tolerance", tolerance, kMaxTolerance, ""));
  if (max_outer_iterations < 1 || max_outer_iterations > kMaxOuterIterations)
    return FieldError("solver.max_outer_iterations", "must be in 1.." + std::to_string(kMaxOuterIterations));
  if (max_inner_iterations < 1 || max_inner_iterations > kMaxInnerIterations)
    return FieldError("solver.max_inner_iterations", "must be in 1.." + std::to_string(kMaxInnerIterations));
  VERTEBRA_RETURN_IF_ERROR(Positive("solver.max_time", max_time));
  VERTEBRA_RETURN_IF_ERROR(at_most("solver.max_time", max_time, kMaxSolverTime, "s"));
  if (threads < 0 || threads > kMaxThreads) return FieldError("solver.threads", "must be in 0.." + std::to_string(kMaxThreads));
  if (sparse_library != "suite_sparse" && sparse_library != "eigen")
    return FieldError("solver.sparse_library", "must be 'suite_sparse' or 'eigen', got '" + Clip(sparse_library) + "'");
  VERTEBRA_RETURN_IF_ERROR(Positive("output.rate", output_rate));
  VERTEBRA_RETURN_IF_ERROR(at_most("output.rate", output_rate, kMaxOutputRate, "Hz"));
  VERTEBRA_RETURN_IF_ERROR(joint_limits.Validate());
  return Status::Ok();
}

Status LoadProblemFile(const std::string& path, ProblemConfig* c) {
  std::string text;
  VERTEBRA_RETURN_IF_ERROR(
      ReadRegularFile(path, limits::kMaxProblemFileBytes, "problem file", &text));
  return ParseProblemYaml(text, path, c);
}

Status ParseProblemYaml(const std::string& text, const std::string& path, ProblemConfig* c) {
  if (text.size() > limits::kMaxProblemFileBytes)
    return InvalidArgument(path + ": problem text of " + std::to_string(text.size()) + " bytes is over the limit of " +
                           std::to_string(limits::kMaxProblemFileBytes));
  YAML::Node root;
  VERTEBRA_RETURN_IF_ERROR(internal::LoadYaml(text, path, &root));
  if (!root.IsMap()) return InvalidArgument(path + ": expected a YAML mapping at the top level");
  internal::YamlReader r(path);
  using internal::CheckKeys;
  try {
    VERTEBRA_RETURN_IF_ERROR(CheckKeys(r, root, "",
        {"schema_version", "description", "robot", "rigid", "gait", "gaits_file", "duration", "distance",
         "initial", "goal", "final_at_rest", "terrain", "friction_coefficient", "discretization", "bounds",
         "costs", "reference", "solver", "output", "dense_check", "gait_cycle", "joint_limits"}));
    auto num = [&](const YAML::Node& n, const std::string& f, double* v) -> Status {
      if (!n) return Status::Ok();
      return r.Double(n, f, v);
    };
    auto integer = [&](const YAML::Node& n, const std::string& f, int* v) -> Status {
      if (!n) return Status::Ok();
      double d;
      VERTEBRA_RETURN_IF_ERROR(r.Double(n, f, &d));
      if (d != std::floor(d) || std::abs(d) > 1e9) return r.Error(f, "expected an integer, got '" + n.Scalar().substr(0, 40) + "'");
      *v = static_cast<int>(d);
      return Status::Ok();
    };
    auto boolean = [&](const YAML::Node& n, const std::string& f, bool* v) -> Status {
      if (!n) return Status::Ok();
      try {
        *v = n.as<bool>();
      } catch (const YAML::Exception&) {
        return r.Error(f, "expected true or false");
      }
      return Status::Ok();
    };
    auto str = [&](const YAML::Node& n, const std::string& f, std::string* v) -> Status {
      if (!n) return Status::Ok();
      return r.String(n, f, v);
    };
    if (root["schema_version"]) {
      double version;
      VERTEBRA_RETURN_IF_ERROR(r.Double(root["schema_version"], "schema_version", &version));
      if (version != 1.0) return r.Error("schema_version", "unsupported version (expected 1)");
    }
    VERTEBRA_RETURN_IF_ERROR(str(root["robot"], "robot", &c->robot));
    VERTEBRA_RETURN_IF_ERROR(boolean(root["rigid"], "rigid", &c->rigid));
    VERTEBRA_RETURN_IF_ERROR(str(root["gait"], "gait", &c->gait));
    if (const YAML::Node n = root["gait_cycle"]) {
      VERTEBRA_RETURN_IF_ERROR(CheckKeys(r, n, "gait_cycle", {"rule", "box_fraction"}));
      VERTEBRA_RETURN_IF_ERROR(str(n["rule"], "gait_cycle.rule", &c->cycle_rule));
      VERTEBRA_RETURN_IF_ERROR(num(n["box_fraction"], "gait_cycle.box_fraction", &c->cycle_box_fraction));
    }
    if (root["gaits_file"]) {
      VERTEBRA_RETURN_IF_ERROR(str(root["gaits_file"], "gaits_file", &c->gaits_file));
      std::filesystem::path p(c->gaits_file);
      if (p.is_relative()) c->gaits_file = (std::filesystem::path(path).parent_path() / p).string();
    }
    VERTEBRA_RETURN_IF_ERROR(num(root["duration"], "duration", &c->duration));
    VERTEBRA_RETURN_IF_ERROR(num(root["distance"], "distance", &c->distance));
    VERTEBRA_RETURN_IF_ERROR(boolean(root["final_at_rest"], "final_at_rest", &c->final_at_rest));
    if (const YAML::Node n = root["initial"]) {
      VERTEBRA_RETURN_IF_ERROR(CheckKeys(r, n, "initial", {"position", "yaw", "velocity"}));
      if (n["position"]) VERTEBRA_RETURN_IF_ERROR(r.Vector3(n["position"], "initial.position", &c->initial_position));
      if (n["velocity"]) VERTEBRA_RETURN_IF_ERROR(r.Vector3(n["velocity"], "initial.velocity", &c->initial_velocity));
      VERTEBRA_RETURN_IF_ERROR(num(n["yaw"], "initial.yaw", &c->initial_yaw));
    }
    if (const YAML::Node n = root["goal"]) {
      VERTEBRA_RETURN_IF_ERROR(CheckKeys(r, n, "goal", {"x", "y", "yaw"}));
      if (n["x"] || n["y"]) {
        double x = 0.0, y = 0.0;
        VERTEBRA_RETURN_IF_ERROR(num(n["x"], "goal.x", &x));
        VERTEBRA_RETURN_IF_ERROR(num(n["y"], "goal.y", &y));
        c->goal_xy = Eigen::Vector2d(x, y);
      }
      if (n["yaw"]) {
        double yaw;
        VERTEBRA_RETURN_IF_ERROR(num(n["yaw"], "goal.yaw", &yaw));
        c->goal_yaw = yaw;
      }
    }
    if (const YAML::Node n = root["terrain"]) {
      if (n.IsScalar()) {
        c->terrain = n.Scalar();
      } else if (n.IsMap()) {
        VERTEBRA_RETURN_IF_ERROR(str(n["name"], "terrain.name", &c->terrain));
        for (const auto& kv : n) {
          const std::string key = kv.first.as<std::string>();
          if (key == "name") continue;
          if (key == "file") {
            VERTEBRA_RETURN_IF_ERROR(str(kv.second, "terrain.file", &c->terrain_params.file));
            std::filesystem::path p(c->terrain_params.file);
            if (p.is_relative()) c->terrain_params.file = (std::filesystem::path(path).parent_path() / p).string();
            continue;
          }
          double v;
          VERTEBRA_RETURN_IF_ERROR(r.Double(kv.second, "terrain." + key, &v));
          c->terrain_params.values[key] = v;
        }
      } else {
        return r.Error("terrain", "expected a name or a mapping with 'name' and parameters");
      }
    }
    if (root["friction_coefficient"]) {
      double mu;
      VERTEBRA_RETURN_IF_ERROR(num(root["friction_coefficient"], "friction_coefficient", &mu));
      c->friction_coefficient = mu;
    }
    if (const YAML::Node n = root["discretization"]) {
      VERTEBRA_RETURN_IF_ERROR(CheckKeys(r, n, "discretization",
          {"base_node_dt", "dynamics_dt", "dynamics_both_sides", "collocation_midpoints", "continuous_forces",
           "rom_dt", "contact_dt", "swing_pieces", "stance_force_pieces"}));
      VERTEBRA_RETURN_IF_ERROR(integer(n["collocation_midpoints"], "discretization.collocation_midpoints",
                                       &c->collocation_midpoints));
      VERTEBRA_RETURN_IF_ERROR(boolean(n["continuous_forces"], "discretization.continuous_forces", &c->continuous_forces));
      VERTEBRA_RETURN_IF_ERROR(boolean(n["dynamics_both_sides"], "discretization.dynamics_both_sides", &c->dynamics_both_sides));
      VERTEBRA_RETURN_IF_ERROR(num(n["base_node_dt"], "discretization.base_node_dt", &c->base_node_dt));
      VERTEBRA_RETURN_IF_ERROR(num(n["dynamics_dt"], "discretization.dynamics_dt", &c->dynamics_dt));
      VERTEBRA_RETURN_IF_ERROR(num(n["rom_dt"], "discretization.rom_dt", &c->rom_dt));
      VERTEBRA_RETURN_IF_ERROR(num(n["contact_dt"], "discretization.contact_dt", &c->contact_dt));
      VERTEBRA_RETURN_IF_ERROR(integer(n["swing_pieces"], "discretization.swing_pieces", &c->swing_pieces));
      VERTEBRA_RETURN_IF_ERROR(
          integer(n["stance_force_pieces"], "discretization.stance_force_pieces", &c->stance_force_pieces));
    }
    if (const YAML::Node n = root["bounds"]) {
      VERTEBRA_RETURN_IF_ERROR(CheckKeys(r, n, "bounds",
          {"base_height_min", "base_height_max", "roll_max", "pitch_max", "foot_separation_min", "swing_clearance",
           "max_stance_slope"}));
      VERTEBRA_RETURN_IF_ERROR(num(n["max_stance_slope"], "bounds.max_stance_slope", &c->max_stance_slope));
      VERTEBRA_RETURN_IF_ERROR(num(n["base_height_min"], "bounds.base_height_min", &c->base_height_min));
      VERTEBRA_RETURN_IF_ERROR(num(n["base_height_max"], "bounds.base_height_max", &c->base_height_max));
      VERTEBRA_RETURN_IF_ERROR(num(n["roll_max"], "bounds.roll_max", &c->roll_max));
      VERTEBRA_RETURN_IF_ERROR(num(n["pitch_max"], "bounds.pitch_max", &c->pitch_max));
      VERTEBRA_RETURN_IF_ERROR(num(n["foot_separation_min"], "bounds.foot_separation_min", &c->foot_separation_min));
      VERTEBRA_RETURN_IF_ERROR(num(n["swing_clearance"], "bounds.swing_clearance", &c->swing_clearance));
    }
    if (const YAML::Node n = root["costs"]) {
      VERTEBRA_RETURN_IF_ERROR(CheckKeys(r, n, "costs", {"force_smoothness", "base_smoothness", "acceleration_jump",
                                                           "swing_smoothness"}));
      VERTEBRA_RETURN_IF_ERROR(num(n["swing_smoothness"], "costs.swing_smoothness", &c->swing_smoothness));
      VERTEBRA_RETURN_IF_ERROR(num(n["acceleration_jump"], "costs.acceleration_jump", &c->acceleration_jump));
      VERTEBRA_RETURN_IF_ERROR(num(n["force_smoothness"], "costs.force_smoothness", &c->force_smoothness));
      VERTEBRA_RETURN_IF_ERROR(num(n["base_smoothness"], "costs.base_smoothness", &c->base_smoothness));
    }
    if (const YAML::Node n = root["reference"]) {
      VERTEBRA_RETURN_IF_ERROR(CheckKeys(r, n, "reference", {"position_weight", "orientation_weight", "points"}));
      VERTEBRA_RETURN_IF_ERROR(num(n["position_weight"], "reference.position_weight", &c->reference_position_weight));
      VERTEBRA_RETURN_IF_ERROR(
          num(n["orientation_weight"], "reference.orientation_weight", &c->reference_orientation_weight));
      const YAML::Node pts = n["points"];
      if (pts && !pts.IsSequence()) return r.Error("reference.points", "expected a list");
      c->reference.clear();
      for (std::size_t i = 0; pts && i < pts.size(); ++i) {
        const std::string f = "reference.points[" + std::to_string(i) + "]";
        ReferencePoint p;
        VERTEBRA_RETURN_IF_ERROR(r.Double(pts[i]["t"], f + ".t", &p.t));
        VERTEBRA_RETURN_IF_ERROR(r.Vector3(pts[i]["position"], f + ".position", &p.position));
        if (pts[i]["euler"]) {
          Vec3 e;
          VERTEBRA_RETURN_IF_ERROR(r.Vector3(pts[i]["euler"], f + ".euler", &e));
          p.euler = e;
        }
        c->reference.push_back(p);
      }
    }
    if (const YAML::Node n = root["solver"]) {
      VERTEBRA_RETURN_IF_ERROR(CheckKeys(r, n, "solver",
          {"tolerance", "max_outer_iterations", "max_inner_iterations", "max_time", "threads", "sparse_library",
           "max_refinements"}));
      VERTEBRA_RETURN_IF_ERROR(integer(n["max_refinements"], "solver.max_refinements", &c->max_refinements));
      VERTEBRA_RETURN_IF_ERROR(num(n["tolerance"], "solver.tolerance", &c->tolerance));
      VERTEBRA_RETURN_IF_ERROR(integer(n["max_outer_iterations"], "solver.max_outer_iterations", &c->max_outer_iterations));
      VERTEBRA_RETURN_IF_ERROR(integer(n["max_inner_iterations"], "solver.max_inner_iterations", &c->max_inner_iterations));
      VERTEBRA_RETURN_IF_ERROR(num(n["max_time"], "solver.max_time", &c->max_time));
      VERTEBRA_RETURN_IF_ERROR(integer(n["threads"], "solver.threads", &c->threads));
      VERTEBRA_RETURN_IF_ERROR(str(n["sparse_library"], "solver.sparse_library", &c->sparse_library));
    }
    if (const YAML::Node n = root["dense_check"]) {
      VERTEBRA_RETURN_IF_ERROR(CheckKeys(r, n, "dense_check", {"rate", "tolerance"}));
      VERTEBRA_RETURN_IF_ERROR(num(n["rate"], "dense_check.rate", &c->dense_rate));
      if (const YAML::Node t = n["tolerance"]) {
        VERTEBRA_RETURN_IF_ERROR(CheckKeys(r, t, "dense_check.tolerance",
            {"dynamics_linear", "dynamics_angular", "force", "position", "angle", "torso_velocity",
             "torso_acceleration"}));
        VERTEBRA_RETURN_IF_ERROR(num(t["dynamics_linear"], "dense_check.tolerance.dynamics_linear",
                                     &c->dense_tol_dynamics_linear));
        VERTEBRA_RETURN_IF_ERROR(num(t["dynamics_angular"], "dense_check.tolerance.dynamics_angular",
                                     &c->dense_tol_dynamics_angular));
        VERTEBRA_RETURN_IF_ERROR(num(t["force"], "dense_check.tolerance.force", &c->dense_tol_force));
        VERTEBRA_RETURN_IF_ERROR(num(t["position"], "dense_check.tolerance.position", &c->dense_tol_position));
        VERTEBRA_RETURN_IF_ERROR(num(t["angle"], "dense_check.tolerance.angle", &c->dense_tol_angle));
        VERTEBRA_RETURN_IF_ERROR(num(t["torso_velocity"], "dense_check.tolerance.torso_velocity",
                                     &c->dense_tol_torso_velocity));
        VERTEBRA_RETURN_IF_ERROR(num(t["torso_acceleration"], "dense_check.tolerance.torso_acceleration",
                                     &c->dense_tol_torso_acceleration));
      }
    }
    if (const YAML::Node n = root["joint_limits"])
      VERTEBRA_RETURN_IF_ERROR(ParseJointLimitConfig(n, path, &c->joint_limits));
    if (const YAML::Node n = root["output"]) {
      VERTEBRA_RETURN_IF_ERROR(CheckKeys(r, n, "output", {"rate"}));
      VERTEBRA_RETURN_IF_ERROR(num(n["rate"], "output.rate", &c->output_rate));
    }
  } catch (const YAML::Exception& e) {
    return InvalidArgument(path + ": malformed problem file: " + e.what());
  }
  Status s = c->Validate();
  return s.ok() ? s : s.WithContext(path);
}

}  // namespace vertebra
