// vertebra-solve: plans a motion from a YAML problem file (or the embedded
// defaults: the thesis's articulated bound, 2.5 m in 3 s, flat ground).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>

#include "cli_checks.h"
#include "vertebra/common/allocator.h"
#include "vertebra/solver/solver.h"
#include "vertebra/io/plan_io.h"
#include "vertebra/job/plan_job.h"
#include "view/view_html.h"

int main(int argc, char** argv) {
  vertebra::TuneAllocatorForPlanning();  // common/allocator.h
  using namespace vertebra;
  CLI::App app{"Plans base, torso-joint, foot and contact-force trajectories (TRBD) and writes "
               "trajectory.csv, plan.json and report.json to --out.\n"
               "Exit codes: 0 success; 2 bad input (the field is named); 3 not feasible within the "
               "iteration limits or rejected up front; 4 time budget reached (best iterate written)."};
  std::string config_file, robot, gait, terrain, out_dir, initial_state_file, warm_start_file;
  double distance = NAN, duration = NAN, max_time = NAN, rate = NAN, elapsed = NAN;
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
  app.add_option("--initial-state", initial_state_file,
                 "JSON (or YAML) file with the initial_state block's fields: plan from this state "
                 "(overrides the problem file's initial_state)");
  app.add_option("--warm-start", warm_start_file,
                 "previous plan.json: warm start from it shifted by --elapsed; without an initial state, "
                 "the plan starts from that plan's state at --elapsed");
  app.add_option("--elapsed", elapsed, "time since the --warm-start plan's start [s] (default 0)");
  app.add_flag("--view", view, "also write OUT/view.html (vertebra-view) when a plan was written");
  if (const std::optional<int> exit_code = vertebra::cli::ParseOrExitCode(app, argc, argv)) return *exit_code;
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
                           {"--max-time", max_time}, {"--rate", rate}, {"--elapsed", elapsed}}) {
      if (app.count(name) && !std::isfinite(v)) {
        std::cerr << "vertebra-solve: " << name << ": must be a finite number\n";
        return 2;
      }
    }
    if (!initial_state_file.empty()) {
      InitialState state;
      Status s = LoadInitialStateFile(initial_state_file, &state);
      if (s.ok()) {
        config.initial_state = state;
        s = config.Validate();
      }
      if (!s.ok()) {
        std::cerr << "vertebra-solve: --initial-state: " << s.message() << "\n";
        return 2;
      }
    }
    if (app.count("--elapsed") && warm_start_file.empty()) {
      std::cerr << "vertebra-solve: --elapsed: needs --warm-start\n";
      return 2;
    }
    PlanJobOptions options;
    LoadedPlan previous;
    if (!warm_start_file.empty()) {
      auto model = LoadRobot(config.robot);
      if (!model.ok()) {
        std::cerr << "vertebra-solve: " << model.status().message() << "\n";
        return 2;
      }
      auto loaded = ReadPlanJson(warm_start_file, model->get());
      if (!loaded.ok()) {
        std::cerr << "vertebra-solve: --warm-start: " << loaded.status().message() << "\n";
        return 2;
      }
      previous = std::move(loaded).value();
      const double e = std::isnan(elapsed) ? 0.0 : elapsed;
      if (e < 0.0 || e >= previous.trajectory->duration()) {
        std::cerr << "vertebra-solve: --elapsed: " << e << " s, expected a time in [0, "
                  << previous.trajectory->duration() << ") s (the --warm-start plan's horizon)\n";
        return 2;
      }
      if (!config.initial_state) {
        // The previous plan's state at `elapsed`; its own start phase times from its problem block.
        std::array<double, kNumFeet> phase0{};
        if (previous.problem.contains("initial_state")) {
          const nlohmann::json& feet = previous.problem["initial_state"]["feet"];
          for (int i = 0; i < kNumFeet; ++i)
            if (feet.contains(FootName(i)) && feet[FootName(i)].contains("phase_time") &&
                feet[FootName(i)]["phase_time"].is_number())
              phase0[i] = feet[FootName(i)]["phase_time"].get<double>();
        }
        config.initial_state = InitialStateFromTrajectory(*previous.trajectory, phase0, e);
      }
      options.model = *model;
      options.warm_start = PlanWarmStart{previous.trajectory.get(), e, nullptr, warm_start_file};
    }
    const int rc = RunSolveAndWrite(config, out_dir, std::cerr, options);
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
