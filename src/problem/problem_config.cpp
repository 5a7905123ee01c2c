#include "vertebra/problem/problem_config.h"

#include <algorithm>
#include <charconv>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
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

Status Finite(const std::string& field, double v) {
  if (!std::isfinite(v)) return FieldError(field, "must be finite, got " + Num(v));
  return Status::Ok();
}

template <class T> const char* TypeName();
template <> const char* TypeName<bool>() { return "bool"; }
template <> const char* TypeName<int>() { return "integer"; }
template <> const char* TypeName<double>() { return "number"; }
template <> const char* TypeName<std::string>() { return "string"; }
template <> const char* TypeName<Vec3>() { return "[x, y, z]"; }
template <> const char* TypeName<std::optional<double>>() { return "number (optional)"; }

std::vector<std::string> Split(const std::string& path, char delimiter = '.') {
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string seg; std::getline(ss, seg, delimiter);) parts.push_back(seg);
  return parts;
}

}  // namespace

// ----------------------------------------------------------------- the table

const std::vector<OptionInfo>& ProblemOptions() {
  using namespace option_bounds;
  static const std::vector<OptionInfo> table = {
#define VERTEBRA_OPTION_INFO(type, member, path, default_value, unit, bounds, doc) \
  {path, &ProblemConfig::member, unit, bounds, doc, TypeName<type>()},
      VERTEBRA_PROBLEM_OPTIONS(VERTEBRA_OPTION_INFO)
#undef VERTEBRA_OPTION_INFO
#define VERTEBRA_JOINT_LIMIT_INFO(type, member, path, default_value, unit, bounds, doc) \
  {path, JointLimitMember<type>{&JointLimitConfig::member}, unit, bounds, doc, TypeName<type>()},
      VERTEBRA_JOINT_LIMIT_OPTIONS(VERTEBRA_JOINT_LIMIT_INFO)
#undef VERTEBRA_JOINT_LIMIT_INFO
  };
  return table;
}

const std::vector<std::string>& StructuredProblemKeys() {
  static const std::vector<std::string> keys = {"schema_version", "description", "goal.x", "goal.y",
                                                "terrain", "reference.points", "initial_state"};
  return keys;
}

