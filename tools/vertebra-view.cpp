// vertebra-view: one self-contained HTML page (3-D playback, plots linked to a
// time slider, the report at a glance) from a plan's results folder, and
// optionally PNG renderings of it through headless Chromium.
//
//   vertebra-view RESULTS_DIR [--out view.html] [--joints joints.csv] [--mesh-path DIR]...
//                 [--mesh-max-mb MB] [--png [--png-dir D]]
//
// Exit codes: 0 written; 2 bad input (the missing or corrupt file is named,
// nothing is written); 1 environment (a library, asset or chromium missing).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "view/view_html.h"

namespace {

// Runs argv (no shell) and returns its exit status, or -1 if it could not start.
int Run(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    execvp(args[0], args.data());
    std::perror(args[0]);
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  using namespace vertebra::view;
  CLI::App app{
      "Writes ONE self-contained HTML file (three.js and Chart.js from Debian inlined; opens offline from "
      "disk) showing a plan: 3-D playback of the robot on its terrain with contact forces, footholds and "
      "the CoM path; plots linked to the time slider; the report at a glance.\n"
      "With --png, also renders the plots and one 3-D still per contact switch to PNG files through "
      "headless Chromium.\n"
      "Exit codes: 0 written; 2 bad input (the missing or corrupt file is named, nothing written); 1 "
      "environment (a JavaScript library, viewer asset or chromium not installed)."};
  std::string dir, out, joints, png_dir;
  bool png = false, quiet = false;
  ViewOptions opt;
  app.add_option("RESULTS_DIR", dir, "results folder (plan.json, trajectory.csv, report.json; optional "
                                     "joints.csv, joints.summary.json, dense.csv)")
      ->required();
  app.add_option("--out", out, "HTML path (default RESULTS_DIR/view.html)");
  app.add_option("--joints", joints, "joints.csv (default RESULTS_DIR/joints.csv if present, else the IK "
                                     "runs in process)");
  app.add_flag("--png", png, "also render plots and 3-D stills to PNG through headless chromium");
  app.add_option("--png-dir", png_dir, "folder for the PNG files (default RESULTS_DIR/png)");
  app.add_option("--pose-rate", opt.pose_rate_hz, "3-D frames per second of plan time (default 50; the "
                                                  "page interpolates)")
      ->check(CLI::Range(1.0, 1000.0));
  app.add_option("--max-points", opt.max_plot_points, "samples per plot series before min/max thinning "
                                                      "(default 1500)")
      ->check(CLI::Range(10, 1000000));
  app.add_option("--mesh-path", opt.mesh_paths,
                 "folder searched for the URDF's mesh files (repeatable; package://PKG/REST is looked for as "
                 "DIR/PKG/REST and DIR/REST, a relative name as DIR/NAME; then $VERTEBRA_MESH_PATH, then the "
                 "URDF's own folders). STL, OBJ and DAE files found are inlined; links whose file is not found "
                 "are drawn as their collision shape or a bone line, named in the legend");
  app.add_option("--mesh-max-mb", opt.max_mesh_mb, "inlined mesh files in all [MB] (default 25); meshes past "
                                                   "the cap fall back, named in the legend")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_flag("--quiet", quiet, "print only errors");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kViewBadInput;
  }
  opt.out = out;
  opt.joints_csv = joints;
  const ViewOutcome r = WriteViewHtml(dir, opt);
  if (r.exit_code != kViewOk) {
    std::cerr << "vertebra-view: " << r.message << "\n";
    return r.exit_code;
  }
  if (!quiet) {
    std::printf("vertebra-view: wrote %s (%.2f MB in %.2f s; %d links, %d frames, %d plots, %d series)\n",
                r.html_path.c_str(), r.html_bytes / 1e6, r.generation_s, r.counts["links"].get<int>(),
                r.counts["frames"].get<int>(), r.counts["plots"].get<int>(), r.counts["series"].get<int>());
    for (const std::string& f : r.inlined_files) std::printf("  inlined %s\n", f.c_str());
    if (!r.mesh_files.empty())
      std::printf("  meshes: %zu files inlined (%.2f MB)\n", r.mesh_files.size(), r.mesh_bytes / 1e6);
    if (!r.mesh_fallbacks.empty()) {
      std::printf("  meshes not drawn (%zu links, drawn as collision shape or bone line; --mesh-path DIR):\n",
                  r.mesh_fallbacks.size());
      for (const std::string& f : r.mesh_fallbacks) std::printf("    %s\n", f.c_str());
    }
  }
  if (!png) return 0;
  std::string assets, err;
  if (!FindViewAssetDir(&assets, &err)) {
    std::cerr << "vertebra-view: " << err << "\n";
    return kViewEnvironment;
  }
  if (png_dir.empty()) png_dir = (fs::path(dir) / "png").string();
  const std::string driver = (fs::path(assets) / "vertebra-view-browser.py").string();
  const int rc = Run({"python3", driver, "png", fs::absolute(r.html_path).string(), png_dir});
  if (rc != 0) {
    std::cerr << "vertebra-view: --png: " << driver << " failed (exit " << rc
              << "; it needs python3 and chromium, tools/install-deps.sh)\n";
    return kViewEnvironment;
  }
  return 0;
}
