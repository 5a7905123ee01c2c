// vertebra-bench --torso-comparison; see torso_comparison.h.
#include "bench/torso_comparison.h"

#include "../cli_checks.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench/sweep_run.h"
#include "vertebra/ik/plan_to_joints.h"
#include "vertebra/problem/gait.h"
#include "vertebra/job/plan_job.h"

namespace vertebra::bench {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;
constexpr const char* kFeet[4] = {"LF", "RF", "LH", "RH"};

// NaN -> null (JSON has no NaN).
json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

Result<PlanMeasures> ComputeMeasures(const CsvTable& trajectory, const CsvTable& joints,
                                     const std::vector<std::string>& leg_joints,
                                     const std::vector<std::string>& torso_joints,
                                     const std::vector<double>& torso_limit_range) {
  PlanMeasures m;
  const int n = trajectory.num_rows();
  if (n < 2) return InvalidArgument(trajectory.source + ": fewer than 2 rows");
  if (joints.num_rows() != n)
    return InvalidArgument(joints.source + ": " + std::to_string(joints.num_rows()) + " rows, trajectory.csv has " +
                           std::to_string(n));
  auto col = [](const CsvTable& t, const std::string& name) -> Result<std::vector<double>> { return t.Column(name); };

  // Forces, contact, stride, duty factor.
  double duty = 0.0, stride_sum = 0.0;
  int stride_count = 0;
  for (int f = 0; f < 4; ++f) {
    const std::string F = kFeet[f];
    auto fx = col(trajectory, F + "_fx"), fy = col(trajectory, F + "_fy"), fz = col(trajectory, F + "_fz");
    auto c = col(trajectory, F + "_contact"), px = col(trajectory, F + "_x"), py = col(trajectory, F + "_y");
    for (const auto* r : {&fx, &fy, &fz, &c, &px, &py})
      if (!r->ok()) return r->status();
    double peak = 0.0, sq = 0.0;
    int stance = 0;
    bool have_td = false;
    double last_x = 0.0, last_y = 0.0;
    for (int k = 0; k < n; ++k) {
      const double a = std::sqrt((*fx)[k] * (*fx)[k] + (*fy)[k] * (*fy)[k] + (*fz)[k] * (*fz)[k]);
      peak = std::max(peak, a);
      sq += a * a;
      const bool in = (*c)[k] > 0.5;
      stance += in;
      if (in && k > 0 && (*c)[k - 1] <= 0.5) {  // touch-down row
        if (have_td) {
          stride_sum += std::hypot((*px)[k] - last_x, (*py)[k] - last_y);
          ++stride_count;
        }
        have_td = true;
        last_x = (*px)[k];
        last_y = (*py)[k];
      }
    }
    m.peak_force[f] = peak;
    m.rms_force[f] = std::sqrt(sq / n);
    duty += static_cast<double>(stance) / n;
  }
  m.duty_factor = duty / 4.0;
  m.stride_length = stride_count > 0 ? stride_sum / stride_count : NAN;

  auto dpitch = col(trajectory, "dpitch");
  if (!dpitch.ok()) return dpitch.status();
  for (double v : *dpitch) m.peak_pitch_rate = std::max(m.peak_pitch_rate, std::abs(v));

  // Positive work [J] of a set of joints: trapezoid over joints.csv rows of
  // max(0, tau qd), tau the full-body inverse-dynamics torque (tau_<j>, N m or N)
  // and qd the joint rate (d_<j>, rad/s or m/s), summed over the joints.
  auto t = col(joints, "t");
  if (!t.ok()) return t.status();
  auto positive_work = [&](const std::vector<std::string>& names, double* work) -> Status {
    *work = 0.0;
    for (const std::string& j : names) {
      auto tau = col(joints, "tau_" + j), qd = col(joints, "d_" + j);
      if (!tau.ok()) return tau.status();
      if (!qd.ok()) return qd.status();
      for (int k = 0; k + 1 < n; ++k) {
        const double p0 = std::max(0.0, (*tau)[k] * (*qd)[k]);
        const double p1 = std::max(0.0, (*tau)[k + 1] * (*qd)[k + 1]);
        *work += 0.5 * (p0 + p1) * ((*t)[k + 1] - (*t)[k]);
      }
    }
    return Status::Ok();
  };
  VERTEBRA_RETURN_IF_ERROR(positive_work(leg_joints, &m.leg_positive_work));
  // A rigid plan holds its torso joints still (qd = 0): 0 J.
  VERTEBRA_RETURN_IF_ERROR(positive_work(torso_joints, &m.torso_positive_work));

  m.torso_joints = torso_joints;
  for (std::size_t i = 0; i < torso_joints.size(); ++i) {
    auto q = col(joints, torso_joints[i]);
    if (!q.ok()) return q.status();
    const auto [lo, hi] = std::minmax_element(q->begin(), q->end());
    const double r = *hi - *lo;
    m.torso_range.push_back(r);
    const double lim = i < torso_limit_range.size() ? torso_limit_range[i] : NAN;
    m.torso_range_fraction.push_back(std::isfinite(lim) && lim > 0.0 ? r / lim : NAN);
  }
  return m;
}

json MeasuresToJson(const PlanMeasures& m) {
  json feet = json::object();
  double peak = 0.0;
  for (int f = 0; f < 4; ++f) {
    feet[kFeet[f]] = {{"peak_force_N", m.peak_force[f]}, {"rms_force_N", m.rms_force[f]}};
    peak = std::max(peak, m.peak_force[f]);
  }
  json torso = json::object();
  double max_range = 0.0;
  for (std::size_t i = 0; i < m.torso_joints.size(); ++i) {
    torso[m.torso_joints[i]] = {{"range_rad", m.torso_range[i]}, {"fraction_of_limits", Num(m.torso_range_fraction[i])}};
    max_range = std::max(max_range, m.torso_range[i]);
  }
  return {{"feet", feet},
          {"peak_force_N", peak},
          {"peak_pitch_rate_rad_s", m.peak_pitch_rate},
          {"duty_factor", m.duty_factor},
          {"stride_length_m", Num(m.stride_length)},
          {"leg_positive_work_J", m.leg_positive_work},
          {"torso_positive_work_J", Num(m.torso_positive_work)},
          {"torso_range", torso},
          {"torso_max_range_rad", max_range}};
}

namespace {

std::string CellName(const std::string& gait, double distance, bool rigid) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s_%gm_%s", gait.c_str(), distance, rigid ? "rigid" : "articulated");
  return buf;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Script text inside <script>: only "</script" would end the element early.
std::string EscapeScript(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '<' && i + 1 < s.size() && s[i + 1] == '/') {
      out += "<\\/";
      ++i;
    } else {
      out += s[i];
    }
  }
  return out;
}

