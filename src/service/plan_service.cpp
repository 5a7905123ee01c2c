#include "vertebra/service/plan_service.h"

#include <cmath>
#include <set>
#include <sstream>

#include "vertebra/problem/gait.h"
#include "vertebra/terrain/height_map.h"
#include "vertebra/terrain/terrain_factory.h"

namespace vertebra::service {
namespace {

using Vec3Msg = vertebra_msgs::msg::Vec3;

Vec3Msg ToIdl(const Vec3& v) {
  Vec3Msg out;
  out.x(v.x());
  out.y(v.y());
  out.z(v.z());
  return out;
}
Vec3 FromIdl(const Vec3Msg& v) { return Vec3(v.x(), v.y(), v.z()); }

std::string Num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

// Collects the first error and the field it names.
class Checker {
 public:
  bool ok() const { return status_.ok(); }
  const Status& status() const { return status_; }
  const std::string& field() const { return field_; }

  void Fail(const std::string& field, const std::string& what) {
    if (!ok()) return;
    field_ = field;
    status_ = InvalidArgument("field '" + field + "': " + what);
  }
  void FailWith(const std::string& field, const Status& status) {
    if (!ok()) return;
    field_ = field;
    status_ = InvalidArgument("field '" + field + "': " + status.message());
  }
  void Finite(const std::string& field, double v) {
    if (!std::isfinite(v)) Fail(field, "must be a finite number, got " + Num(v));
  }
  void Finite(const std::string& field, const Vec3Msg& v) {
    Finite(field + ".x", v.x());
    Finite(field + ".y", v.y());
    Finite(field + ".z", v.z());
  }
  void Id(const std::string& field, const std::string& s, bool allow_empty) {
    if (s.size() > kMaxIdLength) {
      Fail(field, std::to_string(s.size()) + " characters, expected at most " + std::to_string(kMaxIdLength));
    } else if (!allow_empty && s.empty()) {
      Fail(field, "must not be empty");
    } else {
      for (unsigned char c : s) {
        if (c < 0x20 || c == 0x7f) {
          Fail(field, "contains a control character");
          break;
        }
      }
    }
  }

