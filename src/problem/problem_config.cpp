#include "vertebra/problem/problem_config.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "../common/yaml_reader.h"

namespace vertebra {
namespace {

Status FieldError(const std::string& field, const std::string& what) {
  return InvalidArgument("field '" + field + "': " + what);
}

Status Positive(const std::string& field, double v) {
  if (!std::isfinite(v) || !(v > 0.0)) return FieldError(field, "must be a finite number > 0, got " + std::to_string(v));
  return Status::Ok();
}

Status Finite(const std::string& field, double v) {
  if (!std::isfinite(v)) return FieldError(field, "must be finite, got " + std::to_string(v));
  return Status::Ok();
}

}  // namespace

Status ProblemConfig::Validate() const {
  if (robot.empty()) return FieldError("robot", "must name a robot id or role file");
  VERTEBRA_RETURN_IF_ERROR(Positive("duration", duration));
  if (duration > 60.0) return FieldError("duration", "must be at most 60 s, got " + std::to_string(duration));
  VERTEBRA_RETURN_IF_ERROR(Finite("distance", distance));
  if (std::abs(distance) > 100.0) return FieldError("distance", "must be within [-100, 100] m");
  for (int i = 0; i < 3; ++i) {
    VERTEBRA_RETURN_IF_ERROR(Finite("initial.position", initial_position[i]));
    VERTEBRA_RETURN_IF_ERROR(Finite("initial.velocity", initial_velocity[i]));
  }
  VERTEBRA_RETURN_IF_ERROR(Finite("initial.yaw", initial_yaw));
  if (goal_xy) {
    VERTEBRA_RETURN_IF_ERROR(Finite("goal.x", goal_xy->x()));
    VERTEBRA_RETURN_IF_ERROR(Finite("goal.y", goal_xy->y()));
  }
  if (goal_yaw) VERTEBRA_RETURN_IF_ERROR(Finite("goal.yaw", *goal_yaw));
  if (friction_coefficient) VERTEBRA_RETURN_IF_ERROR(Positive("friction_coefficient", *friction_coefficient));
  VERTEBRA_RETURN_IF_ERROR(Positive("discretization.base_node_dt", base_node_dt));
  VERTEBRA_RETURN_IF_ERROR(Positive("discretization.dynamics_dt", dynamics_dt));
  VERTEBRA_RETURN_IF_ERROR(Positive("discretization.rom_dt", rom_dt));
  VERTEBRA_RETURN_IF_ERROR(Positive("discretization.contact_dt", contact_dt));
  if (base_node_dt > duration) return FieldError("discretization.base_node_dt", "must not exceed the duration");
  if (swing_pieces < 1 || swing_pieces > 10) return FieldError("discretization.swing_pieces", "must be in 1..10");
  if (stance_force_pieces < 1 || stance_force_pieces > 10)
    return FieldError("discretization.stance_force_pieces", "must be in 1..10");
  VERTEBRA_RETURN_IF_ERROR(Positive("bounds.base_height_min", base_height_min));
  VERTEBRA_RETURN_IF_ERROR(Positive("bounds.base_height_max", base_height_max));
  if (base_height_min >= base_height_max)
    return FieldError("bounds.base_height_min", "must be below bounds.base_height_max");
  VERTEBRA_RETURN_IF_ERROR(Positive("bounds.roll_max", roll_max));
  VERTEBRA_RETURN_IF_ERROR(Positive("bounds.pitch_max", pitch_max));
  if (roll_max > 1.5 || pitch_max > 1.5) return FieldError("bounds.roll_max", "roll and pitch bounds must be below 1.5 rad");
  VERTEBRA_RETURN_IF_ERROR(Finite("bounds.foot_separation_min", foot_separation_min));
  VERTEBRA_RETURN_IF_ERROR(Finite("bounds.swing_clearance", swing_clearance));
  VERTEBRA_RETURN_IF_ERROR(Positive("bounds.max_stance_slope", max_stance_slope));
  if (max_stance_slope >= 1.5) return FieldError("bounds.max_stance_slope", "must be below 1.5 rad");
  for (const char* f : {"costs.force_smoothness", "costs.base_smoothness", "costs.acceleration_jump",
                        "costs.swing_smoothness"}) {
    const std::string name(f);
    const double v = name == "costs.force_smoothness"   ? force_smoothness
                     : name == "costs.base_smoothness"  ? base_smoothness
                     : name == "costs.swing_smoothness" ? swing_smoothness
                                                        : acceleration_jump;
    if (!std::isfinite(v) || v < 0.0) return FieldError(f, "must be a finite number >= 0");
  }
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const std::string f = "reference.points[" + std::to_string(i) + "]";
    if (!std::isfinite(reference[i].t) || reference[i].t < 0 || reference[i].t > duration)
      return FieldError(f + ".t", "must lie within [0, duration]");
    if (!reference[i].position.allFinite()) return FieldError(f + ".position", "must be finite");
    if (reference[i].euler && !reference[i].euler->allFinite()) return FieldError(f + ".euler", "must be finite");
    if (i > 0 && !(reference[i].t > reference[i - 1].t)) return FieldError(f + ".t", "times must increase");
  }
  VERTEBRA_RETURN_IF_ERROR(Positive("solver.tolerance", tolerance));
  if (max_outer_iterations < 1) return FieldError("solver.max_outer_iterations", "must be >= 1");
  if (max_inner_iterations < 1) return FieldError("solver.max_inner_iterations", "must be >= 1");
  VERTEBRA_RETURN_IF_ERROR(Positive("solver.max_time", max_time));
  if (threads < 0 || threads > 256) return FieldError("solver.threads", "must be in 0..256");
  if (sparse_library != "suite_sparse" && sparse_library != "eigen")
    return FieldError("solver.sparse_library", "must be 'suite_sparse' or 'eigen', got '" + sparse_library + "'");
  VERTEBRA_RETURN_IF_ERROR(Positive("output.rate", output_rate));
  if (output_rate > 10000.0) return FieldError("output.rate", "must be at most 10000 Hz");
  return Status::Ok();
}