// One cell: solve, write files, convert to joints, measure.
json RunCell(const RobotModelPtr& model, const std::string& robot, const std::string& rule, const std::string& gait,
             double distance, double duration, bool rigid, double max_time, int threads, bool joint_limits,
             const std::string& dir) {
  ProblemConfig c = SweepProblem(robot, gait, distance, duration, rigid, max_time, threads);
  c.cycle_rule = rule;
  SetJointLimitFamilies(joint_limits, &c);
  PlanJobOptions o;
  o.model = model;
  const auto t0 = std::chrono::steady_clock::now();
  PlanJobResult job = RunPlanJob(c, o);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  SweepRun r;
  r.status = job.report.is_object() ? job.report.value("status", std::string("unknown")) : std::string("rejected");
  FillFromReport(job.report, &r);
  const bool dense_passed = job.report.is_object() && job.report.contains("dense") &&
                            job.report["dense"].is_object() && job.report["dense"].value("passed", false);
  json cell = {{"rule", rule},
               {"gait", gait},
               {"distance_m", distance},
               {"duration_s", duration},
               {"mode", rigid ? "rigid" : "articulated"},
               {"joint_limit_families", joint_limits},
               {"dir", dir},
               {"exit_code", job.exit_code},
               {"status", r.status},
               {"message", job.message},
               {"dense_passed", dense_passed},
               {"success", r.status == "success" && dense_passed},
               {"timed_out", r.status == "time_limit"},
               {"outer_iterations", r.outer},
               {"inner_iterations", r.inner},
               {"solve_time_s", r.solve_time_s},
               {"wall_time_s", wall},
               {"max_violation", Num(r.max_violation)},  // worst family after the last outer iteration
               {"worst_family", r.worst_family},
               {"joint_limits", nullptr},
               {"measures", nullptr}};
  if (!job.problem) return cell;
  Status s = WritePlanOutputs(job, dir);
  if (!s.ok()) {
    cell["message"] = "writing " + dir + ": " + s.message();
    return cell;
  }
  auto table = ReadCsv((fs::path(dir) / "trajectory.csv").string());
  if (!table.ok()) {
    cell["message"] = table.status().message();
    return cell;
  }
  auto samples = SamplesFromCsv(*table, *model);
  if (!samples.ok()) {
    cell["message"] = samples.status().message();
    return cell;
  }
  PlanToJointsOptions jo;
  jo.collocation_dt = c.dynamics_dt;
  jo.model_accuracy = false;
  jo.threads = threads;
  auto jt = SamplesToJoints(model, *samples, jo);
  if (!jt.ok()) {
    cell["message"] = "joints: " + jt.status().message();
    return cell;
  }
  const std::string joints_csv = (fs::path(dir) / "joints.csv").string();
  jt->summary["source"] = (fs::path(dir) / "trajectory.csv").string();
  jt->summary["joints_csv"] = joints_csv;
  s = WriteJointsCsv(joints_csv, *jt);
  if (s.ok()) {
    std::ofstream os(fs::path(dir) / "joints.summary.json");
    os << jt->summary.dump(2) << "\n";
    if (!os) s = InvalidArgument(dir + "/joints.summary.json: write failed");
  }
  if (!s.ok()) {
    cell["message"] = s.message();
    return cell;
  }
  const json& sum = jt->summary;
  auto count = [&](const char* key) {
    return sum.contains(key) && sum[key].is_object() ? sum[key].value("violations", 0) : 0;
  };
  const int pv = count("position_limits"), vv = count("velocity_limits"), tv = count("torque");
  const double ratio = sum.contains("torque") && sum["torque"].is_object() && sum["torque"]["worst_ratio"].is_number()
                           ? sum["torque"]["worst_ratio"].get<double>()
                           : NAN;
  cell["joint_limits"] = {{"position_violations", pv},
                          {"velocity_violations", vv},
                          {"torque_violations", tv},
                          {"within_limits", pv == 0 && vv == 0 && tv == 0},
                          {"peak_torque_ratio", Num(ratio)}};
  auto jtable = ReadCsv(joints_csv);
  if (!jtable.ok()) {
    cell["message"] = jtable.status().message();
    return cell;
  }
  std::vector<std::string> legs, torso;
  std::vector<double> torso_lim;
  for (int i = 0; i < model->num_joints(); ++i) {
    const JointInfo& ji = model->joint(i);
    if (i < model->num_torso_joints()) {
      torso.push_back(ji.name);
      torso_lim.push_back(ji.continuous ? INFINITY : ji.limits.upper - ji.limits.lower);
    } else {
      legs.push_back(ji.name);
    }
  }
  auto m = ComputeMeasures(*table, *jtable, legs, torso, torso_lim);
  if (!m.ok()) {
    cell["message"] = m.status().message();
    return cell;
  }
  cell["measures"] = MeasuresToJson(*m);
  return cell;
}

