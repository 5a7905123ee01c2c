// vertebra-solve: plans a motion from a YAML problem file (or the embedded
// defaults: the thesis's articulated bound, 2.5 m in 3 s, flat ground).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>

#include "cli_checks.h"
#include "vertebra/solver/solver.h"
#include "vertebra/job/plan_job.h"
#include "view/view_html.h"

int main(int argc, char** argv) {
  using namespace vertebra;
  CLI::App app{"Plans base, torso-joint, foot and contact-force trajectories (TRBD) and writes "
               "trajectory.csv, plan.json and report.json to --out.\n"
               "Exit codes: 0 success; 2 bad input (the field is named); 3 not feasible within the "
               "iteration limits or rejected up front; 4 time budget reached (best iterate written)."};
  std::string config_file, robot, gait, terrain, out_dir;
  double distance = NAN, duration = NAN, max_time = NAN, rate = NAN;
  bool rigid = false, view = false;
  app.add_option("--config", config_file, "YAML problem file (config/problems/*.yaml)");
  app.add_option("--robot", robot, "robot id or role-file path (default spot_articulated)");
  app.add_option("--gait", gait, "stand, walk, trot, pace, bound, gallop or pronk");
  app.add_option("--distance", distance, "distance to travel along the heading [m]");
  app.add_option("--duration", duration, "horizon T [s]");
  app.add_option("--terrain", terrain, "flat, block, stairs, gap, slope, chimney or height_map");
  app.add_flag("--rigid", rigid, "no torso-joint variables (torso locked at nominal)");
  app.add_option("--max-time", max_time, "wall-clock budget [s]");
  app.add_option("--rate", rate, "trajectory.csv sample rate [Hz] (default 100)");
  app.add_option("--out", out_dir, "output directory")->required();
  app.add_flag("--view", view, "also write OUT/view.html (vertebra-view) when a plan was written");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  // A flag given with an empty value is an error, not "use the default".
  if (const std::string flag = cli::FirstEmptyValue(app); !flag.empty()) {
    std::cerr << "vertebra-solve: " << flag << ": must not be empty\n";
    return 2;
  }
  try {
    ProblemConfig config;
    if (!config_file.empty()) {
      Status s = LoadProblemFile(config_file, &config);
      if (!s.ok()) {
        std::cerr << "vertebra-solve: " << s.message() << "\n";
        return 2;
      }
    }
    if (!robot.empty()) config.robot = robot;
    if (!gait.empty()) config.gait = gait;
    if (!terrain.empty()) {
      config.terrain = terrain;
      config.terrain_params = {};
    }
    if (rigid) config.rigid = true;
    if (!std::isnan(distance)) config.distance = distance;
    if (!std::isnan(duration)) config.duration = duration;
    if (!std::isnan(max_time)) config.max_time = max_time;
    if (!std::isnan(rate)) config.output_rate = rate;
    // Flags given as NaN or Inf must be rejected too.
    for (auto [name, v] : {std::pair<const char*, double>{"--distance", distance}, {"--duration", duration},
                           {"--max-time", max_time}, {"--rate", rate}}) {
      if (app.count(name) && !std::isfinite(v)) {
        std::cerr << "vertebra-solve: " << name << ": must be a finite number\n";
        return 2;
      }
    }
    const int rc = RunSolveAndWrite(config, out_dir, std::cerr);
    if (!view || !std::filesystem::exists(std::filesystem::path(out_dir) / "plan.json")) return rc;
    const view::ViewOutcome v = view::WriteViewHtml(out_dir);
    if (v.exit_code != 0) {
      std::cerr << "vertebra-solve: --view: " << v.message << "\n";
      return rc == 0 ? v.exit_code : rc;
    }
    std::cerr << "vertebra-solve: view: " << v.html_path << "\n";
    return rc;
  } catch (const std::exception& e) {
    std::cerr << "vertebra-solve: internal error: " << e.what() << "\n";
    return 1;
  }
}
