// vertebra-view generator, inputs: display rounding, files, the joint
// trajectory (joints.csv or in-process IK) and the terrain of the plan.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "view_internal.h"
#include "vertebra/ik/plan_to_joints.h"
#include "vertebra/terrain/terrain_factory.h"

namespace vertebra::view::internal {

namespace fs = std::filesystem;

// Rounds for display: `digits` significant digits (the page shows no more).
double Sig(double v, int digits) {
  if (!std::isfinite(v) || v == 0.0) return 0.0;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return std::strtod(buf, nullptr);
}
// Rounds to a power-of-ten step (1e-4 m for positions, 1e-6 for quaternions),
// as the double nearest that decimal, so JSON prints it with few digits.
double Step(double v, double step) {
  if (!std::isfinite(v)) return 0.0;
  const int decimals = std::max(0, static_cast<int>(std::lround(-std::log10(step))));
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  const double r = std::strtod(buf, nullptr);
  return r == 0.0 ? 0.0 : r;  // no "-0.0"
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Missing(path + ": cannot read");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

json ReadJsonFile(const std::string& path, const std::string& name) {
  std::ifstream in(path);
  if (!in) Bad(name + ": cannot read " + path);
  json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    Bad(name + ": not valid JSON (" + path + "): " + e.what());
  }
  if (!j.is_object()) Bad(name + ": expected a JSON object (" + path + ")");
  return j;
}

// -------------------------------------------------------------- joint samples

JointTable JointsFromCsv(const std::string& path, const RobotModel& model, double duration) {
  if (!fs::exists(path)) Bad("joints.csv: not found: " + path);
  auto table = ReadCsv(path);
  if (!table.ok()) Bad("joints.csv: " + table.status().message());
  JointTable jt;
  jt.source = path;
  auto column = [&](const std::string& name) {
    auto c = table->Column(name);
    if (!c.ok()) {
      Bad("joints.csv: " + c.status().message() + " (robot '" + model.id() +
          "' of plan.json; a joints.csv of another robot?)");
    }
    return *c;
  };
  jt.t = column("t");
  if (jt.t.size() < 2) Bad("joints.csv: " + path + ": fewer than 2 rows");
  if (std::abs(jt.t.front()) > 1e-6 || std::abs(jt.t.back() - duration) > 1e-6) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "joints.csv: %s: rows span %.6g..%.6g s but plan.json's duration is %.6g s "
                  "(a joints.csv of another plan?)", path.c_str(), jt.t.front(), jt.t.back(), duration);
    Bad(buf);
  }
  for (std::size_t i = 1; i < jt.t.size(); ++i)
    if (!(jt.t[i] > jt.t[i - 1])) Bad("joints.csv: " + path + ": column 't' is not increasing at row " + std::to_string(i + 1));
  for (int j = 0; j < model.num_joints(); ++j) {
    const std::string& n = model.joint(j).name;
    jt.q.push_back(column(n));
    jt.qd.push_back(column("d_" + n));
    jt.tau.push_back(j < model.num_torso_joints() ? std::vector<double>(jt.t.size(), 0.0) : column("tau_" + n));
  }
  return jt;
}

JointTable JointsFromPlan(const RobotModelPtr& model, const Trajectory& traj, const json& problem,
                          json* summary) {
  PlanToJointsOptions opt;
  opt.rate_hz = std::min(200.0, 4000.0 / traj.duration());
  opt.model_accuracy = false;
  if (problem.is_object() && problem.contains("discretization") &&
      problem["discretization"].is_object() && problem["discretization"].contains("dynamics_dt") &&
      problem["discretization"]["dynamics_dt"].is_number())
    opt.collocation_dt = problem["discretization"]["dynamics_dt"].get<double>();
  auto jt = PlanToJoints(model, traj, opt);
  if (!jt.ok()) Bad("plan.json: joint-space conversion failed: " + jt.status().message());
  JointTable out;
  char buf[64];
  std::snprintf(buf, sizeof buf, "in-process IK at %.0f Hz (no joints.csv)", opt.rate_hz);
  out.source = buf;
  out.t = jt->t;
  for (int j = 0; j < model->num_joints(); ++j) {
    out.q.emplace_back(jt->num_samples());
    out.qd.emplace_back(jt->num_samples());
    out.tau.emplace_back(jt->num_samples());
    for (int k = 0; k < jt->num_samples(); ++k) {
      out.q[j][k] = jt->q(j, k);
      out.qd[j][k] = jt->qd(j, k);
      out.tau[j][k] = jt->tau(j, k);
    }
  }
  *summary = jt->summary;
  return out;
}

// Linear interpolation of row j of `v` at time t (t inside the table's span).
double Interp(const std::vector<double>& ts, const std::vector<double>& v, double t) {
  auto it = std::lower_bound(ts.begin(), ts.end(), t);
  if (it == ts.begin()) return v.front();
  if (it == ts.end()) return v.back();
  const std::size_t i = it - ts.begin();
  const double a = (t - ts[i - 1]) / (ts[i] - ts[i - 1]);
  return v[i - 1] + a * (v[i] - v[i - 1]);
}

// -------------------------------------------------------------------- terrain
std::unique_ptr<Terrain> TerrainFromProblem(const json& problem, const std::string& dir, std::string* note) {
  std::string name = "flat";
  TerrainParams params;
  if (problem.is_object() && problem.contains("terrain") && problem["terrain"].is_object()) {
    const json& t = problem["terrain"];
    if (t.contains("name") && t["name"].is_string()) name = t["name"];
    for (const auto& [k, val] : t.items()) {
      if (val.is_number()) params.values[k] = val.get<double>();
    }
    if (t.contains("file") && t["file"].is_string()) {
      params.file = t["file"];
      if (fs::path(params.file).is_relative() && !fs::exists(params.file) &&
          fs::exists(fs::path(dir) / params.file))
        params.file = (fs::path(dir) / params.file).string();
    }
    if (t.contains("grid") && t["grid"].is_object()) {
      try {
        auto g = std::make_shared<HeightMapGrid>();
        const json& gj = t["grid"];
        g->origin_x = gj.at("origin").at(0);
        g->origin_y = gj.at("origin").at(1);
        g->resolution = gj.at("resolution");
        const json& rows = gj.at("heights");
        g->rows = static_cast<int>(rows.size());
        g->cols = g->rows ? static_cast<int>(rows[0].size()) : 0;
        for (const auto& r : rows)
          for (const auto& h : r) g->heights.push_back(h.get<double>());
        params.grid = g;
      } catch (const std::exception& e) {
        *note = std::string("plan.json problem.terrain.grid unreadable (") + e.what() + "); flat ground drawn";
        name = "flat";
        params = {};
      }
    }
  }
  auto terrain = MakeTerrain(name, params);
  if (!terrain.ok()) {
    *note = "terrain '" + name + "' could not be rebuilt (" + terrain.status().message() + "); flat ground drawn";
    terrain = MakeTerrain("flat", {});
  }
  return std::move(*terrain);
}

}  // namespace vertebra::view::internal
