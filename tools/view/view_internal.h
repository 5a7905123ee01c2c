// Internal parts of vertebra-view's generator (view_html.h), shared by
// view_data.cpp (inputs, joints, terrain), view_robot.cpp (URDF visuals),
// view_plots.cpp (plot series) and view_html.cpp (frames, page assembly).
// Units SI; frames I (world, z up), B (base), full-tree body frames.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "view_html.h"
#include "vertebra/model/robot_model.h"
#include "vertebra/problem/trajectory.h"
#include "vertebra/io/trajectory_csv.h"
#include "vertebra/terrain/terrain.h"

namespace vertebra::view::internal {

using json = nlohmann::json;

// Thrown inside the generator, caught by WriteViewHtml (never escapes it).
struct Failure {
  int code;
  std::string message;
};
[[noreturn]] inline void Bad(const std::string& message) { throw Failure{kViewBadInput, message}; }
[[noreturn]] inline void Missing(const std::string& message) { throw Failure{kViewEnvironment, message}; }

// Display rounding: `digits` significant digits; or to a power-of-ten step.
double Sig(double v, int digits = 6);
double Step(double v, double step);

// Whole file as text (Missing naming the path if unreadable).
std::string ReadText(const std::string& path);
// A JSON object from a file; Bad naming `name` and the path otherwise.
json ReadJsonFile(const std::string& path, const std::string& name);

// Joint positions, rates and torques over time, in model joint order.
struct JointTable {
  std::vector<double> t;                        // [s], increasing
  std::vector<std::vector<double>> q, qd, tau;  // [joint][sample]: rad (m), rad/s, N m
  std::string source;                           // file, or "in-process IK at R Hz"
};
// joints.csv by column name, checked against the model and the plan's duration T [s].
JointTable JointsFromCsv(const std::string& path, const RobotModel& model, double duration);
// The plan converted in process (PlanToJoints, no model-accuracy check); fills its summary.
JointTable JointsFromPlan(const RobotModelPtr& model, const Trajectory& traj, const json& problem,
                          json* summary);
// Linear interpolation of samples v(ts) at t, held at the ends.
double Interp(const std::vector<double>& ts, const std::vector<double>& v, double t);

// Pose as [x, y, z, qx, qy, qz, qw] (1e-5 m, 1e-6).
json PoseJson(const Eigen::Isometry3d& X);

struct Visuals {
  // {link, body (index into bodies), pose (in the body), shape, color, hasColor, kind
  // (visual, mesh, collision, bone); a mesh also has its fallback {shape, pose, kind}}
  json shapes = json::array();
  std::vector<int> bodies;      // full-tree body indices whose poses the page needs
  json legend;                  // counts per kind
  int links_drawn = 0;
  json meshes = json::array();  // inlined files {name, format, bytes, base64 | text}
  std::vector<std::string> mesh_files;  // their paths
  double mesh_bytes = 0;        // inlined size (STL counted as base64) [bytes]
  std::vector<std::string> loaders;     // formats present: stl, obj, dae
  json fallbacks = json::array();       // {link, file, reason, as} for meshes not drawn
};
// Every URDF link with a visual, attached to the full-tree body it is fixed to;
// mesh files found by the rule in view_robot.cpp are inlined.
Visuals BuildVisuals(const RobotModel& model, const ViewOptions& options);

// The plan's terrain (problem.terrain of plan.json); flat with a note if it cannot be rebuilt.
std::unique_ptr<Terrain> TerrainFromProblem(const json& problem, const std::string& dir, std::string* note);

struct PlotInputs {
  const Trajectory* trajectory = nullptr;
  const RobotModel* model = nullptr;
  const Terrain* terrain = nullptr;
  double mu = 0.8;                  // friction coefficient used by the plan
  bool rigid = false;
  const JointTable* joints = nullptr;
  const CsvTable* dense = nullptr;  // dense.csv, or null
  const json* report = nullptr;     // report.json
  const json* schedule = nullptr;   // per foot {foot, stances: [[t0, t1], ...]}
  int max_points = 1500;
};
struct PlotsOut {
  json plots = json::array();
  int series = 0;  // over all plots
  int charts = 0;  // plots with at least one series (what the page draws)
};
PlotsOut BuildPlots(const PlotInputs& in);

}  // namespace vertebra::view::internal