Status LoadProblemFile(const std::string& path, ProblemConfig* c) {
  std::ifstream in(path);
  if (!in) return NotFound("problem file '" + path + "': cannot be opened");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseProblemYaml(ss.str(), path, c);
}

Status ParseProblemYaml(const std::string& text, const std::string& path, ProblemConfig* c) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return InvalidArgument(path + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) return InvalidArgument(path + ": expected a YAML mapping at the top level");
  internal::YamlReader r(path);
  using internal::CheckKeys;
  try {
    VERTEBRA_RETURN_IF_ERROR(CheckKeys(r, root, "",
        {"schema_version", "description", "robot", "rigid", "gait", "gaits_file", "duration", "distance",
         "initial", "goal", "final_at_rest", "terrain", "friction_coefficient", "discretization", "bounds",
         "costs", "reference", "solver", "output"}));
    auto num = [&](const YAML::Node& n, const std::string& f, double* v) -> Status {
      if (!n) return Status::Ok();
      return r.Double(n, f, v);
    };
    auto integer = [&](const YAML::Node& n, const std::string& f, int* v) -> Status {
      if (!n) return Status::Ok();
      double d;
      VERTEBRA_RETURN_IF_ERROR(r.Double(n, f, &d));
      if (d != std::floor(d)) return r.Error(f, "expected an integer");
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
          {"base_node_dt", "dynamics_dt", "dynamics_both_sides", "rom_dt", "contact_dt", "swing_pieces",
           "stance_force_pieces"}));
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
          {"tolerance", "max_outer_iterations", "max_inner_iterations", "max_time", "threads", "sparse_library"}));
      VERTEBRA_RETURN_IF_ERROR(num(n["tolerance"], "solver.tolerance", &c->tolerance));
      VERTEBRA_RETURN_IF_ERROR(integer(n["max_outer_iterations"], "solver.max_outer_iterations", &c->max_outer_iterations));
      VERTEBRA_RETURN_IF_ERROR(integer(n["max_inner_iterations"], "solver.max_inner_iterations", &c->max_inner_iterations));
      VERTEBRA_RETURN_IF_ERROR(num(n["max_time"], "solver.max_time", &c->max_time));
      VERTEBRA_RETURN_IF_ERROR(integer(n["threads"], "solver.threads", &c->threads));
      VERTEBRA_RETURN_IF_ERROR(str(n["sparse_library"], "solver.sparse_library", &c->sparse_library));
    }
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
