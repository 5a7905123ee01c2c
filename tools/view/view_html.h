// vertebra-view's generator: one self-contained HTML file from a plan's results
// folder (plan.json, trajectory.csv, report.json; optional joints.csv,
// joints.summary.json, dense.csv). Used by vertebra-view, vertebra-solve --view
// and vertebra-client plan --view.
//
// The page inlines three.js and Chart.js from their Debian packages (libjs-three,
// libjs-chart.js), the viewer's own files from tools/view/ (viewer-*.js, viewer.css,
// template.html), the robot's mesh files when found locally, and the data as one
// JSON object, so it opens offline from disk.
// Files read at generation time:
//   viewer assets  $VERTEBRA_VIEW_DIR, else the source tree's tools/view/, else
//                  <binary>/../share/vertebra/view, else the install prefix's
//                  share/vertebra/view (the first folder holding viewer-core.js)
//   three.js       /usr/share/javascript/three/three.min.js
//   OrbitControls  /usr/share/javascript/three/examples/js/controls/OrbitControls.js
//   Chart.js       /usr/share/javascript/chart.js/chart.min.js
//   mesh loaders   /usr/share/javascript/three/examples/js/loaders/{STL,OBJ,Collada}Loader.js
//                  (only those whose format a found mesh file has)
// ($VERTEBRA_JS_DIR replaces /usr/share/javascript in the three paths.)
//
// Display data: link poses at `pose_rate_hz` (the page interpolates between
// frames); plot series are the exact samples (plan at up to 1 kHz, joints.csv
// rows, dense.csv rows), thinned when longer than `max_plot_points` by keeping
// the smallest and largest sample of each time bucket, so peaks survive.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace vertebra::view {

// Exit codes: 0 written; 2 bad input (a missing or corrupt results file, named);
// 1 the environment (a JavaScript library or viewer asset not installed, named).
enum ViewExitCode : int { kViewOk = 0, kViewEnvironment = 1, kViewBadInput = 2 };

struct ViewOptions {
  std::string out;         // HTML path; default <dir>/view.html
  std::string joints_csv;  // default <dir>/joints.csv when it exists, else IK in process
  double pose_rate_hz = 50.0;   // 3-D frames per second of plan time
  int max_plot_points = 1500;   // per series, before thinning (2 per bucket)
  // Folders searched for URDF mesh files (package:// and relative names; rule in
  // view_robot.cpp), before $VERTEBRA_MESH_PATH (colon-separated) and the URDF's folders.
  std::vector<std::string> mesh_paths;
  double max_mesh_mb = 25.0;    // inlined mesh files in all [MB]; the rest fall back
};

struct ViewOutcome {
  int exit_code = kViewBadInput;
  std::string message;             // the error, naming the file; empty on success
  std::string html_path;           // written file
  std::size_t html_bytes = 0;
  double generation_s = 0.0;       // wall-clock time to read, convert and write [s]
  std::vector<std::string> inlined_files;  // library and asset paths used
  nlohmann::json counts;           // links, frames, plots, series (as the page reports them)
  std::vector<std::string> mesh_files;     // mesh files inlined
  double mesh_bytes = 0;                   // their inlined size [bytes]
  std::vector<std::string> mesh_fallbacks; // "link: file (reason)" for meshes not drawn
};

// Reads the results folder and writes the HTML. Never throws; on any error
// nothing is written (the file appears by rename only when complete).
ViewOutcome WriteViewHtml(const std::string& results_dir, const ViewOptions& options = {});

// The folder with viewer-*.js, viewer.css, template.html and vertebra-view-browser.py
// (rule above), or an error message naming the places searched.
bool FindViewAssetDir(std::string* dir, std::string* error);

}  // namespace vertebra::view