namespace {

// Every known key path, table and structured, in the order unknown-key messages list them.
const std::vector<std::string>& AllKeyPaths() {
  static const std::vector<std::string> paths = [] {
    std::vector<std::string> p = {"schema_version", "description"};
    for (const OptionInfo& o : ProblemOptions()) p.push_back(o.path);
    for (const std::string& k : StructuredProblemKeys())
      if (std::find(p.begin(), p.end(), k) == p.end()) p.push_back(k);
    return p;
  }();
  return paths;
}

std::string Join(const std::string& prefix, const std::string& key) { return prefix.empty() ? key : prefix + "." + key; }

// The keys a mapping at `prefix` may hold; `*group` = whether key `prefix.k` is a mapping of further keys.
std::vector<std::string> ChildKeys(const std::string& prefix) {
  std::vector<std::string> keys;
  const std::string head = prefix.empty() ? "" : prefix + ".";
  for (const std::string& p : AllKeyPaths()) {
    if (p.compare(0, head.size(), head) != 0) continue;
    const std::string rest = p.substr(head.size());
    const std::string key = rest.substr(0, rest.find('.'));
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
  }
  return keys;
}

bool IsGroup(const std::string& path) {
  const std::string head = path + ".";
  for (const std::string& p : AllKeyPaths())
    if (p.compare(0, head.size(), head) == 0) return true;
  return false;
}

// Unknown keys at every level of the table's mappings; a group given as a non-mapping.
Status CheckTree(const internal::YamlReader& r, const YAML::Node& map, const std::string& prefix) {
  VERTEBRA_RETURN_IF_ERROR(internal::CheckKeys(r, map, prefix, ChildKeys(prefix)));
  for (const auto& kv : map) {
    const std::string path = Join(prefix, kv.first.as<std::string>());
    if (!IsGroup(path)) continue;
    if (!kv.second.IsMap()) return r.Error(path, "expected a mapping");
    VERTEBRA_RETURN_IF_ERROR(CheckTree(r, kv.second, path));
  }
  return Status::Ok();
}

// The node at a dotted path below `root` (nullopt if absent). Node::reset
// rebinds; Node::operator= would assign into the tree.
std::optional<YAML::Node> Find(const YAML::Node& root, const std::string& path) {
  YAML::Node cur;
  cur.reset(root);
  for (const std::string& seg : Split(path)) {
    if (!cur.IsMap()) return std::nullopt;
    const YAML::Node& c = cur;
    const YAML::Node next = c[seg];
    if (!next.IsDefined()) return std::nullopt;
    cur.reset(next);
  }
  return cur;
}

std::string Unit(const OptionInfo& o) { return *o.unit ? std::string(" ") + o.unit : std::string(); }

std::vector<std::string> Choices(const OptionInfo& o) { return Split(o.bounds.choices, '|'); }

// One number against its bounds; `field` names it.
Status CheckNumber(const OptionInfo& o, const std::string& field, double v, bool integer) {
  using K = OptionBounds::Kind;
  const OptionBounds& b = o.bounds;
  switch (b.kind) {
    case K::kPositive:
      if (!std::isfinite(v) || !(v > 0.0)) return FieldError(field, "must be a finite number > 0, got " + Num(v));
      if (b.hi_open && !(v < b.hi)) return FieldError(field, "must be below " + Num(b.hi) + Unit(o) + ", got " + Num(v));
      if (!b.hi_open && v > b.hi)
        return FieldError(field, "must be at most " + Num(b.hi) + Unit(o) + ", got " + Num(v));
      return Status::Ok();
    case K::kAtLeast:
      if (!std::isfinite(v) || !(v >= b.lo))
        return FieldError(field, "must be at least " + Num(b.lo) + Unit(o) + ", got " + Num(v));
      return Status::Ok();
    case K::kWithin:
      VERTEBRA_RETURN_IF_ERROR(Finite(field, v));
      if (std::abs(v) > b.hi)
        return FieldError(field, "must be within [-" + Num(b.hi) + ", " + Num(b.hi) + "]" + Unit(o) + ", got " + Num(v));
      return Status::Ok();
    case K::kRange:
      if (!std::isfinite(v) || v < b.lo || v > b.hi) {
        if (integer) return FieldError(field, "must be in " + Num(b.lo) + ".." + Num(b.hi) + ", got " + Num(v));
        return FieldError(field, "must be a finite number in [" + Num(b.lo) + ", " + Num(b.hi) + "]" + Unit(o) +
                                     ", got " + Num(v));
      }
      return Status::Ok();
    default:
      return Finite(field, v);
  }
}

Status CheckString(const OptionInfo& o, const std::string& v) {
  using K = OptionBounds::Kind;
  if (o.bounds.kind == K::kName) {
    if (v.empty()) return FieldError(o.path, "must not be empty");
    if (v.size() > limits::kMaxNameLength)
      return FieldError(o.path, std::to_string(v.size()) + " characters, expected at most " +
                                    std::to_string(limits::kMaxNameLength));
  } else if (o.bounds.kind == K::kOneOf) {
    const std::vector<std::string> choices = Choices(o);
    if (std::find(choices.begin(), choices.end(), v) != choices.end()) return Status::Ok();
    std::string list;
    for (size_t i = 0; i < choices.size(); ++i)
      list += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + ("'" + choices[i] + "'");
    return FieldError(o.path, "must be " + list + ", got '" + Clip(v) + "'");
  } else if (o.bounds.kind == K::kPath && v.size() > 4096) {
    return FieldError(o.path, std::to_string(v.size()) + " characters, expected at most 4096");
  }
  return Status::Ok();
}

struct CheckOption {
  Status* status;
  void operator()(const OptionInfo&, bool) const {}
  void operator()(const OptionInfo& o, int v) const { Set(CheckNumber(o, o.path, v, true)); }
  void operator()(const OptionInfo& o, double v) const { Set(CheckNumber(o, o.path, v, false)); }
  void operator()(const OptionInfo& o, const std::optional<double>& v) const {
    if (v) Set(CheckNumber(o, o.path, *v, false));
  }
  void operator()(const OptionInfo& o, const Vec3& v) const {
    for (int i = 0; i < 3; ++i) Set(CheckNumber(o, o.path, v[i], false));
  }
  void operator()(const OptionInfo& o, const std::string& v) const { Set(CheckString(o, v)); }
  void Set(Status s) const {
    if (status->ok() && !s.ok()) *status = std::move(s);
  }
};

// Checks that relate fields, and the structured keys.
Status ValidateRelations(const ProblemConfig& c) {
  using namespace limits;
  if (c.terrain.empty()) return FieldError("terrain", "must not be empty");
  if (c.terrain.size() > kMaxNameLength)
    return FieldError("terrain", std::to_string(c.terrain.size()) + " characters, expected at most " +
                                     std::to_string(kMaxNameLength));
  if (!IsOnTickGrid(c.duration)) return FieldError("duration", "must be a multiple of the 0.1 ms time grid");
  if (c.goal_xy) {
    for (const auto& [f, v] : {std::pair<const char*, double>{"goal.x", c.goal_xy->x()}, {"goal.y", c.goal_xy->y()}}) {
      VERTEBRA_RETURN_IF_ERROR(Finite(f, v));
      if (std::abs(v) > kMaxCoordinate)
        return FieldError(f, "must be within [-" + Num(kMaxCoordinate) + ", " + Num(kMaxCoordinate) + "] m, got " + Num(v));
    }
  }
  // Each spacing: at most T, and at most kMaxPointsPerFamily points over T
  // (each point costs constraint rows).
  for (const auto& [field, dt] : {std::pair<const char*, double>{"discretization.base_node_dt", c.base_node_dt},
                                  {"discretization.dynamics_dt", c.dynamics_dt},
                                  {"discretization.rom_dt", c.rom_dt},
                                  {"discretization.contact_dt", c.contact_dt}}) {
    if (dt > c.duration)
      return FieldError(field, "must not exceed the duration (" + Num(c.duration) + " s), got " + Num(dt));
    if (c.duration / dt > kMaxPointsPerFamily)
      return FieldError(field, Num(dt) + " s gives " + Num(std::ceil(c.duration / dt)) + " points over " +
                                   Num(c.duration) + " s, at most " + Num(kMaxPointsPerFamily) + " allowed");
  }
  if (c.base_height_min >= c.base_height_max)
    return FieldError("bounds.base_height_min", "must be below bounds.base_height_max");
  if (c.reference.size() > kMaxReferencePoints)
    return FieldError("reference.points", std::to_string(c.reference.size()) + " points, expected at most " +
                                              std::to_string(kMaxReferencePoints));
  auto within = [](const std::string& field, double v, double bound, const char* unit) -> Status {
    VERTEBRA_RETURN_IF_ERROR(Finite(field, v));
    if (std::abs(v) > bound)
      return FieldError(field, "must be within [-" + Num(bound) + ", " + Num(bound) + "] " + unit + ", got " + Num(v));
    return Status::Ok();
  };
  for (std::size_t i = 0; i < c.reference.size(); ++i) {
    const ReferencePoint& p = c.reference[i];
    const std::string f = "reference.points[" + std::to_string(i) + "]";
    if (!std::isfinite(p.t) || p.t < 0 || p.t > c.duration) return FieldError(f + ".t", "must lie within [0, duration]");
    for (int a = 0; a < 3; ++a) {
      VERTEBRA_RETURN_IF_ERROR(within(f + ".position", p.position[a], kMaxCoordinate, "m"));
      if (p.euler) VERTEBRA_RETURN_IF_ERROR(within(f + ".euler", (*p.euler)[a], kMaxAngle, "rad"));
    }
    if (i > 0 && !(p.t > c.reference[i - 1].t)) return FieldError(f + ".t", "times must increase");
  }
  return Status::Ok();
}

}  // namespace

