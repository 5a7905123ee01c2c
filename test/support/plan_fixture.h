// A real plan for the IK tests: solved once per test binary with the library
// (the thesis's articulated bound, shortened to 1.5 m in 2 s to keep the
// tests quick), robot loaded from the source tree's config/.
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "vertebra/model/robot_model.h"
#include "vertebra/job/plan_job.h"

namespace vertebra {
namespace testing_support {

inline RobotModelPtr LoadTestRobot(const std::string& path) {
  auto r = LoadRobot(path);
  if (!r.ok()) {
    ADD_FAILURE() << r.status().message();
    return nullptr;
  }
  return *r;
}

inline RobotModelPtr SpotArticulated() {
  static RobotModelPtr m =
      LoadTestRobot(std::string(VERTEBRA_CONFIG_DIR_FOR_TESTS) + "/robots/spot_articulated.yaml");
  return m;
}

// The solved plan (problem owns the Trajectory). Null on failure.
inline const PlanJobResult* BoundPlan() {
  static std::unique_ptr<PlanJobResult> job = [] {
    ProblemConfig config;
    config.gait = "bound";
    config.distance = 1.5;
    config.duration = 2.0;
    config.threads = 2;
    config.max_refinements = 0;  // a real plan is enough here; dense success is tested in solver/
    PlanJobOptions opt;
    opt.model = SpotArticulated();
    auto j = std::make_unique<PlanJobResult>(RunPlanJob(config, opt));
    if (j->problem == nullptr) {
      std::fprintf(stderr, "plan_fixture: %s\n", j->message.c_str());
      return std::unique_ptr<PlanJobResult>();
    }
    return j;
  }();
  return job.get();
}

}  // namespace testing_support
}  // namespace vertebra
