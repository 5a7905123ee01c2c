// The plan does not depend on the number of evaluation threads
// (problem/parallel_evaluation.h): the default example (bound 2.5 m in 3 s) and
// the headline (bound 4 m in 3 s) solved with 1 and with 2 threads give the same
// iterations and the same value of every parameter.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "vertebra/job/plan_job.h"

namespace vertebra {
namespace {

struct Solved {
  PlanJobResult job;
  std::vector<double> parameters;  // every number of plan.json's trajectory (nodes and times)
};

void Flatten(const nlohmann::json& j, std::vector<double>* out) {
  if (j.is_number()) out->push_back(j.get<double>());
  if (j.is_array() || j.is_object())
    for (const auto& e : j) Flatten(e, out);
}

Solved SolveWithThreads(double distance, int threads) {
  static const RobotModelPtr model = [] {
    auto m = LoadRobot("spot_articulated");
    EXPECT_TRUE(m.ok()) << m.status().message();
    return m.ok() ? *m : RobotModelPtr();
  }();
  ProblemConfig c;
  c.robot = "spot_articulated";
  c.gait = "bound";
  c.distance = distance;
  c.duration = 3.0;
  c.threads = threads;
  c.max_time = 120.0;  // iterations, not the clock, must end the solve
  PlanJobOptions o;
  o.model = model;
  Solved s;
  s.job = RunPlanJob(c, o);
  if (s.job.problem) {
    auto text = SerializePlanOutputs(s.job);
    EXPECT_TRUE(text.ok()) << text.status().message();
    if (text.ok()) {
      nlohmann::json plan = nlohmann::json::parse(text->plan_json);
      plan.erase("problem");  // the echo of the request, which names the thread count
      Flatten(plan, &s.parameters);
    }
  }
  return s;
}

void ExpectSamePlan(double distance) {
  const Solved one = SolveWithThreads(distance, 1);
  ASSERT_GT(one.parameters.size(), 100u);
  const Solved two = SolveWithThreads(distance, 2);
  ASSERT_NE(one.job.problem, nullptr) << one.job.message;
  ASSERT_NE(two.job.problem, nullptr) << two.job.message;
  EXPECT_EQ(one.job.exit_code, two.job.exit_code);
  EXPECT_EQ(one.job.solve.outer_iterations, two.job.solve.outer_iterations);
  EXPECT_EQ(one.job.solve.inner_iterations, two.job.solve.inner_iterations);
  EXPECT_EQ(one.job.report["timing"]["threads"].get<int>(), 1);
  EXPECT_EQ(two.job.report["timing"]["threads"].get<int>(), 2);
  ASSERT_EQ(one.parameters.size(), two.parameters.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < one.parameters.size(); ++i)
    worst = std::max(worst, std::abs(one.parameters[i] - two.parameters[i]));
  std::printf("[   info   ] bound %.1f m / 3 s: %d outer, %d inner; largest parameter difference 1 vs 2 threads %.3g\n",
              distance, one.job.solve.outer_iterations, one.job.solve.inner_iterations, worst);
  EXPECT_LE(worst, 1e-9);
}

TEST(ThreadCount, DefaultPlanIsTheSameForOneAndTwoThreads) { ExpectSamePlan(2.5); }
TEST(ThreadCount, HeadlinePlanIsTheSameForOneAndTwoThreads) { ExpectSamePlan(4.0); }

}  // namespace
}  // namespace vertebra