std::string Fmt(const json& v, const char* f) {
  if (!v.is_number()) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, f, v.get<double>());
  return buf;
}

void PrintHeader() {
  std::printf("%-14s %-6s %5s %-11s %-12s %-5s %-6s %4s %5s %8s %8s %8s %7s %6s %5s %8s %6s %7s %7s\n", "rule", "gait",
              "d[m]", "mode", "status", "dense", "limits", "out", "inner", "solve[s]", "Fpeak[N]", "Frms[N]",
              "pitch'", "stride", "duty", "Wleg[J]", "Wtorso", "tau/lim", "torso[r]");
  std::fflush(stdout);
}

void PrintRow(const json& c) {
  const json& m = c["measures"];
  const json& l = c["joint_limits"];
  std::string frms = "n/a", fpeak = "n/a", pitch = "n/a", stride = "n/a", duty = "n/a", wleg = "n/a",
              wtorso = "n/a", torso = "n/a", ratio = "n/a", limits = "n/a";
  if (m.is_object()) {
    double rms = 0.0;
    for (const char* F : kFeet) rms = std::max(rms, m["feet"][F]["rms_force_N"].get<double>());
    frms = Fmt(rms, "%.1f");
    fpeak = Fmt(m["peak_force_N"], "%.1f");
    pitch = Fmt(m["peak_pitch_rate_rad_s"], "%.2f");
    stride = Fmt(m["stride_length_m"], "%.3f");
    duty = Fmt(m["duty_factor"], "%.2f");
    wleg = Fmt(m["leg_positive_work_J"], "%.1f");
    wtorso = Fmt(m["torso_positive_work_J"], "%.1f");
    torso = Fmt(m["torso_max_range_rad"], "%.3f");
  }
  if (l.is_object()) {
    ratio = Fmt(l["peak_torque_ratio"], "%.2f");
    limits = l["within_limits"].get<bool>() ? "ok" : "OVER";
  }
  std::printf("%-14s %-6s %5.1f %-11s %-12s %-5s %-6s %4d %5d %8.2f %8s %8s %7s %6s %5s %8s %6s %7s %7s\n",
              c["rule"].get<std::string>().c_str(), c["gait"].get<std::string>().c_str(),
              c["distance_m"].get<double>(), c["mode"].get<std::string>().c_str(),
              c["status"].get<std::string>().c_str(), c["dense_passed"].get<bool>() ? "yes" : "no", limits.c_str(),
              c["outer_iterations"].get<int>(), c["inner_iterations"].get<int>(), c["solve_time_s"].get<double>(),
              fpeak.c_str(), frms.c_str(), pitch.c_str(), stride.c_str(), duty.c_str(), wleg.c_str(), wtorso.c_str(),
              ratio.c_str(), torso.c_str());
  std::fflush(stdout);
}