Status ProblemConfig::Validate() const {
  Status s;
  VisitOptions(*this, CheckOption{&s});
  VERTEBRA_RETURN_IF_ERROR(s);
  if (initial_state) VERTEBRA_RETURN_IF_ERROR(initial_state->Validate());
  return ValidateRelations(*this);
}

// ------------------------------------------------------------------ loading

Status LoadProblemFile(const std::string& path, ProblemConfig* c) {
  std::string text;
  VERTEBRA_RETURN_IF_ERROR(
      ReadRegularFile(path, limits::kMaxProblemFileBytes, "problem file", &text));
  return ParseProblemYaml(text, path, c);
}

namespace {

std::string Relative(const std::string& source, const std::string& file) {
  std::filesystem::path p(file);
  if (p.is_relative()) return (std::filesystem::path(source).parent_path() / p).string();
  return file;
}

// Reads one option's node into its member.
struct ReadOption {
  const internal::YamlReader& r;
  const std::string& source;
  const YAML::Node& n;

  Status operator()(const OptionInfo& o, double* v) const { return r.Double(n, o.path, v); }
  Status operator()(const OptionInfo& o, std::optional<double>* v) const {
    double d;
    VERTEBRA_RETURN_IF_ERROR(r.Double(n, o.path, &d));
    *v = d;
    return Status::Ok();
  }
  Status operator()(const OptionInfo& o, int* v) const {
    double d;
    VERTEBRA_RETURN_IF_ERROR(r.Double(n, o.path, &d));
    if (d != std::floor(d) || std::abs(d) > 1e9)
      return r.Error(o.path, "expected an integer, got '" + n.Scalar().substr(0, 40) + "'");
    *v = static_cast<int>(d);
    return Status::Ok();
  }
  Status operator()(const OptionInfo& o, bool* v) const {
    try {
      *v = n.as<bool>();
    } catch (const YAML::Exception&) {
      return r.Error(o.path, "expected true or false");
    }
    return Status::Ok();
  }
  Status operator()(const OptionInfo& o, std::string* v) const {
    VERTEBRA_RETURN_IF_ERROR(r.String(n, o.path, v));
    if (o.bounds.kind == OptionBounds::Kind::kPath) *v = Relative(source, *v);
    return Status::Ok();
  }
  Status operator()(const OptionInfo& o, Vec3* v) const { return r.Vector3(n, o.path, v); }
};

// terrain: a name, or {name, <parameter>: number, file | grid}.
Status ReadTerrain(const internal::YamlReader& r, const YAML::Node& n, const std::string& source, ProblemConfig* c) {
  if (n.IsScalar()) {
    c->terrain = n.Scalar();
    return Status::Ok();
  }
  if (!n.IsMap()) return r.Error("terrain", "expected a name or a mapping with 'name' and parameters");
  if (n["name"]) VERTEBRA_RETURN_IF_ERROR(r.String(n["name"], "terrain.name", &c->terrain));
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) return r.Error("terrain", "keys must be plain names, not lists or mappings");
    const std::string key = kv.first.as<std::string>();
    if (key == "name") continue;
    if (key == "file") {
      VERTEBRA_RETURN_IF_ERROR(r.String(kv.second, "terrain.file", &c->terrain_params.file));
      c->terrain_params.file = Relative(source, c->terrain_params.file);
      continue;
    }
    if (key == "grid") {
      const YAML::Node& g = kv.second;
      if (!g.IsMap()) return r.Error("terrain.grid", "expected a mapping with origin, resolution, heights");
      VERTEBRA_RETURN_IF_ERROR(internal::CheckKeys(r, g, "terrain.grid", {"origin", "resolution", "heights"}));
      auto grid = std::make_shared<HeightMapGrid>();
      std::vector<double> origin;
      VERTEBRA_RETURN_IF_ERROR(r.Doubles(g["origin"], "terrain.grid.origin", &origin));
      if (origin.size() != 2) return r.Error("terrain.grid.origin", "expected 2 numbers [x, y] m");
      grid->origin_x = origin[0];
      grid->origin_y = origin[1];
      VERTEBRA_RETURN_IF_ERROR(r.Double(g["resolution"], "terrain.grid.resolution", &grid->resolution));
      const YAML::Node& rows = g["heights"];
      if (!rows || !rows.IsSequence()) return r.Error("terrain.grid.heights", "expected a list of rows");
      if (rows.size() > limits::kMaxHeightMapSamples)
        return r.Error("terrain.grid.heights", std::to_string(rows.size()) + " rows, expected at most " +
                                                   std::to_string(limits::kMaxHeightMapSamples) + " samples");
      grid->rows = static_cast<int>(rows.size());
      std::vector<double> row;
      for (std::size_t j = 0; j < rows.size(); ++j) {
        const std::string f = "terrain.grid.heights[" + std::to_string(j) + "]";
        VERTEBRA_RETURN_IF_ERROR(r.Doubles(rows[j], f, &row));
        if (j == 0) grid->cols = static_cast<int>(row.size());
        if (static_cast<int>(row.size()) != grid->cols)
          return r.Error(f, std::to_string(row.size()) + " values, expected " + std::to_string(grid->cols) +
                                " (as row 0)");
        if (grid->heights.size() + row.size() > limits::kMaxHeightMapSamples)
          return r.Error("terrain.grid.heights",
                         "more than " + std::to_string(limits::kMaxHeightMapSamples) + " samples");
        grid->heights.insert(grid->heights.end(), row.begin(), row.end());
      }
      c->terrain_params.grid = grid;
      continue;
    }
    double v;
    VERTEBRA_RETURN_IF_ERROR(r.Double(kv.second, "terrain." + key, &v));
    c->terrain_params.values[key] = v;
  }
  return Status::Ok();
}

