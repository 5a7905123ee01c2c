#include "vertebra/io/problem_json.h"

#include <algorithm>
#include <string>

namespace vertebra {

// Every option of the table (problem_options.h) at its problem-file path, then
// the structured keys; absent optionals and an empty gaits_file are left out.
nlohmann::json ProblemConfigToJson(const ProblemConfig& c) {
  nlohmann::json j = nlohmann::json::object();
  auto at = [&j](const std::string& path) -> nlohmann::json& {
    std::string pointer = "/" + path;
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    return j[nlohmann::json::json_pointer(pointer)];
  };
  struct Echo {
    decltype(at)& set;
    void operator()(const OptionInfo& o, bool v) const { set(o.path) = v; }
    void operator()(const OptionInfo& o, int v) const { set(o.path) = v; }
    void operator()(const OptionInfo& o, double v) const { set(o.path) = v; }
    void operator()(const OptionInfo& o, const std::optional<double>& v) const {
      if (v) set(o.path) = *v;
    }
    void operator()(const OptionInfo& o, const Vec3& v) const { set(o.path) = {v.x(), v.y(), v.z()}; }
    void operator()(const OptionInfo& o, const std::string& v) const {
      if (o.bounds.kind != OptionBounds::Kind::kPath || !v.empty()) set(o.path) = v;
    }
  };
  VisitOptions(c, Echo{at});
  // Structured keys (StructuredProblemKeys).
  if (c.goal_xy) at("goal.x") = c.goal_xy->x(), at("goal.y") = c.goal_xy->y();
  nlohmann::json terrain = {{"name", c.terrain}};
  for (const auto& [k, v] : c.terrain_params.values) terrain[k] = v;
  if (!c.terrain_params.file.empty()) terrain["file"] = c.terrain_params.file;
  if (const auto& g = c.terrain_params.grid) {
    nlohmann::json rows = nlohmann::json::array();
    for (int r = 0; r < g->rows; ++r) {
      nlohmann::json row = nlohmann::json::array();
      for (int i = 0; i < g->cols; ++i) {
        const std::size_t k = static_cast<std::size_t>(r) * g->cols + i;
        row.push_back(k < g->heights.size() ? g->heights[k] : 0.0);
      }
      rows.push_back(row);
    }
    terrain["grid"] = {{"origin", {g->origin_x, g->origin_y}}, {"resolution", g->resolution}, {"heights", rows}};
  }
  j["terrain"] = terrain;
  // The reference block (weights included) only with points, as plan.json always had it.
  if (c.reference.empty()) {
    j.erase("reference");
  } else {
    nlohmann::json pts = nlohmann::json::array();
    for (const auto& p : c.reference) {
      nlohmann::json q = {{"t", p.t}, {"position", {p.position.x(), p.position.y(), p.position.z()}}};
      if (p.euler) q["euler"] = {p.euler->x(), p.euler->y(), p.euler->z()};
      pts.push_back(q);
    }
    j["reference"]["points"] = pts;
  }
  return j;
}

}  // namespace vertebra