// The plots: one Chart.js line chart per measure and rule, x = final distance,
// one line per gait and torso mode (articulated solid, rigid dashed).
const char* kPlotScript = R"JS(
var COLORS = {walk:'#1f77b4', trot:'#ff7f0e', pace:'#2ca02c', bound:'#d62728', gallop:'#9467bd'};
var MEASURES = [
  ['success', 'success (dense): 1 yes, 0 no', function(c){ return c.success ? 1 : 0; }],
  ['inner', 'inner iterations', function(c){ return c.inner_iterations; }],
  ['solve', 'solve time [s]', function(c){ return c.solve_time_s; }],
  ['fpeak', 'peak ground reaction force, worst foot [N]', function(c){ return c.measures && c.measures.peak_force_N; }],
  ['pitch', 'peak base pitch rate [rad/s]', function(c){ return c.measures && c.measures.peak_pitch_rate_rad_s; }],
  ['stride', 'stride length [m]', function(c){ return c.measures && c.measures.stride_length_m; }],
  ['wleg', 'positive work of the leg joints (full-body torques) [J]', function(c){ return c.measures && c.measures.leg_positive_work_J; }],
  ['wtorso', 'positive work of the torso joints (full-body torques) [J]', function(c){ return c.measures && c.measures.torso_positive_work_J; }],
  ['ratio', 'peak joint torque / effort limit', function(c){ return c.joint_limits && c.joint_limits.peak_torque_ratio; }],
  ['torso', 'largest torso joint range used [rad]', function(c){ return c.measures && c.measures.torso_max_range_rad; }]
];
var cells = DATA.cells, rules = [], gaits = [];
cells.forEach(function(c){ if (rules.indexOf(c.rule) < 0) rules.push(c.rule); if (gaits.indexOf(c.gait) < 0) gaits.push(c.gait); });
var root = document.getElementById('plots');
rules.forEach(function(rule){
  var h = document.createElement('h2'); h.textContent = 'gait cycle rule: ' + rule; root.appendChild(h);
  var grid = document.createElement('div'); grid.className = 'grid'; root.appendChild(grid);
  MEASURES.forEach(function(meas){
    var box = document.createElement('div'); box.className = 'chart'; grid.appendChild(box);
    var cv = document.createElement('canvas'); cv.id = rule + '_' + meas[0]; box.appendChild(cv);
    var datasets = [];
    gaits.forEach(function(g){ ['articulated', 'rigid'].forEach(function(mode){
      var pts = cells.filter(function(c){ return c.rule === rule && c.gait === g && c.mode === mode; })
                     .map(function(c){ var y = meas[2](c); return {x: c.distance_m, y: (y === undefined || y === null) ? null : y}; })
                     .sort(function(a, b){ return a.x - b.x; });
      if (!pts.length) return;
      datasets.push({label: g + ' ' + mode, data: pts, borderColor: COLORS[g] || '#333', backgroundColor: COLORS[g] || '#333',
                     borderDash: mode === 'rigid' ? [6, 4] : [], pointStyle: mode === 'rigid' ? 'rect' : 'circle', spanGaps: false});
    }); });
    new Chart(cv, {type: 'line', data: {datasets: datasets},
      options: {animation: false, responsive: true, maintainAspectRatio: false,
        scales: {x: {type: 'linear', title: {display: true, text: 'final distance [m] (T = ' + DATA.duration_s + ' s)'}},
                 y: meas[0] === 'success' ? {min: 0, max: 1, title: {display: true, text: meas[1]}}
                                          : {title: {display: true, text: meas[1]}}},
        plugins: {title: {display: true, text: meas[1] + ' (' + rule + ')'}, legend: {position: 'bottom'}}}});
  });
});
document.body.dataset.charts = String(document.querySelectorAll('canvas').length);
document.body.dataset.errors = '0';
document.body.dataset.ready = '1';
document.body.dataset.plotsReady = '1';
)JS";

