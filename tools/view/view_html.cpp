// vertebra-view's generator (view_html.h). Units: SI; frames: I (world, z up),
// B (base link), body frames of model.full_tree() (notation.md).
#include "view_html.h"
#include "view_internal.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <Eigen/Geometry>

#include "vertebra/common/euler.h"
#include "vertebra/model/robot_model.h"
#include "vertebra/model/tree_data.h"
#include "vertebra/model/tree_kinematics.h"
#include "vertebra/io/plan_io.h"
#include "vertebra/io/trajectory_csv.h"

namespace vertebra::view {
namespace {

using namespace internal;

// The page's own scripts in tools/view/, inlined in this order.
constexpr const char* kViewerModules[] = {"viewer-core.js", "viewer-meshes.js", "viewer-scene.js",
                                          "viewer-plots.js", "viewer-report.js", "viewer-playback.js"};

namespace fs = std::filesystem;
using json = nlohmann::json;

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

  Visuals visuals = BuildVisuals(*model, options);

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

  PlotInputs pin;
  pin.trajectory = &traj;
  pin.model = model.get();
  pin.terrain = terrain.get();
  pin.mu = mu;
  pin.rigid = plan->rigid;
  pin.joints = &joints;
  pin.dense = dense.get();
  pin.report = &report;
  pin.schedule = &schedule;
  pin.max_points = options.max_plot_points;
  const PlotsOut plots = BuildPlots(pin);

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
      {"visuals", {{"shapes", visuals.shapes}, {"legend", visuals.legend}, {"linksDrawn", visuals.links_drawn},
                   {"fallbacks", visuals.fallbacks}}},
      {"meshes", visuals.meshes},
      {"frames", {{"t", ftimes}, {"poses", poses}, {"feet", feet}, {"forces", forces}, {"contact", contact}, {"com", com}}},
      {"schedule", schedule},
      {"footholds", footholds},
      {"terrain", terrain_json},
      {"plots", plots.plots},
      {"dense", dense ? true : false}};

  // Assemble the page.
  std::string html = ReadText((fs::path(asset_dir) / "template.html").string());
  const std::string template_path = (fs::path(asset_dir) / "template.html").string();
  auto script = [](const std::string& text, const std::string& origin) {
    return "<script data-origin=\"" + HtmlEscape(origin) + "\">\n" + EscapeScriptText(text) + "\n</script>\n";
  };
  std::string scripts = script(ReadText(three), three) + script(ReadText(orbit), orbit);
  std::vector<std::string> inlined = {three, orbit};
  for (const std::string& format : visuals.loaders) {
    const std::string file = format == "stl" ? "STLLoader.js" : format == "obj" ? "OBJLoader.js" : "ColladaLoader.js";
    const std::string path = LibraryFile("three/examples/js/loaders/" + file, "libjs-three");
    scripts += script(ReadText(path), path);
    inlined.push_back(path);
  }
  scripts += script(ReadText(chart), chart);
  inlined.push_back(chart);
  // The viewer's own modules, in order (viewer-core.js says what each adds).
  for (const char* module : kViewerModules) {
    const std::string path = (fs::path(asset_dir) / module).string();
    scripts += script(ReadText(path), path);
    inlined.push_back(path);
  }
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
                  "</script>\n" + scripts,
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
  inlined.push_back(viewer_css);
  inlined.push_back(template_path);
  outcome.inlined_files = inlined;
  outcome.mesh_files = visuals.mesh_files;
  outcome.mesh_bytes = visuals.mesh_bytes;
  for (const auto& f : visuals.fallbacks)
    outcome.mesh_fallbacks.push_back(f["link"].get<std::string>() + ": " + f["file"].get<std::string>() + " (" +
                                     f["reason"].get<std::string>() + ")");
  outcome.counts = {{"links", visuals.links_drawn}, {"frames", nframes}, {"plots", plots.charts}, {"series", plots.series}};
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
    if (fs::is_regular_file(fs::path(c) / kViewerModules[0])) {
      *dir = c;
      return true;
    }
  }
  std::string tried;
  for (const std::string& c : candidates) tried += (tried.empty() ? "" : ", ") + c;
  *error = std::string("viewer assets (") + kViewerModules[0] + " and the other viewer-*.js, viewer.css, template.html) not found in: " + tried +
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