Status ReadReferencePoints(const internal::YamlReader& r, const YAML::Node& pts, ProblemConfig* c) {
  if (!pts.IsSequence()) return r.Error("reference.points", "expected a list");
  if (pts.size() > limits::kMaxReferencePoints)
    return r.Error("reference.points", std::to_string(pts.size()) + " points, expected at most " +
                                           std::to_string(limits::kMaxReferencePoints));
  c->reference.clear();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const std::string f = "reference.points[" + std::to_string(i) + "]";
    if (!pts[i].IsMap()) return r.Error(f, "expected a mapping {t, position, euler}");
    VERTEBRA_RETURN_IF_ERROR(internal::CheckKeys(r, pts[i], f, {"t", "position", "euler"}));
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
  return Status::Ok();
}

}  // namespace

Status ParseProblemYaml(const std::string& text, const std::string& path, ProblemConfig* c) {
  if (text.size() > limits::kMaxProblemFileBytes)
    return InvalidArgument(path + ": problem text of " + std::to_string(text.size()) + " bytes is over the limit of " +
                           std::to_string(limits::kMaxProblemFileBytes));
  YAML::Node root;
  VERTEBRA_RETURN_IF_ERROR(internal::LoadYaml(text, path, &root));
  if (!root.IsMap()) return InvalidArgument(path + ": expected a YAML mapping at the top level");
  internal::YamlReader r(path);
  try {
    VERTEBRA_RETURN_IF_ERROR(CheckTree(r, root, ""));
    if (root["schema_version"]) {
      double version;
      VERTEBRA_RETURN_IF_ERROR(r.Double(root["schema_version"], "schema_version", &version));
      if (version != 1.0) return r.Error("schema_version", "unsupported version (expected 1)");
    }
    Status s;
    VisitOptions(*c, [&](const OptionInfo& o, auto& value) {
      if (!s.ok()) return;
      if (const auto n = Find(root, o.path)) s = ReadOption{r, path, *n}(o, &value);
    });
    VERTEBRA_RETURN_IF_ERROR(s);
    // Structured keys (StructuredProblemKeys).
    const auto gx = Find(root, "goal.x"), gy = Find(root, "goal.y");
    if (gx || gy) {
      double x = 0.0, y = 0.0;
      if (gx) VERTEBRA_RETURN_IF_ERROR(r.Double(*gx, "goal.x", &x));
      if (gy) VERTEBRA_RETURN_IF_ERROR(r.Double(*gy, "goal.y", &y));
      c->goal_xy = Eigen::Vector2d(x, y);
    }
    if (const auto n = Find(root, "terrain")) VERTEBRA_RETURN_IF_ERROR(ReadTerrain(r, *n, path, c));
    if (const auto n = Find(root, "reference.points")) VERTEBRA_RETURN_IF_ERROR(ReadReferencePoints(r, *n, c));
    if (const auto n = Find(root, "initial_state")) {
      InitialState state;
      VERTEBRA_RETURN_IF_ERROR(ParseInitialState(*n, path, &state));
      c->initial_state = state;
    }
  } catch (const YAML::Exception& e) {
    return InvalidArgument(path + ": malformed problem file: " + e.what());
  }
  Status s = c->Validate();
  return s.ok() ? s : s.WithContext(path);
}