bool WritePlots(const json& out, const std::string& path, std::string* err) {
  const char* env = std::getenv("VERTEBRA_JS_DIR");
  const std::string root = env && *env ? env : "/usr/share/javascript";
  const std::string chart = root + "/chart.js/chart.min.js";
  if (!fs::is_regular_file(chart)) {
    *err = chart + ": not found; the plots inline it from the Debian package 'libjs-chart.js' (apt-get install "
           "libjs-chart.js, or run tools/install-deps.sh)";
    return false;
  }
  std::ofstream os(path);
  os << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>vertebra torso comparison</title>\n"
        "<style>body{font-family:sans-serif;margin:1em}.grid{display:grid;grid-template-columns:repeat(3,1fr);"
        "gap:1em}.chart{height:320px}</style>\n<script>"
     << EscapeScript(ReadText(chart)) << "</script>\n</head><body>\n<h1>Articulated (solid) versus rigid (dashed) torso</h1>\n"
     << "<p>vertebra-bench --torso-comparison; robot " << out.value("robot", std::string()) << ", " << out.value("cpu", std::string())
     << ". Joint limits are checked after the solve, not constrained.</p>\n<div id=\"plots\"></div>\n<script>var DATA = "
     << EscapeScript(out.dump()) << ";\n" << kPlotScript << "</script>\n</body></html>\n";
  if (!os) {
    *err = path + ": write failed";
    return false;
  }
  return true;
}

std::string CpuModelLine() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string l; std::getline(in, l);)
    if (l.rfind("model name", 0) == 0) {
      const auto c = l.find(':');
      if (c != std::string::npos) return l.substr(c + 2);
    }
  return "unknown";
}

}  // namespace
}  // namespace vertebra::bench

