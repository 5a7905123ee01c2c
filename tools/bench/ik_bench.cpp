// IK micro-benchmarks on spot_articulated: the closed-form leg IK for one
// leg (target <= 200 ns) and a whole 3 s plan converted at 1 kHz (target
// <= 10 ms; the plan is solved once, before timing, with the default problem),
// on one thread and on all hardware threads.
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>

#include "vertebra/ik/leg_ik.h"
#include "vertebra/ik/plan_to_joints.h"
#include "vertebra/ik/robot_ik.h"
#include "vertebra/job/plan_job.h"

namespace vertebra {
namespace {

RobotModelPtr SpotModel() {
  static const RobotModelPtr model = [] {
    auto r = LoadRobot("spot_articulated");
    if (!r.ok()) {
      std::fprintf(stderr, "vertebra-bench: %s\n", r.status().message().c_str());
      std::exit(1);
    }
    return *r;
  }();
  return model;
}

void BM_LegIkAnalytic(benchmark::State& state) {
  const RobotModel& m = *SpotModel();
  auto ik = RobotIk::FromModel(m);
  const LegIk& leg = ik->leg(kLF);
  // 256 reachable targets around the nominal foot, in the segment frame.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec3> targets;
  for (int i = 0; i < 256; ++i)
    targets.push_back(m.leg(kLF).r_SF_nominal + Vec3(0.1 * u(rng), 0.05 * u(rng), 0.08 * u(rng)));
  LegVector q;
  size_t k = 0;
  int flagged = 0;
  for (auto _ : state) {
    const LegIkResult r = leg.Solve(targets[k++ & 255], &q);
    flagged += !r.reached();
    benchmark::DoNotOptimize(q.data());
  }
  state.counters["flagged"] = flagged;
  state.SetLabel(LegIkMethodName(leg.method()));
}

const PlanJobResult& DefaultPlan() {
  static const std::unique_ptr<PlanJobResult> job = [] {
    ProblemConfig config;  // articulated bound, 2.5 m in 3 s
    PlanJobOptions opt;
    opt.model = SpotModel();
    auto j = std::make_unique<PlanJobResult>(RunPlanJob(config, opt));
    if (j->problem == nullptr) {
      std::fprintf(stderr, "vertebra-bench: plan failed: %s\n", j->message.c_str());
      std::exit(1);
    }
    return j;
  }();
  return *job;
}

// range(0) = 1: with the CD / TRBD model-accuracy check; 0: joints only.
// range(1): threads (PlanToJointsOptions::threads; 0 = the hardware threads).
// Wall time is the measure (UseRealTime): CPU time counts the calling thread only.
void BM_PlanToJoints(benchmark::State& state) {
  const Trajectory& tr = DefaultPlan().problem->trajectory();
  PlanToJointsOptions opt;
  opt.rate_hz = 1000.0;
  opt.model_accuracy = state.range(0) != 0;
  opt.threads = static_cast<int>(state.range(1));
  int samples = 0;
  for (auto _ : state) {
    auto jt = PlanToJoints(SpotModel(), tr, opt);
    if (!jt.ok()) {
      state.SkipWithError(jt.status().message().c_str());
      break;
    }
    samples = jt->num_samples();
    benchmark::DoNotOptimize(jt->q.data());
  }
  state.counters["samples"] = samples;
  state.counters["threads"] = opt.threads > 0 ? opt.threads : std::thread::hardware_concurrency();
  state.SetLabel(opt.model_accuracy ? "with model accuracy" : "joints only");
}

BENCHMARK(BM_LegIkAnalytic);
BENCHMARK(BM_PlanToJoints)
    ->ArgNames({"accuracy", "threads"})
    ->Args({0, 1})
    ->Args({0, 0})
    ->Args({1, 1})
    ->Args({1, 0})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vertebra
