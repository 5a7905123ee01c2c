// vertebra-view's generator (view_html.h). Units: SI; frames: I (world, z up),
// B (base link), body frames of model.full_tree() (notation.md).
#include "view_html.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <queue>
#include <set>
#include <sstream>

#include <Eigen/Geometry>
#include <urdf_parser/urdf_parser.h>

#include "vertebra/common/euler.h"
#include "vertebra/ik/plan_to_joints.h"
#include "vertebra/model/robot_model.h"
#include "vertebra/model/tree_data.h"
#include "vertebra/model/tree_kinematics.h"
#include "vertebra/solver/plan_io.h"
#include "vertebra/solver/trajectory_csv.h"
#include "vertebra/terrain/terrain_factory.h"

namespace vertebra::view {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

struct Failure {
  int code;
  std::string message;
};

[[noreturn]] void Bad(const std::string& message) { throw Failure{kViewBadInput, message}; }
[[noreturn]] void Missing(const std::string& message) { throw Failure{kViewEnvironment, message}; }

// Rounds for display: `digits` significant digits (the page shows no more).
double Sig(double v, int digits = 6) {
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

// A library file installed by a Debian package: its path or an error naming it.
std::string LibraryFile(const std::string& relative, const std::string& package) {
  const char* env = std::getenv("VERTEBRA_JS_DIR");
  const std::string root = env && *env ? env : "/usr/share/javascript";
  const std::string path = root + "/" + relative;
  if (!fs::is_regular_file(path)) {
    Missing(path + ": not found; the viewer inlines it from the Debian package '" + package +
            "' (apt-get install " + package + ", or run tools/install-deps.sh)");
  }
  return path;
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

// ------------------------------------------------------------ series thinning
// Keeps every sample when there are at most max_points; else, per time bucket,
// the smallest and the largest (in time order). NaN marks a gap (JSON null).
json Thin(const std::vector<double>& x, const std::vector<double>& y, int max_points) {
  json xs = json::array(), ys = json::array();
  const int n = static_cast<int>(x.size());
  auto emit = [&](int i) {
    xs.push_back(Step(x[i], 1e-6));
    if (std::isnan(y[i]))
      ys.push_back(nullptr);
    else
      ys.push_back(Sig(y[i]));
  };
  if (n <= max_points) {
    for (int i = 0; i < n; ++i) emit(i);
    return {{"x", xs}, {"y", ys}};
  }
  const int buckets = std::max(1, max_points / 2);
  const double per = static_cast<double>(n) / buckets;
  for (int b = 0; b < buckets; ++b) {
    const int lo = static_cast<int>(b * per), hi = std::min(n, static_cast<int>((b + 1) * per));
    int imin = -1, imax = -1;
    bool gap = false;
    for (int i = lo; i < hi; ++i) {
      if (std::isnan(y[i])) {
        gap = true;
        continue;
      }
      if (imin < 0 || y[i] < y[imin]) imin = i;
      if (imax < 0 || y[i] > y[imax]) imax = i;
    }
    if (imin < 0) {
      emit(lo);  // a bucket of gap only
      continue;
    }
    const int a = std::min(imin, imax), c = std::max(imin, imax);
    if (gap && std::isnan(y[lo])) emit(lo);
    emit(a);
    if (c != a) emit(c);
    if (gap && std::isnan(y[hi - 1])) emit(hi - 1);
  }
  if (xs.back().get<double>() < Step(x[n - 1], 1e-6)) emit(n - 1);
  return {{"x", xs}, {"y", ys}};
}

struct Plot {
  Plot(std::string id_, std::string group_, std::string title_, std::string y_label_)
      : id(std::move(id_)), group(std::move(group_)), title(std::move(title_)), y_label(std::move(y_label_)) {}
  std::string id, group, title, y_label;
  json series = json::array();
  json limits = json::array();  // {value, series (index) or color, label}
  std::string note;
};

json PlotJson(const Plot& p) {
  json j = {{"id", p.id}, {"group", p.group}, {"title", p.title}, {"yLabel", p.y_label},
            {"series", p.series}, {"limits", p.limits}};
  if (!p.note.empty()) j["note"] = p.note;
  return j;
}

void AddSeries(Plot* p, const std::string& name, const std::vector<double>& x,
               const std::vector<double>& y, int max_points, bool stepped = false) {
  json s = Thin(x, y, max_points);
  s["name"] = name;
  if (stepped) s["stepped"] = true;
  p->series.push_back(s);
}

void AddLimit(Plot* p, double value, int series, const std::string& label) {
  if (!std::isfinite(value)) return;
  p->limits.push_back({{"value", Sig(value)}, {"series", series}, {"label", label}});
}

// -------------------------------------------------------------- joint samples
// Joint positions, rates and torques over time, model joint order.
struct JointTable {
  std::vector<double> t;
  std::vector<std::vector<double>> q, qd, tau;  // [joint][sample]
  std::string source;                           // file, or "in-process IK at R Hz"
};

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

// -------------------------------------------------------------------- visuals
Eigen::Isometry3d ToIso(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return X;
}

json PoseJson(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  const Vec3 p = X.translation();
  return {Step(p.x(), 1e-5), Step(p.y(), 1e-5), Step(p.z(), 1e-5),
          Step(q.x(), 1e-6), Step(q.y(), 1e-6), Step(q.z(), 1e-6), Step(q.w(), 1e-6)};
}

// A primitive shape as JSON, or null for a mesh.
json ShapeJson(const urdf::GeometrySharedPtr& g) {
  if (!g) return nullptr;
  switch (g->type) {
    case urdf::Geometry::BOX: {
      const auto* b = static_cast<const urdf::Box*>(g.get());
      return {{"type", "box"}, {"size", {b->dim.x, b->dim.y, b->dim.z}}};
    }
    case urdf::Geometry::CYLINDER: {
      const auto* c = static_cast<const urdf::Cylinder*>(g.get());
      return {{"type", "cylinder"}, {"radius", c->radius}, {"length", c->length}};
    }
    case urdf::Geometry::SPHERE: {
      const auto* s = static_cast<const urdf::Sphere*>(g.get());
      return {{"type", "sphere"}, {"radius", s->radius}};
    }
    default:
      return nullptr;
  }
}

struct Visuals {
  json shapes = json::array();  // {link, body (index into drawn bodies), pose, shape, color, kind}
  std::vector<int> bodies;      // full-tree body indices whose poses the page needs
  json legend;                  // counts per kind
  int links_drawn = 0;
};

// Every URDF link with a visual, attached to the full-tree body it is fixed to
// (itself, or one reached through fixed joints in either direction).
Visuals BuildVisuals(const RobotModel& model) {
  Visuals v;
  urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(model.urdf_path());
  if (!urdf) Bad("robot '" + model.id() + "': cannot parse " + model.urdf_path());
  const RigidBodyTree& tree = model.full_tree();
  // Fixed-joint graph: link -> (neighbour, X_link_neighbour).
  std::map<std::string, std::vector<std::pair<std::string, Eigen::Isometry3d>>> fixed;
  std::map<std::string, std::vector<std::pair<std::string, Vec3>>> children;  // for bone lines
  for (const auto& [name, joint] : urdf->joints_) {
    const Eigen::Isometry3d X = ToIso(joint->parent_to_joint_origin_transform);
    children[joint->parent_link_name].push_back({joint->child_link_name, X.translation()});
    if (joint->type == urdf::Joint::FIXED) {
      fixed[joint->parent_link_name].push_back({joint->child_link_name, X});
      fixed[joint->child_link_name].push_back({joint->parent_link_name, X.inverse()});
    }
  }
  std::map<int, int> drawn_index;  // full-tree body -> index in v.bodies
  int boxes = 0, cylinders = 0, spheres = 0, mesh_as_collision = 0, mesh_as_bone = 0, unattached = 0;
  std::vector<std::string> names;
  for (const auto& [name, link] : urdf->links_) names.push_back(name);
  std::sort(names.begin(), names.end());
  for (const std::string& name : names) {
    const urdf::LinkSharedPtr& link = urdf->links_.at(name);
    if (link->visual_array.empty() && !link->visual) continue;
    // Breadth-first through fixed joints to the nearest tree body.
    int body = -1;
    Eigen::Isometry3d X_body_link = Eigen::Isometry3d::Identity();
    std::queue<std::pair<std::string, Eigen::Isometry3d>> todo;  // link, X_link_start
    std::set<std::string> seen{name};
    todo.push({name, Eigen::Isometry3d::Identity()});
    while (!todo.empty() && body < 0) {
      auto [l, X_l_start] = todo.front();
      todo.pop();
      const int b = tree.FindBody(l);
      if (b >= 0) {
        body = b;
        X_body_link = X_l_start;
        break;
      }
      for (const auto& [next, X_l_next] : fixed[l]) {
        if (seen.insert(next).second) todo.push({next, X_l_next.inverse() * X_l_start});
      }
    }
    if (body < 0) {
      ++unattached;
      continue;
    }
    if (!drawn_index.count(body)) {
      drawn_index[body] = static_cast<int>(v.bodies.size());
      v.bodies.push_back(body);
    }
    std::vector<urdf::VisualSharedPtr> visuals = link->visual_array;
    if (visuals.empty()) visuals.push_back(link->visual);
    bool drew = false;
    for (const auto& vis : visuals) {
      if (!vis) continue;
      json color = {0.7, 0.7, 0.7, 1.0};
      urdf::MaterialSharedPtr mat = vis->material;
      if (mat && mat->color.r == 0 && mat->color.g == 0 && mat->color.b == 0 && mat->color.a == 1.0 &&
          urdf->getMaterial(vis->material_name))
        mat = urdf->getMaterial(vis->material_name);
      if (mat) color = {mat->color.r, mat->color.g, mat->color.b, mat->color.a};
      json shape = ShapeJson(vis->geometry);
      Eigen::Isometry3d X_link_vis = ToIso(vis->origin);
      std::string kind = "visual";
      if (shape.is_null()) {
        // A mesh (not shipped): the first primitive collision shape, else a bone line.
        for (const auto& col : link->collision_array) {
          if (col && !(shape = ShapeJson(col->geometry)).is_null()) {
            X_link_vis = ToIso(col->origin);
            kind = "collision";
            break;
          }
        }
        if (shape.is_null()) {
          json ends = json::array();
          for (const auto& [child, r] : children[name]) ends.push_back({r.x(), r.y(), r.z()});
          if (ends.empty()) ends.push_back({0.0, 0.0, -0.05});
          shape = {{"type", "bone"}, {"ends", ends}};
          X_link_vis = Eigen::Isometry3d::Identity();
          kind = "bone";
          ++mesh_as_bone;
        } else {
          ++mesh_as_collision;
        }
      }
      const std::string type = shape["type"];
      boxes += type == "box" && kind == "visual";
      cylinders += type == "cylinder" && kind == "visual";
      spheres += type == "sphere" && kind == "visual";
      v.shapes.push_back({{"link", name}, {"body", drawn_index[body]}, {"pose", PoseJson(X_body_link * X_link_vis)},
                          {"shape", shape}, {"color", color}, {"kind", kind}});
      drew = true;
    }
    if (drew) ++v.links_drawn;
  }
  v.legend = {{"box", boxes}, {"cylinder", cylinders}, {"sphere", spheres},
              {"mesh_as_collision", mesh_as_collision}, {"mesh_as_bone", mesh_as_bone},
              {"links_not_attached", unattached}};
  return v;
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

// ------------------------------------------------------------------ the page
// Script text inside <script>: only "</script" (any case) would end the element
// early; "<\/script" means the same in JavaScript strings and regular expressions.
std::string EscapeScriptText(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '<' && i + 1 < s.size() && s[i + 1] == '/' &&
        (s.compare(i + 2, 6, "script") == 0 || s.compare(i + 2, 6, "SCRIPT") == 0)) {
      out += "<\\/";
      ++i;
      continue;
    }
    out += s[i];
  }
  return out;
}

// JSON inside <script type="application/json">: '<' only occurs in strings, where
// \u003c is the same character, so no tag can start inside the data.
std::string EscapeJsonText(const std::string& s) {
  std::string out;
  out.reserve(s.size() + 16);
  for (char c : s) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

void ReplaceOnce(std::string* text, const std::string& key, const std::string& value, const std::string& file) {
  const std::size_t at = text->find(key);
  if (at == std::string::npos) Missing(file + ": placeholder " + key + " not found");
  text->replace(at, key.size(), value);
}

std::string HtmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

std::string SelfExeDir() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : p.parent_path().string();
}

ViewOutcome Generate(const std::string& dir, const ViewOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  ViewOutcome outcome;
  if (!fs::is_directory(dir)) Bad(dir + ": not a results folder (not a directory)");
  const std::string plan_path = (fs::path(dir) / "plan.json").string();
  const std::string report_path = (fs::path(dir) / "report.json").string();
  const std::string csv_path = (fs::path(dir) / "trajectory.csv").string();
  for (const auto& [p, what] : {std::pair<std::string, std::string>{plan_path, "plan.json"},
                                {report_path, "report.json"}, {csv_path, "trajectory.csv"}}) {
    if (!fs::exists(p))
      Bad(what + ": missing in " + dir + " (a results folder holds plan.json, trajectory.csv and report.json, "
          "written by vertebra-solve --out)");
  }
  // Libraries and assets first: a missing package is reported before any work.
  std::string asset_dir, err;
  if (!FindViewAssetDir(&asset_dir, &err)) Missing(err);
  const std::string three = LibraryFile("three/three.min.js", "libjs-three");
  const std::string orbit = LibraryFile("three/examples/js/controls/OrbitControls.js", "libjs-three");
  const std::string chart = LibraryFile("chart.js/chart.min.js", "libjs-chart.js");

  // Plan, robot, report.
  auto pre = ReadPlanJson(plan_path, nullptr);
  if (!pre.ok()) Bad("plan.json: " + pre.status().message());
  auto model_r = LoadRobot(pre->robot_id);
  if (!model_r.ok()) Bad("plan.json: robot '" + pre->robot_id + "': " + model_r.status().message());
  RobotModelPtr model = *model_r;
  auto plan = ReadPlanJson(plan_path, model.get());
  if (!plan.ok()) Bad("plan.json: " + plan.status().message());
  const Trajectory& traj = *plan->trajectory;
  const double T = traj.duration();
  json report = ReadJsonFile(report_path, "report.json");
  if (!report.contains("status") || !report["status"].is_string())
    Bad("report.json: missing field 'status' (" + report_path + ")");
  {
    auto csv = ReadCsv(csv_path);
    if (!csv.ok()) Bad("trajectory.csv: " + csv.status().message());
    auto t = csv->Column("t");
    if (!t.ok()) Bad("trajectory.csv: " + t.status().message());
    if (t->empty() || std::abs(t->back() - T) > 1e-6)
      Bad("trajectory.csv: " + csv_path + ": last row's t does not equal plan.json's duration (" +
          std::to_string(T) + " s): a file of another plan?");
  }

  // Joint trajectory.
  json joints_summary;
  JointTable joints;
  std::string joints_csv = options.joints_csv;
  if (joints_csv.empty() && fs::exists(fs::path(dir) / "joints.csv")) joints_csv = (fs::path(dir) / "joints.csv").string();
  std::string summary_note;
  if (!joints_csv.empty()) {
    joints = JointsFromCsv(joints_csv, *model, T);
    const fs::path jp(joints_csv);
    const fs::path sp = jp.parent_path() / (jp.stem().string() + ".summary.json");
    if (fs::exists(sp)) {
      joints_summary = ReadJsonFile(sp.string(), "joints.summary.json");
      if (joints_summary.contains("robot") && joints_summary["robot"].is_object() &&
          joints_summary["robot"].value("model_hash", model->hash()) != model->hash())
        Bad("joints.summary.json: model hash " + joints_summary["robot"].value("model_hash", std::string()) +
            " differs from plan.json's " + model->hash() + " (" + sp.string() + ")");
    } else {
      summary_note = sp.filename().string() + " not found: no IK flags";
    }
  } else {
    joints = JointsFromPlan(model, traj, plan->problem, &joints_summary);
  }

  // Dense check (optional).
  const std::string dense_path = (fs::path(dir) / "dense.csv").string();
  std::unique_ptr<CsvTable> dense;
  if (fs::exists(dense_path)) {
    auto d = ReadCsv(dense_path);
    if (!d.ok()) Bad("dense.csv: " + d.status().message());
    if (d->FindColumn("t") < 0) Bad("dense.csv: " + dense_path + ": missing column 't'");
    dense = std::make_unique<CsvTable>(std::move(*d));
  }

  std::string terrain_note;
  std::unique_ptr<Terrain> terrain = TerrainFromProblem(plan->problem, dir, &terrain_note);
  double mu = model->friction_coefficient();
  if (terrain->friction_coefficient()) {
    mu = *terrain->friction_coefficient();
  } else if (plan->problem.is_object() && plan->problem.contains("friction_coefficient") &&
             plan->problem["friction_coefficient"].is_number()) {
    mu = plan->problem["friction_coefficient"].get<double>();
  }

  Visuals visuals = BuildVisuals(*model);

  // 3-D frames: poses of the drawn bodies, feet, forces, CoM.
  const int nt = model->num_torso_joints();
  const int nframes = std::max(2, static_cast<int>(std::ceil(T * options.pose_rate_hz - 1e-9)) + 1);
  json ftimes = json::array(), poses = json::array(), feet = json::array(), forces = json::array(),
       contact = json::array(), com = json::array();
  for (std::size_t b = 0; b < visuals.bodies.size(); ++b) poses.push_back(json::array());
  TreeData data(model->full_tree());
  TrajectorySample s;
  Eigen::VectorXd q = model->nominal_joint_positions();
  double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  for (int k = 0; k < nframes; ++k) {
    const double t = std::min(T, k * T / (nframes - 1));
    traj.Sample(t, &s);
    for (int j = 0; j < model->num_joints(); ++j) {
      if (j < nt && plan->trajectory->num_torso_joints() == nt && nt > 0)
        q[j] = s.q[j];
      else if (j >= nt)
        q[j] = Interp(joints.t, joints.q[j], t);
    }
    CalcTreePositions(model->full_tree(), q, &data);
    const Mat3 R_IB = RotationFromEulerZyx(s.theta);
    ftimes.push_back(Step(t, 1e-6));
    for (std::size_t b = 0; b < visuals.bodies.size(); ++b) {
      const int body = visuals.bodies[b];
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = R_IB * data.R_BS[body];
      X.translation() = s.r + R_IB * data.r_BS[body];
      for (const auto& v : PoseJson(X)) poses[b].push_back(v);
    }
    const Vec3 c = s.r + R_IB * data.com_total;
    com.insert(com.end(), {Step(c.x(), 1e-4), Step(c.y(), 1e-4), Step(c.z(), 1e-4)});
    for (int f = 0; f < kNumFeet; ++f) {
      feet.insert(feet.end(), {Step(s.p[f].x(), 1e-4), Step(s.p[f].y(), 1e-4), Step(s.p[f].z(), 1e-4)});
      forces.insert(forces.end(), {Step(s.f[f].x(), 0.01), Step(s.f[f].y(), 0.01), Step(s.f[f].z(), 0.01)});
      contact.push_back(s.contact[f] ? 1 : 0);
      xmin = std::min(xmin, s.p[f].x()), xmax = std::max(xmax, s.p[f].x());
      ymin = std::min(ymin, s.p[f].y()), ymax = std::max(ymax, s.p[f].y());
    }
    xmin = std::min(xmin, s.r.x()), xmax = std::max(xmax, s.r.x());
    ymin = std::min(ymin, s.r.y()), ymax = std::max(ymax, s.r.y());
  }

  // Contact schedule and footholds (exact phase times).
  json schedule = json::array(), footholds = json::array();
  for (int f = 0; f < kNumFeet; ++f) {
    const ContactPhases& ph = traj.phases(f);
    json stances = json::array();
    for (int p = 0; p < ph.num_phases(); ++p) {
      if (!ph.InContact(p)) continue;
      const double t0 = ph.StartTime(p), t1 = t0 + ph.durations[p];
      stances.push_back({Step(t0, 1e-6), Step(t1, 1e-6)});
      traj.Sample(0.5 * (t0 + t1), &s);
      footholds.push_back({{"foot", FootName(f)}, {"t", Step(t0, 1e-6)},
                           {"p", {Step(s.p[f].x(), 1e-4), Step(s.p[f].y(), 1e-4), Step(s.p[f].z(), 1e-4)}}});
    }
    schedule.push_back({{"foot", FootName(f)}, {"stances", stances}});
  }

  // Terrain as a height grid over the motion's footprint.
  const double margin = 0.8;
  xmin -= margin, xmax += margin, ymin -= 0.6, ymax += 0.6;
  // At most ~150 cells along the longer side (>= 2 cm): edges of block, stairs
  // and gap are smoothed over several centimetres, and the page must stay light.
  const double cell = std::max(0.02, std::max(xmax - xmin, ymax - ymin) / 150.0);
  const int nx = static_cast<int>(std::ceil((xmax - xmin) / cell)) + 1;
  const int ny = static_cast<int>(std::ceil((ymax - ymin) / cell)) + 1;
  json heights = json::array();
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) heights.push_back(Step(terrain->Height(xmin + i * cell, ymin + j * cell), 1e-4));
  json terrain_json = {{"name", terrain->name()}, {"x0", xmin}, {"y0", ymin}, {"cell", cell},
                       {"nx", nx}, {"ny", ny}, {"heights", heights}, {"mu", mu}};
  if (!terrain_note.empty()) terrain_json["note"] = terrain_note;

  // Plot data from the plan at up to 1 kHz (at most 12 000 samples).
  const int max_pts = options.max_plot_points;
  const int nplan = std::max(2, static_cast<int>(std::ceil(T * std::min(1000.0, 12000.0 / T))) + 1);
  std::vector<double> pt(nplan);
  std::vector<std::vector<double>> base(6, std::vector<double>(nplan)), torso(nt, std::vector<double>(nplan));
  std::vector<std::vector<double>> fn(kNumFeet, std::vector<double>(nplan)), margin_f(kNumFeet, std::vector<double>(nplan));
  for (int k = 0; k < nplan; ++k) {
    const double t = std::min(T, k * T / (nplan - 1));
    traj.Sample(t, &s);
    pt[k] = t;
    for (int i = 0; i < 3; ++i) base[i][k] = s.r[i], base[3 + i][k] = s.theta[i];
    for (int j = 0; j < nt && j < s.q.size(); ++j) torso[j][k] = s.q[j];
    for (int f = 0; f < kNumFeet; ++f) {
      if (!s.contact[f]) {
        fn[f][k] = NAN;
        margin_f[f][k] = NAN;
        continue;
      }
      const Vec3 n = terrain->Normal(s.p[f].x(), s.p[f].y());
      const double f_n = s.f[f].dot(n);
      fn[f][k] = f_n;
      margin_f[f][k] = mu * f_n - (s.f[f] - f_n * n).norm();
    }
  }
  std::vector<Plot> plots;
  {
    Plot p{"base_position", "base", "Base position r_IB (in I)", "position [m]"};
    for (int i = 0; i < 3; ++i) AddSeries(&p, std::string(1, "xyz"[i]), pt, base[i], max_pts);
    plots.push_back(p);
    Plot e{"base_euler", "base", "Base orientation (ZYX Euler angles)", "angle [rad]"};
    const char* names[3] = {"roll", "pitch", "yaw"};
    for (int i = 0; i < 3; ++i) AddSeries(&e, names[i], pt, base[3 + i], max_pts);
    plots.push_back(e);
  }
  {
    Plot p{"torso", "torso", "Torso joint positions", "angle [rad]"};
    if (nt == 0 || plan->rigid) {
      p.note = "rigid plan: the torso is locked at its nominal posture";
    } else {
      for (int j = 0; j < nt; ++j) {
        AddSeries(&p, model->joint(j).name, pt, torso[j], max_pts);
        AddLimit(&p, model->joint(j).limits.lower, j, "lower");
        AddLimit(&p, model->joint(j).limits.upper, j, "upper");
      }
    }
    plots.push_back(p);
  }
  {
    Plot p{"normal_force", "forces", "Contact force along the terrain normal (stance)", "f·n [N]"};
    Plot m{"friction_margin", "forces", "Friction-cone margin μ f·n − |f_t| (≥ 0 inside the cone)", "margin [N]"};
    for (int f = 0; f < kNumFeet; ++f) {
      AddSeries(&p, FootName(f), pt, fn[f], max_pts);
      AddSeries(&m, FootName(f), pt, margin_f[f], max_pts);
    }
    AddLimit(&p, model->max_normal_force(), -1, "max normal force");
    AddLimit(&m, 0.0, -1, "cone boundary");
    char buf[64];
    std::snprintf(buf, sizeof buf, "μ = %.3g", mu);
    m.note = buf;
    plots.push_back(p);
    plots.push_back(m);
  }
  {
    Plot g{"gait", "forces", "Contact schedule (bar: stance)", "foot"};
    g.series = json::array();
    for (int f = 0; f < kNumFeet; ++f) {
      json xs = json::array(), ys = json::array();
      for (const auto& st : schedule[f]["stances"]) {
        xs.push_back(st[0]), ys.push_back(f), xs.push_back(st[1]), ys.push_back(f);
        xs.push_back(st[1]), ys.push_back(nullptr);
      }
      g.series.push_back({{"name", FootName(f)}, {"x", xs}, {"y", ys}});
    }
    plots.push_back(g);
  }
  for (int f = 0; f < kNumFeet; ++f) {
    const std::string foot = FootName(f);
    Plot pq{"q_" + foot, "legs", foot + " leg joint positions (dashed: limits)", "angle [rad]"};
    Plot pv{"qd_" + foot, "legs", foot + " leg joint rates (dashed: ±limit)", "rate [rad/s]"};
    Plot pt_{"tau_" + foot, "legs", foot + " leg joint torques −Jᵀf (dashed: ±effort)", "torque [N·m]"};
    const auto& js = model->leg(f).joints;
    for (std::size_t i = 0; i < js.size(); ++i) {
      const JointInfo& ji = model->joint(js[i]);
      const int si = static_cast<int>(i);
      AddSeries(&pq, ji.name, joints.t, joints.q[js[i]], max_pts);
      AddSeries(&pv, ji.name, joints.t, joints.qd[js[i]], max_pts);
      AddSeries(&pt_, ji.name, joints.t, joints.tau[js[i]], max_pts);
      if (!ji.continuous) {
        AddLimit(&pq, ji.limits.lower, si, "lower");
        AddLimit(&pq, ji.limits.upper, si, "upper");
      }
      AddLimit(&pv, ji.limits.velocity, si, "+limit");
      AddLimit(&pv, -ji.limits.velocity, si, "-limit");
      AddLimit(&pt_, ji.limits.effort, si, "+effort");
      AddLimit(&pt_, -ji.limits.effort, si, "-effort");
    }
    plots.push_back(pq);
    plots.push_back(pv);
    plots.push_back(pt_);
  }
  {
    Plot p{"dense", "dense", "Dense check: worst violation per family between constraint points (dashed: tolerance)",
           "violation [natural units, see legend]"};
    if (!dense) {
      p.note = "dense check not available (no dense.csv in the results folder)";
    } else {
      std::vector<double> t = *dense->Column("t");
      const json dj = report.contains("dense") && report["dense"].is_object() ? report["dense"] : json::object();
      int si = 0;
      for (int c = 0; c < dense->num_columns(); ++c) {
        const std::string& fam = dense->header[c];
        if (fam == "t") continue;
        std::string label = fam;
        const json fj = dj.contains(fam) && dj[fam].is_object() ? dj[fam] : json::object();
        if (fj.contains("unit") && fj["unit"].is_string()) label += " [" + fj["unit"].get<std::string>() + "]";
        AddSeries(&p, label, t, *dense->Column(fam), max_pts);
        if (fj.contains("tolerance") && fj["tolerance"].is_number())
          AddLimit(&p, fj["tolerance"].get<double>(), si, "tolerance");
        ++si;
      }
      if (si == 0) p.note = "dense.csv has no family columns";
    }
    plots.push_back(p);
  }

  json plots_json = json::array();
  int nseries = 0, ncharts = 0;  // as the page counts them: plots with at least one series
  for (const Plot& p : plots) {
    plots_json.push_back(PlotJson(p));
    nseries += static_cast<int>(p.series.size());
    ncharts += !p.series.empty();
  }

  json joint_meta = json::array();
  for (int j = 0; j < model->num_joints(); ++j) joint_meta.push_back(model->joint(j).name);
  json meta = {{"robot", model->id()}, {"rigid", plan->rigid}, {"duration", T}, {"status", plan->status},
               {"torso_joints", plan->torso_joint_names}, {"joints", joint_meta},
               {"joints_source", joints.source}, {"results_dir", fs::absolute(dir).string()},
               {"problem", plan->problem}, {"mass", model->total_mass()}};
  if (!summary_note.empty()) meta["joints_summary_note"] = summary_note;

  json data_json = {
      {"meta", meta},
      {"report", report},
      {"jointsSummary", joints_summary.is_null() ? json::object() : joints_summary},
      {"visuals", {{"shapes", visuals.shapes}, {"legend", visuals.legend}, {"linksDrawn", visuals.links_drawn}}},
      {"frames", {{"t", ftimes}, {"poses", poses}, {"feet", feet}, {"forces", forces}, {"contact", contact}, {"com", com}}},
      {"schedule", schedule},
      {"footholds", footholds},
      {"terrain", terrain_json},
      {"plots", plots_json},
      {"dense", dense ? true : false}};

  // Assemble the page.
  std::string html = ReadText((fs::path(asset_dir) / "template.html").string());
  const std::string template_path = (fs::path(asset_dir) / "template.html").string();
  auto script = [](const std::string& text, const std::string& origin) {
    return "<script data-origin=\"" + HtmlEscape(origin) + "\">\n" + EscapeScriptText(text) + "\n</script>\n";
  };
  std::string scripts = script(ReadText(three), three) + script(ReadText(orbit), orbit) + script(ReadText(chart), chart);
  const std::string viewer_js = (fs::path(asset_dir) / "viewer.js").string();
  const std::string viewer_css = (fs::path(asset_dir) / "viewer.css").string();
  std::string gait = "?";
  if (plan->problem.is_object() && plan->problem.contains("gait") && plan->problem["gait"].is_string())
    gait = plan->problem["gait"];
  ReplaceOnce(&html, "@VERTEBRA_TITLE@",
              HtmlEscape("Vertebra plan: " + model->id() + ", " + gait + ", " + terrain->name()), template_path);
  ReplaceOnce(&html, "/*@VERTEBRA_CSS@*/", ReadText(viewer_css), template_path);
  // Data first (the viewer reads it on load), then libraries, then the viewer.
  ReplaceOnce(&html, "<!--@VERTEBRA_SCRIPTS@-->",
              "<script type=\"application/json\" id=\"vertebra-data\">" + EscapeJsonText(data_json.dump()) +
                  "</script>\n" + scripts + script(ReadText(viewer_js), viewer_js),
              template_path);

  const std::string out = options.out.empty() ? (fs::path(dir) / "view.html").string() : options.out;
  const std::string tmp = out + ".tmp";
  {
    std::ofstream os(tmp, std::ios::binary);
    if (!os) Bad("--out: " + out + ": cannot open for writing");
    os << html;
    if (!os) {
      std::remove(tmp.c_str());
      Bad("--out: " + out + ": write failed");
    }
  }
  std::error_code ec;
  fs::rename(tmp, out, ec);
  if (ec) {
    std::remove(tmp.c_str());
    Bad("--out: " + out + ": " + ec.message());
  }
  outcome.exit_code = kViewOk;
  outcome.html_path = out;
  outcome.html_bytes = html.size();
  outcome.inlined_files = {three, orbit, chart, viewer_js, viewer_css, template_path};
  outcome.counts = {{"links", visuals.links_drawn}, {"frames", nframes}, {"plots", ncharts}, {"series", nseries}};
  outcome.generation_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

}  // namespace

bool FindViewAssetDir(std::string* dir, std::string* error) {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("VERTEBRA_VIEW_DIR"); env && *env) {
    candidates.push_back(env);
  } else {
#ifdef VERTEBRA_SOURCE_VIEW_DIR
    candidates.push_back(VERTEBRA_SOURCE_VIEW_DIR);
#endif
    const std::string exe = SelfExeDir();
    if (!exe.empty()) candidates.push_back((fs::path(exe).parent_path() / "share/vertebra/view").string());
#ifdef VERTEBRA_INSTALL_VIEW_DIR
    candidates.push_back(VERTEBRA_INSTALL_VIEW_DIR);
#endif
  }
  for (const std::string& c : candidates) {
    if (fs::is_regular_file(fs::path(c) / "viewer.js")) {
      *dir = c;
      return true;
    }
  }
  std::string tried;
  for (const std::string& c : candidates) tried += (tried.empty() ? "" : ", ") + c;
  *error = "viewer assets (viewer.js, viewer.css, template.html) not found in: " + tried +
           " (set VERTEBRA_VIEW_DIR, or cmake --install the project)";
  return false;
}

ViewOutcome WriteViewHtml(const std::string& results_dir, const ViewOptions& options) {
  try {
    return Generate(results_dir, options);
  } catch (const Failure& f) {
    ViewOutcome o;
    o.exit_code = f.code;
    o.message = f.message;
    return o;
  } catch (const std::exception& e) {
    ViewOutcome o;
    o.exit_code = kViewEnvironment;
    o.message = std::string("internal error: ") + e.what();
    return o;
  }
}

}  // namespace vertebra::view