// ------------------------------------------------------------------ emitting

namespace {

// A YAML tree being emitted: leaves write themselves; keys keep insertion order.
struct YamlOut {
  std::vector<std::string> keys;
  std::vector<YamlOut> children;  // children[i] is keys[i]'s value
  std::function<void(YAML::Emitter&)> leaf;

  YamlOut& At(const std::string& path) {
    YamlOut* node = this;
    for (const std::string& seg : Split(path)) {
      const auto it = std::find(node->keys.begin(), node->keys.end(), seg);
      const std::size_t i = static_cast<std::size_t>(it - node->keys.begin());
      if (it == node->keys.end()) {
        node->keys.push_back(seg);
        node->children.emplace_back();
      }
      node = &node->children[i];
    }
    return *node;
  }
  void Emit(YAML::Emitter& e) const {
    if (leaf) return leaf(e);
    e << YAML::BeginMap;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      e << YAML::Key << keys[i] << YAML::Value;
      children[i].Emit(e);
    }
    e << YAML::EndMap;
  }
};

void EmitVec(YAML::Emitter& e, const double* v, int n) {
  e << YAML::Flow << YAML::BeginSeq;
  for (int i = 0; i < n; ++i) e << Num(v[i]);
  e << YAML::EndSeq;
}

struct EmitOption {
  YamlOut* out;
  void operator()(const OptionInfo& o, bool v) const {
    out->At(o.path).leaf = [v](YAML::Emitter& e) { e << (v ? "true" : "false"); };
  }
  void operator()(const OptionInfo& o, int v) const {
    out->At(o.path).leaf = [v](YAML::Emitter& e) { e << std::to_string(v); };
  }
  void operator()(const OptionInfo& o, double v) const {
    out->At(o.path).leaf = [v](YAML::Emitter& e) { e << Num(v); };
  }
  void operator()(const OptionInfo& o, const std::optional<double>& v) const {
    if (v) (*this)(o, *v);
  }
  void operator()(const OptionInfo& o, const Vec3& v) const {
    const Vec3 copy = v;
    out->At(o.path).leaf = [copy](YAML::Emitter& e) { EmitVec(e, copy.data(), 3); };
  }
  void operator()(const OptionInfo& o, const std::string& v) const {
    if (o.bounds.kind == OptionBounds::Kind::kPath && v.empty()) return;
    out->At(o.path).leaf = [v](YAML::Emitter& e) { e << YAML::DoubleQuoted << v; };
  }
};

}  // namespace