int RunTorsoComparison(int argc, char** argv) {
  using namespace vertebra;
  using namespace vertebra::bench;
  CLI::App app{"vertebra-bench --torso-comparison: the thesis Figure 5-2 grid (gaits x final distances, flat "
               "ground) for the articulated and the rigid torso under each gait cycle rule, with dense success, "
               "joint-limit checks of the IK conversion and physical measures per plan. Writes every plan, its "
               "joints.csv and joints.summary.json under --out-dir, plus comparison.json and comparison.html.\n"
               "Exit codes: 0 every cell ran (whatever its outcome); 2 bad input."};
  app.allow_windows_style_options(false);
  bool flag = false;
  std::string out_dir = "torso_comparison", robot = "spot_articulated";
  std::vector<std::string> gaits = {"walk", "trot", "pace", "bound", "gallop"};
  std::vector<std::string> rules = {"fixed", "speed_adaptive"};
  std::vector<std::string> modes = {"articulated", "rigid"};
  std::vector<double> distances = {1, 2, 3, 4, 5, 6, 7};
  double duration = 3.0, max_time = 30.0;
  int threads = 0;
  bool joint_limits = true, no_joint_limits = false;
  app.add_flag("--torso-comparison", flag, "run the comparison (the dispatch flag of vertebra-bench)");
  app.add_option("--out-dir", out_dir, "output directory (created)")->capture_default_str();
  app.add_option("--gaits", gaits, "comma-separated gaits")->delimiter(',')->capture_default_str();
  app.add_option("--distances", distances, "comma-separated final distances [m]")->delimiter(',')->capture_default_str();
  app.add_option("--duration", duration, "horizon T [s]")->capture_default_str();
  app.add_option("--rules", rules, "comma-separated gait cycle rules (fixed, speed_adaptive)")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--modes", modes, "comma-separated torso modes (articulated, rigid)")->delimiter(',')->capture_default_str();
  app.add_option("--max-time", max_time, "wall-clock budget per solve [s]; a cell over it reports time_limit")
      ->capture_default_str();
  app.add_option("--threads", threads, "Ceres and IK threads per cell (0: number of cores)")->capture_default_str();
  auto* jl_on = app.add_flag("--joint-limits", joint_limits,
                             "the four joint-space families (joint_limits.leg_position, leg_velocity, leg_torque, "
                             "torso_torque) in every cell, so that success also means within the limits at the "
                             "constraint points and densely (their default; kept for older command lines)");
  app.add_flag("--no-joint-limits", no_joint_limits,
               "turn the four joint-space families off in every cell (the limits are then only checked on the IK "
               "conversion after the solve)")
      ->excludes(jl_on);
  app.add_option("--robot", robot, "robot id; the rigid mode is the same robot with rigid: true")->capture_default_str();
  if (const std::optional<int> exit_code = vertebra::cli::ParseOrExitCode(app, argc, argv)) return *exit_code;
  auto bad = [](const std::string& m) {
    std::cerr << "vertebra-bench --torso-comparison: " << m << "\n";
    return 2;
  };
  joint_limits = !no_joint_limits;
  for (const std::string& g : gaits) {
    auto t = GaitTypeFromName(g);
    if (!t.ok()) return bad("--gaits: " + t.status().message());
  }
  for (const std::string& r : rules)
    if (r != "fixed" && r != "speed_adaptive")
      return bad("--rules: '" + r + "' is not a gait cycle rule (fixed, speed_adaptive)");
  for (const std::string& m : modes)
    if (m != "articulated" && m != "rigid") return bad("--modes: '" + m + "' is not a torso mode (articulated, rigid)");
  if (gaits.empty() || rules.empty() || modes.empty() || distances.empty())
    return bad("--gaits, --distances, --rules, --modes: each needs at least one value");
  for (double d : distances)
    if (!std::isfinite(d) || d < 0.0 || d > 100.0) return bad("--distances: each must be in [0, 100] m");
  if (!std::isfinite(duration) || !(duration > 0.0) || duration > 60.0) return bad("--duration: must be in (0, 60] s");
  if (!std::isfinite(max_time) || !(max_time > 0.0)) return bad("--max-time: must be a finite number > 0");
  if (threads < 0 || threads > 256) return bad("--threads: must be in 0..256");
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir)) return bad("--out-dir: cannot create '" + out_dir + "'");
  auto model = LoadRobot(robot);
  if (!model.ok()) return bad("--robot: " + model.status().message());

  const std::string cpu = CpuModelLine();
  std::printf("CPU: %s (%u hardware threads); robot %s, T %.2f s, max_time %.1f s per solve\n", cpu.c_str(),
              std::thread::hardware_concurrency(), robot.c_str(), duration, max_time);
  PrintHeader();
  nlohmann::json out = {{"robot", robot},
                        {"cpu", cpu},
                        {"duration_s", duration},
                        {"max_time_s", max_time},
                        {"threads", threads},
                        {"torso_torque_note",
                         "joints.csv torques are full-body inverse dynamics for every joint (torso included); "
                         "leg_positive_work_J and torso_positive_work_J integrate max(0, tau qd) over them"},
                        {"joint_limit_families", joint_limits},
                        {"joint_limits_note",
                         joint_limits ? "the joint-space families are constraints of every solve (their default); "
                                        "joint_limits also reports the full-body check of the IK conversion"
                                      : "joint limits are checked on the IK conversion after the solve; the "
                                        "joint-space families are off (--no-joint-limits)"},
                        {"cells", nlohmann::json::array()}};
  const std::string json_path = (fs::path(out_dir) / "comparison.json").string();
  for (const std::string& rule : rules)
    for (const std::string& gait : gaits)
      for (double d : distances)
        for (const std::string& mode : modes) {
          const bool rigid = mode == "rigid";
          const std::string dir = (fs::path(out_dir) / rule / CellName(gait, d, rigid)).string();
          nlohmann::json cell = RunCell(*model, robot, rule, gait, d, duration, rigid, max_time, threads, joint_limits, dir);
          PrintRow(cell);
          out["cells"].push_back(cell);
          // Rewritten after every cell, so an interrupted run keeps what it has.
          std::ofstream os(json_path);
          os << out.dump(2) << "\n";
          if (!os) return bad("--out-dir: cannot write '" + json_path + "'");
        }
  std::string err;
  const std::string html = (fs::path(out_dir) / "comparison.html").string();
  if (!WritePlots(out, html, &err))
    std::fprintf(stderr, "vertebra-bench --torso-comparison: plots not written: %s\n", err.c_str());
  std::printf("wrote %s and %s\n", json_path.c_str(), html.c_str());
  return 0;
}