 private:
  Status status_;
  std::string field_;
};

// ProblemConfig::Validate() names fields as in the YAML schema; the request
// names them as in the IDL.
std::string ConfigFieldToRequestField(const std::string& f) {
  for (const char* prefix : {"discretization.", "bounds.", "costs.", "solver."}) {
    const std::string p(prefix);
    if (f.rfind(p, 0) == 0) return "options." + f.substr(p.size());
  }
  if (f == "output.rate") return "options.output_rate";
  if (f == "friction_coefficient") return "options.friction_coefficient";
  if (f.rfind("initial.", 0) == 0) return "initial_" + f.substr(8);
  if (f == "goal.x") return "goal_x";
  if (f == "goal.y") return "goal_y";
  if (f == "goal.yaw") return "goal_yaw";
  if (f.rfind("reference.points", 0) == 0) return "reference" + f.substr(16);
  return f;
}

std::string FieldFromMessage(const std::string& message) {
  const std::string key = "field '";
  const size_t a = message.find(key);
  if (a == std::string::npos) return "";
  const size_t b = message.find('\'', a + key.size());
  if (b == std::string::npos) return "";
  return message.substr(a + key.size(), b - a - key.size());
}

}  // namespace

const char* PlanCodeName(int32_t code) {
  switch (code) {
    case kPlanOk: return "success";
    case kPlanInternal: return "internal_error";
    case kPlanBadRequest: return "bad_request";
    case kPlanInfeasible: return "infeasible";
    case kPlanTimeLimit: return "time_limit";
    case kPlanBusy: return "busy";
    case kPlanCancelled: return "cancelled";
    default: return "unknown";
  }
}

Result<PlanService::Request> MakePlanRequest(const ProblemConfig& c, double deadline_s,
                                             const std::string& request_id) {
  PlanService::Request r;
  if (!c.gaits_file.empty()) {
    return InvalidArgument("field 'gaits_file': cannot be sent to a server (servers use the built-in gait durations)");
  }
  r.request_id(request_id);
  r.robot(c.robot);
  r.rigid(c.rigid);
  r.initial_position(ToIdl(c.initial_position));
  r.initial_yaw(c.initial_yaw);
  r.initial_velocity(ToIdl(c.initial_velocity));
  r.distance(c.distance);
  r.has_goal_xy(c.goal_xy.has_value());
  if (c.goal_xy) {
    r.goal_x(c.goal_xy->x());
    r.goal_y(c.goal_xy->y());
  }
  r.has_goal_yaw(c.goal_yaw.has_value());
  if (c.goal_yaw) r.goal_yaw(*c.goal_yaw);
  r.final_at_rest(c.final_at_rest);
  r.gait(c.gait);
  r.duration(c.duration);

  vertebra_msgs::msg::Terrain& t = r.terrain();
  t.name(c.terrain);
  for (const auto& [key, value] : c.terrain_params.values) {
    vertebra_msgs::msg::TerrainParam p;
    p.key(key);
    p.value(value);
    t.params().push_back(p);
  }
  std::shared_ptr<const HeightMapGrid> grid = c.terrain_params.grid;
  if (!c.terrain_params.file.empty()) {
    auto map = HeightMapTerrain::LoadFile(c.terrain_params.file);
    if (!map.ok()) return map.status().WithContext("field 'terrain.file'");
    auto g = std::make_shared<HeightMapGrid>();
    g->origin_x = (*map)->origin_x();
    g->origin_y = (*map)->origin_y();
    g->resolution = (*map)->resolution();
    g->rows = (*map)->rows();
    g->cols = (*map)->cols();
    for (int j = 0; j < g->rows; ++j)
      for (int i = 0; i < g->cols; ++i) g->heights.push_back((*map)->sample(i, j));
    if ((*map)->friction_coefficient() && !c.terrain_params.values.count("friction_coefficient")) {
      vertebra_msgs::msg::TerrainParam p;
      p.key("friction_coefficient");
      p.value(*(*map)->friction_coefficient());
      t.params().push_back(p);
    }
    grid = g;
  }
  if (grid) {
    t.has_height_map(true);
    vertebra_msgs::msg::HeightMap& h = t.height_map();
    h.origin_x(grid->origin_x);
    h.origin_y(grid->origin_y);
    h.resolution(grid->resolution);
    h.rows(static_cast<uint32_t>(std::max(0, grid->rows)));
    h.cols(static_cast<uint32_t>(std::max(0, grid->cols)));
    h.heights(grid->heights);
  }

  vertebra_msgs::msg::PlanOptions& o = r.options();
  o.base_node_dt(c.base_node_dt);
  o.dynamics_dt(c.dynamics_dt);
  o.dynamics_both_sides(c.dynamics_both_sides);
  o.rom_dt(c.rom_dt);
  o.contact_dt(c.contact_dt);
  o.swing_pieces(c.swing_pieces);
  o.stance_force_pieces(c.stance_force_pieces);
  o.base_height_min(c.base_height_min);
  o.base_height_max(c.base_height_max);
  o.roll_max(c.roll_max);
  o.pitch_max(c.pitch_max);
  o.foot_separation_min(c.foot_separation_min);
  o.swing_clearance(c.swing_clearance);
  o.force_smoothness(c.force_smoothness);
  o.base_smoothness(c.base_smoothness);
  o.acceleration_jump(c.acceleration_jump);
  o.tolerance(c.tolerance);
  o.max_outer_iterations(c.max_outer_iterations);
  o.max_inner_iterations(c.max_inner_iterations);
  o.max_time(c.max_time);
  o.threads(c.threads);
  o.sparse_library(c.sparse_library);
  o.output_rate(c.output_rate);
  o.has_friction_coefficient(c.friction_coefficient.has_value());
  if (c.friction_coefficient) o.friction_coefficient(*c.friction_coefficient);

  for (const ReferencePoint& p : c.reference) {
    vertebra_msgs::msg::ReferencePoint q;
    q.t(p.t);
    q.position(ToIdl(p.position));
    q.has_euler(p.euler.has_value());
    if (p.euler) q.euler(ToIdl(*p.euler));
    r.reference().push_back(q);
  }
  r.reference_position_weight(c.reference_position_weight);
  r.reference_orientation_weight(c.reference_orientation_weight);
  r.deadline_s(deadline_s);
  return r;
}

Result<ProblemConfig> PlanRequestToConfig(const PlanService::Request& r, std::string* field) {
  Checker k;
  ProblemConfig c;
  auto fail = [&]() -> Result<ProblemConfig> {
    if (field) *field = k.field();
    return k.status();
  };

  k.Id("request_id", r.request_id(), true);
  if (!r.problem_yaml().empty()) {  // the problem-file schema and loader, nothing else
    if (!k.ok()) return fail();
    if (r.problem_yaml().size() > kMaxProblemYamlBytes) {
      k.Fail("problem_yaml", std::to_string(r.problem_yaml().size()) + " bytes, expected at most " +
                                 std::to_string(kMaxProblemYamlBytes));
      return fail();
    }
    Status loaded = ParseProblemYaml(r.problem_yaml(), "problem_yaml", &c);
    if (loaded.ok() && !c.gaits_file.empty()) {
      loaded = InvalidArgument("field 'gaits_file': servers read no files named by a request");
    }
    if (loaded.ok() && !c.terrain_params.file.empty()) {
      loaded = InvalidArgument("field 'terrain.file': servers read no files named by a request; give the "
                               "height map inline (the request's terrain.height_map)");
    }
    if (loaded.ok()) loaded = c.Validate();
    if (!loaded.ok()) {
      const std::string inner = FieldFromMessage(loaded.message());
      k.Fail(inner.empty() ? "problem_yaml" : "problem_yaml." + inner, loaded.message());
      return fail();
    }
    if (!(r.deadline_s() >= 0.0 && r.deadline_s() <= kMaxDeadlineS)) {
      k.Fail("deadline_s", "must be in [0, " + Num(kMaxDeadlineS) + "] s (0: server default), got " + Num(r.deadline_s()));
      return fail();
    }
    return c;
  }
  k.Id("robot", r.robot(), false);
  k.Id("gait", r.gait(), false);
  if (!k.ok()) return fail();
  if (!GaitTypeFromName(r.gait()).ok()) {
    std::string names;
    for (GaitType g : AllGaits()) names += std::string(names.empty() ? "" : ", ") + GaitName(g);
    k.Fail("gait", "unknown gait '" + r.gait() + "', expected one of " + names);
  }
  k.Finite("initial_position", r.initial_position());
  k.Finite("initial_yaw", r.initial_yaw());
  k.Finite("initial_velocity", r.initial_velocity());
  k.Finite("distance", r.distance());
  if (r.has_goal_xy()) {
    k.Finite("goal_x", r.goal_x());
    k.Finite("goal_y", r.goal_y());
    if (k.ok() && (std::abs(r.goal_x()) > 1000.0 || std::abs(r.goal_y()) > 1000.0))
      k.Fail("goal_x", "goal must lie within 1000 m of the origin");
  }
  if (r.has_goal_yaw()) k.Finite("goal_yaw", r.goal_yaw());
  k.Finite("duration", r.duration());
  if (k.ok() && !(r.duration() > 0.0)) k.Fail("duration", "must be > 0 s, got " + Num(r.duration()));
  if (k.ok() && (std::abs(r.initial_position().x()) > 1000.0 || std::abs(r.initial_position().y()) > 1000.0))
    k.Fail("initial_position", "must lie within 1000 m of the origin");
  if (!k.ok()) return fail();

  // Terrain.
  const vertebra_msgs::msg::Terrain& t = r.terrain();
  k.Id("terrain.name", t.name(), false);
  if (!k.ok()) return fail();
  {
    const auto names = TerrainNames();
    if (std::find(names.begin(), names.end(), t.name()) == names.end()) {
      std::string list;
      for (const auto& n : names) list += std::string(list.empty() ? "" : ", ") + n;
      k.Fail("terrain.name", "unknown terrain '" + t.name() + "', expected one of " + list);
    }
  }
  if (t.params().size() > kMaxTerrainParams) {
    k.Fail("terrain.params", std::to_string(t.params().size()) + " entries, expected at most " +
                                 std::to_string(kMaxTerrainParams));
  }
  if (!k.ok()) return fail();
  for (size_t i = 0; i < t.params().size() && k.ok(); ++i) {
    const std::string f = "terrain.params[" + std::to_string(i) + "]";
    k.Id(f + ".key", t.params()[i].key(), false);
    k.Finite(f + ".value", t.params()[i].value());
    if (k.ok() && !c.terrain_params.values.emplace(t.params()[i].key(), t.params()[i].value()).second)
      k.Fail(f + ".key", "duplicate key '" + t.params()[i].key() + "'");
  }
  if (!k.ok()) return fail();
  if (t.has_height_map()) {
    const vertebra_msgs::msg::HeightMap& h = t.height_map();
    if (t.name() != "height_map") k.Fail("terrain.has_height_map", "only terrain 'height_map' takes a height map");
    k.Finite("terrain.height_map.origin_x", h.origin_x());
    k.Finite("terrain.height_map.origin_y", h.origin_y());
    k.Finite("terrain.height_map.resolution", h.resolution());
    if (k.ok() && !(h.resolution() > 0.0)) k.Fail("terrain.height_map.resolution", "must be > 0");
    if (k.ok() && (h.rows() < 2 || h.cols() < 2 || h.rows() > kMaxHeightMapSamples || h.cols() > kMaxHeightMapSamples))
      k.Fail("terrain.height_map.rows", "rows and cols must be in 2.." + std::to_string(kMaxHeightMapSamples));
    if (k.ok() && static_cast<uint64_t>(h.rows()) * h.cols() > kMaxHeightMapSamples)
      k.Fail("terrain.height_map.rows", "rows * cols must be at most " + std::to_string(kMaxHeightMapSamples));
    if (k.ok() && h.heights().size() != static_cast<size_t>(h.rows()) * h.cols())
      k.Fail("terrain.height_map.heights", std::to_string(h.heights().size()) + " values, expected rows * cols = " +
                                               std::to_string(static_cast<size_t>(h.rows()) * h.cols()));
    for (size_t i = 0; i < h.heights().size() && k.ok(); ++i) {
      if (!std::isfinite(h.heights()[i]))
        k.Fail("terrain.height_map.heights[" + std::to_string(i) + "]", "must be a finite number");
    }
    if (!k.ok()) return fail();
    auto g = std::make_shared<HeightMapGrid>();
    g->origin_x = h.origin_x();
    g->origin_y = h.origin_y();
    g->resolution = h.resolution();
    g->rows = static_cast<int>(h.rows());
    g->cols = static_cast<int>(h.cols());
    g->heights = h.heights();
    c.terrain_params.grid = g;
  } else if (t.name() == "height_map") {
    k.Fail("terrain.height_map", "terrain 'height_map' needs an inline height map (has_height_map = true)");
    return fail();
  }
  {
    // Unknown parameter names and out-of-range values, named by the factory.
    auto made = MakeTerrain(t.name(), c.terrain_params);
    if (!made.ok()) {
      std::string f = "terrain.params";
      const std::string fld = FieldFromMessage(made.status().message());
      for (size_t i = 0; i < t.params().size(); ++i)
        if (t.params()[i].key() == fld) f = "terrain.params[" + std::to_string(i) + "]";
      if (fld.empty() && t.has_height_map()) f = "terrain.height_map";
      k.Fail(f, made.status().message());
      return fail();
    }
  }
  c.terrain = t.name();

  // Options.
  const vertebra_msgs::msg::PlanOptions& o = r.options();
  const std::pair<const char*, double> doubles[] = {
      {"options.base_node_dt", o.base_node_dt()},   {"options.dynamics_dt", o.dynamics_dt()},
      {"options.rom_dt", o.rom_dt()},               {"options.contact_dt", o.contact_dt()},
      {"options.base_height_min", o.base_height_min()}, {"options.base_height_max", o.base_height_max()},
      {"options.roll_max", o.roll_max()},           {"options.pitch_max", o.pitch_max()},
      {"options.foot_separation_min", o.foot_separation_min()}, {"options.swing_clearance", o.swing_clearance()},
      {"options.force_smoothness", o.force_smoothness()}, {"options.base_smoothness", o.base_smoothness()},
      {"options.acceleration_jump", o.acceleration_jump()}, {"options.tolerance", o.tolerance()},
      {"options.max_time", o.max_time()},           {"options.output_rate", o.output_rate()},
      {"reference_position_weight", r.reference_position_weight()},
      {"reference_orientation_weight", r.reference_orientation_weight()},
      {"deadline_s", r.deadline_s()}};
  for (const auto& [name, v] : doubles) k.Finite(name, v);
  if (o.has_friction_coefficient()) k.Finite("options.friction_coefficient", o.friction_coefficient());
  k.Id("options.sparse_library", o.sparse_library(), false);
  if (!k.ok()) return fail();
  // Sizes that would make the problem huge: every constraint point costs memory.
  const double min_dt = 1e-3;
  for (const auto& [name, v] : {std::pair<const char*, double>{"options.base_node_dt", o.base_node_dt()},
                                {"options.dynamics_dt", o.dynamics_dt()}, {"options.rom_dt", o.rom_dt()},
                                {"options.contact_dt", o.contact_dt()}}) {
    if (v > 0.0 && v < min_dt) k.Fail(name, "must be at least " + Num(min_dt) + " s, got " + Num(v));
  }
  if (o.max_outer_iterations() > 1000) k.Fail("options.max_outer_iterations", "must be at most 1000");
  if (o.max_inner_iterations() > 100000) k.Fail("options.max_inner_iterations", "must be at most 100000");
  if (o.max_time() > kMaxDeadlineS) k.Fail("options.max_time", "must be at most " + Num(kMaxDeadlineS) + " s");
  if (r.deadline_s() < 0.0 || r.deadline_s() > kMaxDeadlineS)
    k.Fail("deadline_s", "must be in [0, " + Num(kMaxDeadlineS) + "] s (0: server default), got " + Num(r.deadline_s()));
  if (r.reference().size() > kMaxReferencePoints)
    k.Fail("reference", std::to_string(r.reference().size()) + " points, expected at most " +
                            std::to_string(kMaxReferencePoints));
  if (!k.ok()) return fail();
  for (size_t i = 0; i < r.reference().size() && k.ok(); ++i) {
    const auto& p = r.reference()[i];
    const std::string f = "reference[" + std::to_string(i) + "]";
    k.Finite(f + ".t", p.t());
    k.Finite(f + ".position", p.position());
    if (p.has_euler()) k.Finite(f + ".euler", p.euler());
    ReferencePoint q;
    q.t = p.t();
    q.position = FromIdl(p.position());
    if (p.has_euler()) q.euler = FromIdl(p.euler());
    c.reference.push_back(q);
  }
  if (!k.ok()) return fail();

  c.robot = r.robot();
  c.rigid = r.rigid();
  c.gait = r.gait();
  c.duration = r.duration();
  c.initial_position = FromIdl(r.initial_position());
  c.initial_yaw = r.initial_yaw();
  c.initial_velocity = FromIdl(r.initial_velocity());
  c.distance = r.distance();
  if (r.has_goal_xy()) c.goal_xy = Eigen::Vector2d(r.goal_x(), r.goal_y());
  if (r.has_goal_yaw()) c.goal_yaw = r.goal_yaw();
  c.final_at_rest = r.final_at_rest();
  if (o.has_friction_coefficient()) c.friction_coefficient = o.friction_coefficient();
  c.base_node_dt = o.base_node_dt();
  c.dynamics_dt = o.dynamics_dt();
  c.dynamics_both_sides = o.dynamics_both_sides();
  c.rom_dt = o.rom_dt();
  c.contact_dt = o.contact_dt();
  c.swing_pieces = o.swing_pieces();
  c.stance_force_pieces = o.stance_force_pieces();
  c.base_height_min = o.base_height_min();
  c.base_height_max = o.base_height_max();
  c.roll_max = o.roll_max();
  c.pitch_max = o.pitch_max();
  c.foot_separation_min = o.foot_separation_min();
  c.swing_clearance = o.swing_clearance();
  c.force_smoothness = o.force_smoothness();
  c.base_smoothness = o.base_smoothness();
  c.acceleration_jump = o.acceleration_jump();
  c.tolerance = o.tolerance();
  c.max_outer_iterations = o.max_outer_iterations();
  c.max_inner_iterations = o.max_inner_iterations();
  c.max_time = o.max_time();
  c.threads = o.threads();
  c.sparse_library = o.sparse_library();
  c.output_rate = o.output_rate();
  c.reference_position_weight = r.reference_position_weight();
  c.reference_orientation_weight = r.reference_orientation_weight();
  if (!std::isfinite(c.reference_position_weight) || c.reference_position_weight < 0)
    k.Fail("reference_position_weight", "must be a finite number >= 0");
  if (!std::isfinite(c.reference_orientation_weight) || c.reference_orientation_weight < 0)
    k.Fail("reference_orientation_weight", "must be a finite number >= 0");
  if (!k.ok()) return fail();

  Status valid = c.Validate();
  if (!valid.ok()) {
    std::string f = ConfigFieldToRequestField(FieldFromMessage(valid.message()));
    if (f.empty()) f = "request";
    if (field) *field = f;
    return InvalidArgument(valid.message());
    return fail();
  }
  // The number of trajectory rows a reply would carry.
  if (c.duration * c.output_rate > 1e6) {
    k.Fail("options.output_rate", "duration * output_rate must be at most 1e6 samples");
    return fail();
  }
  if (field) field->clear();
  return c;
}

std::string GoalIdHex(const std::array<uint8_t, 16>& uuid) {
  static const char* kHex = "0123456789abcdef";
  std::string out;
  for (uint8_t b : uuid) out += kHex[b >> 4], out += kHex[b & 15];
  return out;
}

PlanService::Request PlanRequestFromGoal(const vertebra_msgs::action::Plan_Goal& g, const std::string& request_id) {
  PlanService::Request r;
  r.target(g.target());
  r.request_id(request_id);
  r.robot(g.robot());
  r.rigid(g.rigid());
  r.initial_position(g.initial_position());
  r.initial_yaw(g.initial_yaw());
  r.initial_velocity(g.initial_velocity());
  r.distance(g.distance());
  r.has_goal_xy(g.has_goal_xy());
  r.goal_x(g.goal_x());
  r.goal_y(g.goal_y());
  r.has_goal_yaw(g.has_goal_yaw());
  r.goal_yaw(g.goal_yaw());
  r.final_at_rest(g.final_at_rest());
  r.gait(g.gait());
  r.duration(g.duration());
  r.terrain(g.terrain());
  r.options(g.options());
  r.reference(g.reference());
  r.reference_position_weight(g.reference_position_weight());
  r.reference_orientation_weight(g.reference_orientation_weight());
  r.deadline_s(g.deadline_s());
  r.problem_yaml(g.problem_yaml());
  return r;
}

}  // namespace vertebra::service