std::string ProblemConfigToYaml(const ProblemConfig& c) {
  YamlOut root;
  root.At("schema_version").leaf = [](YAML::Emitter& e) { e << "1"; };
  VisitOptions(c, EmitOption{&root});
  if (c.goal_xy) {
    const Eigen::Vector2d g = *c.goal_xy;
    root.At("goal.x").leaf = [g](YAML::Emitter& e) { e << Num(g.x()); };
    root.At("goal.y").leaf = [g](YAML::Emitter& e) { e << Num(g.y()); };
  }
  root.At("terrain").leaf = [&c](YAML::Emitter& e) {
    e << YAML::BeginMap << YAML::Key << "name" << YAML::Value << YAML::DoubleQuoted << c.terrain;
    for (const auto& [k, v] : c.terrain_params.values) e << YAML::Key << k << YAML::Value << Num(v);
    if (!c.terrain_params.file.empty())
      e << YAML::Key << "file" << YAML::Value << YAML::DoubleQuoted << c.terrain_params.file;
    if (const auto& g = c.terrain_params.grid) {
      e << YAML::Key << "grid" << YAML::Value << YAML::BeginMap;
      const double origin[2] = {g->origin_x, g->origin_y};
      e << YAML::Key << "origin" << YAML::Value;
      EmitVec(e, origin, 2);
      e << YAML::Key << "resolution" << YAML::Value << Num(g->resolution);
      e << YAML::Key << "heights" << YAML::Value << YAML::BeginSeq;
      for (int j = 0; j < g->rows; ++j) {
        const std::size_t first = static_cast<std::size_t>(j) * g->cols;
        if (first + g->cols > g->heights.size()) break;
        EmitVec(e, g->heights.data() + first, g->cols);
      }
      e << YAML::EndSeq << YAML::EndMap;
    }
    e << YAML::EndMap;
  };
  if (!c.reference.empty()) {
    root.At("reference.points").leaf = [&c](YAML::Emitter& e) {
      e << YAML::BeginSeq;
      for (const ReferencePoint& p : c.reference) {
        e << YAML::Flow << YAML::BeginMap << YAML::Key << "t" << YAML::Value << Num(p.t);
        e << YAML::Key << "position" << YAML::Value;
        EmitVec(e, p.position.data(), 3);
        if (p.euler) {
          e << YAML::Key << "euler" << YAML::Value;
          EmitVec(e, p.euler->data(), 3);
        }
        e << YAML::EndMap;
      }
      e << YAML::EndSeq;
    };
  }
  // The initial state goes last, as one JSON (flow YAML) line: a replanning client
  // sends a new state with every request, and yaml-cpp's emitter made it half of the
  // request's cost (about 0.25 of 0.45 ms). JSON numbers round-trip exactly
  // (nlohmann::json prints the shortest exact form); a state that fails its own
  // checks (a NaN, say), or whose joint names are not UTF-8 (JSON cannot hold them),
  // keeps the emitter, so the server names the field as before.
  std::string state_line;
  if (c.initial_state) {
    if (c.initial_state->Validate().ok()) {
      try {
        state_line = "initial_state: " + InitialStateToJson(*c.initial_state).dump() + "\n";
      } catch (const nlohmann::json::exception&) {
        state_line.clear();
      }
    }
    if (state_line.empty()) {
      const YAML::Node block = YAML::Load(InitialStateToYaml(*c.initial_state));
      root.At("initial_state").leaf = [block](YAML::Emitter& e) { e << block; };
    }
  }
  YAML::Emitter e;
  root.Emit(e);
  return std::string(e.c_str()) + "\n" + state_line;
}

// ------------------------------------------------------------------ docs

namespace {

// A number for people: integers in full, others shortest with a short exponent (1e-4, 1e6).
std::string DocNum(double v) {
  if (v == std::floor(v) && std::abs(v) < 1e7) return std::to_string(static_cast<long long>(v));
  std::string s = Num(v);
  for (const auto& [from, to] : {std::pair<const char*, const char*>{"e-0", "e-"}, {"e+0", "e"}, {"e+", "e"}}) {
    const size_t k = s.find(from);
    if (k != std::string::npos) s.replace(k, std::strlen(from), to);
  }
  return s;
}

struct DefaultText {
  std::string operator()(bool v) const { return v ? "`true`" : "`false`"; }
  std::string operator()(int v) const { return "`" + std::to_string(v) + "`"; }
  std::string operator()(double v) const { return "`" + DocNum(v) + "`"; }
  std::string operator()(const std::optional<double>& v) const { return v ? (*this)(*v) : "-"; }
  std::string operator()(const Vec3& v) const {
    return "`[" + DocNum(v.x()) + ", " + DocNum(v.y()) + ", " + DocNum(v.z()) + "]`";
  }
  std::string operator()(const std::string& v) const { return v.empty() ? "-" : "`" + v + "`"; }
};

std::string BoundsText(const OptionInfo& o) {
  using K = OptionBounds::Kind;
  const OptionBounds& b = o.bounds;
  switch (b.kind) {
    case K::kName: return "non-empty";
    case K::kPath: return "file";
    case K::kOneOf: {
      std::string s;
      for (const std::string& c : Choices(o)) s += (s.empty() ? "" : ", ") + ("`" + c + "`");
      return s;
    }
    case K::kPositive:
      if (std::isinf(b.hi)) return "> 0";
      return std::string("> 0, ") + (b.hi_open ? "< " : "<= ") + DocNum(b.hi);
    case K::kAtLeast: return ">= " + DocNum(b.lo);
    case K::kWithin: return "\\|v\\| <= " + DocNum(b.hi);
    case K::kRange: return (IsIntegerOption(o) ? DocNum(b.lo) + ".." + DocNum(b.hi)
                                                                              : "[" + DocNum(b.lo) + ", " + DocNum(b.hi) + "]");
    default: return "-";
  }
}

}  // namespace

std::string OptionsMarkdownTable() {
  const ProblemConfig defaults;
  std::ostringstream os;
  os << "| key | type | unit | default | bounds | meaning |\n|---|---|---|---|---|---|\n";
  for (const OptionInfo& o : ProblemOptions()) {
    std::string def;
    VisitOption(o, defaults, [&](const auto& value) { def = DefaultText{}(value); });
    os << "| `" << o.path << "` | " << o.type_name << " | " << (*o.unit ? o.unit : "-") << " | " << def << " | "
       << BoundsText(o) << " | " << o.doc << " |\n";
  }
  return os.str();
}

}  // namespace vertebra
