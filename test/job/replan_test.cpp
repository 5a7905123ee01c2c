// Replanning (issue 14): warm starts from an exact solution and from a plan shifted by
// the elapsed time, with the first node pinned to the given state. Real robot
// (config/robots/spot_articulated), real solves.
#include <cmath>

#include <gtest/gtest.h>

#include "support/initial_state_checks.h"
#include "vertebra/job/plan_job.h"
#include "vertebra/problem/initial_state.h"
#include "vertebra/terrain/terrain_factory.h"

namespace vertebra {
namespace {

struct Fixture {
  RobotModelPtr model;
  ProblemConfig config;
  PlanJobResult job;
};

// Trot 0.3 m in 1.5 s from rest, the gait's durations as they are (a replan needs the
// same cycle as the plan it continues).
const Fixture& First() {
  static const Fixture f = [] {
    Fixture x;
    auto model = LoadRobot("spot_articulated");
    EXPECT_TRUE(model.ok()) << model.status().message();
    x.model = *model;
    x.config.robot = "spot_articulated";
    x.config.gait = "trot";
    x.config.duration = 1.5;
    x.config.cycle_rule = "fixed";
    x.config.goal_xy = Eigen::Vector2d(0.3, 0.0);
    x.config.threads = 2;
    auto terrain = MakeTerrain("flat", {});
    x.config.initial_state = RestInitialState(*x.model, **terrain, 0.0, 0.0, 0.0);
    PlanJobOptions o;
    o.model = x.model;
    x.job = RunPlanJob(x.config, o);
    return x;
  }();
  return f;
}

// Largest difference of every curve of two plans over [0, T] (base, Euler angles,
// torso, feet, forces; values and rates), at 200 Hz and at every knot from both sides.
double MaxDifference(const Trajectory& a, const Trajectory& b, double shift = 0.0, double until = -1.0) {
  double worst = 0.0;
  const double T = until > 0 ? until : a.duration();
  std::vector<double> times;
  for (int k = 0; k <= static_cast<int>(T * 200); ++k) times.push_back(CanonicalTime(k / 200.0));
  for (double t : a.base_position().node_times())
    if (t <= T) times.push_back(t);
  for (double t : times)
    for (Side side : {Side::kAfter, Side::kBefore}) {
      TrajectorySample x, y;
      a.Sample(t, &x, side);
      b.Sample(CanonicalTime(t + shift), &y, side);
      auto d = [&](const auto& u, const auto& v) { worst = std::max(worst, (u - v).cwiseAbs().maxCoeff()); };
      d(x.r, y.r), d(x.r_d, y.r_d), d(x.theta, y.theta), d(x.theta_d, y.theta_d);
      if (x.q.size() > 0) d(x.q, y.q), d(x.q_d, y.q_d);
      for (int i = 0; i < kNumFeet; ++i) d(x.p[i], y.p[i]), d(x.f[i] / 1000.0, y.f[i] / 1000.0);
    }
  return worst;
}

// Every pinned quantity of the plan at t = 0 against the state.
void ExpectStartsAt(const Trajectory& tr, const InitialState& s) {
  testing_support::ExpectPlanStartsAt(tr, s, *First().model);
}

TEST(Replan, FirstPlanFromTheRestStateSucceedsAndStartsThere) {
  const Fixture& f = First();
  ASSERT_TRUE(f.job.problem) << f.job.message;
  EXPECT_EQ(f.job.exit_code, kExitSuccess) << f.job.message;
  ExpectStartsAt(f.job.problem->trajectory(), *f.config.initial_state);
}

TEST(Replan, WarmStartFromAnExactSolutionConvergesAtOnceToTheSamePlan) {
  const Fixture& f = First();
  ASSERT_TRUE(f.job.problem && f.job.exit_code == kExitSuccess) << f.job.message;
  auto p = PlanningProblem::Build(f.model, f.config, f.job.problem->mesh());
  ASSERT_TRUE(p.ok()) << p.status().message();
  // Accepting a feasible start (what a replan does): no iteration, the same plan.
  // Without it the solver minimizes the augmented Lagrangian again from the
  // solution (the previous solve stopped on feasibility, not at the subproblem's
  // minimum, and leg_joint_torque's multipliers are only updated on progress,
  // MultiplierUpdate): it succeeds again, in under half the cold solve's iterations
  // (36 against 136 when this was written; the old rule took 1-3).
  for (bool accept : {false, true}) {
    (*p)->WarmStartShifted(f.job.problem->trajectory(), 0.0, f.job.problem.get());
    SolverOptions so = SolverOptions::FromConfig(f.config);
    so.accept_feasible_start = accept;
    SolveResult r = Solve(p->get(), so);
    EXPECT_EQ(r.status, SolveStatus::kSuccess) << r.message;
    if (accept) {
      EXPECT_EQ(r.inner_iterations, 0);
      EXPECT_LE(MaxDifference((*p)->trajectory(), f.job.problem->trajectory()), 1e-6);
    } else {
      EXPECT_LT(2 * r.inner_iterations, f.job.solve.inner_iterations)
          << r.inner_iterations << " warm against " << f.job.solve.inner_iterations << " cold";
    }
  }
}

// SolverOptions::first_inner_iterations (solver.warm_first_inner_iterations) caps the
// Ceres iterations of the first outer iteration only; 0 leaves max_inner_iterations.
TEST(Replan, FirstInnerIterationsCapsOnlyTheFirstOuterIteration) {
  const Fixture& f = First();
  ASSERT_TRUE(f.job.problem && f.job.exit_code == kExitSuccess) << f.job.message;
  for (int cap : {0, 2}) {
    auto p = PlanningProblem::Build(f.model, f.config, f.job.problem->mesh());
    ASSERT_TRUE(p.ok()) << p.status().message();
    (*p)->WarmStartShifted(f.job.problem->trajectory(), 0.0, f.job.problem.get());
    SolverOptions so = SolverOptions::FromConfig(f.config);
    so.first_inner_iterations = cap;
    SolveResult r = Solve(p->get(), so);
    ASSERT_FALSE(r.history.empty());
    if (cap > 0) {
      EXPECT_LE(r.history[0].inner_iterations, cap);
    } else {
      EXPECT_GT(r.history[0].inner_iterations, 2) << "the uncapped first outer iteration stops early: the test shows nothing";
    }
    for (size_t k = 1; k < r.history.size(); ++k) EXPECT_LE(r.history[k].inner_iterations, so.max_inner_iterations);
  }
}

TEST(Replan, ShiftedWarmStartStartsAtTheStateAndContinuesThePreviousPlan) {
  const Fixture& f = First();
  ASSERT_TRUE(f.job.problem && f.job.exit_code == kExitSuccess) << f.job.message;
  const Trajectory& prev = f.job.problem->trajectory();
  for (double elapsed : {0.05, 0.4}) {  // in the start stance; mid-swing of LF and RH
    ProblemConfig c = f.config;
    c.initial_state = InitialStateFromTrajectory(prev, f.job.problem->schedule().initial_phase_time(), elapsed);
    EXPECT_EQ(c.initial_state->feet[0].in_contact, elapsed < 0.3);
    PlanJobOptions o;
    o.model = f.model;
    o.warm_start = PlanWarmStart{&prev, elapsed, f.job.problem.get(), "in-process"};
    PlanJobResult job = RunPlanJob(c, o);
    ASSERT_TRUE(job.problem) << job.message;
    EXPECT_EQ(job.exit_code, kExitSuccess) << "elapsed " << elapsed << ": " << job.message;
    ExpectStartsAt(job.problem->trajectory(), *c.initial_state);
    // The same contact schedule where the two overlap, and the motion close to the
    // previous plan's over the next replan period (50 ms): within 5 mm, 0.05 rad.
    for (int i = 0; i < kNumFeet; ++i)
      for (int k = 0; k <= 50; ++k) {
        const double t = CanonicalTime(k * 0.01);
        if (t + elapsed > prev.duration() - 0.35) break;  // the previous plan's final stance
        EXPECT_EQ(job.problem->schedule().ContactAt(i, t), f.job.problem->schedule().ContactAt(i, t + elapsed))
            << "elapsed " << elapsed << " foot " << i << " t " << t;
      }
    for (int k = 0; k <= 5; ++k) {
      TrajectorySample a, b;
      job.problem->trajectory().Sample(CanonicalTime(k * 0.01), &a);
      prev.Sample(CanonicalTime(k * 0.01 + elapsed), &b);
      EXPECT_LE((a.r - b.r).norm(), 5e-3) << "elapsed " << elapsed << " t " << k * 0.01;
      EXPECT_LE((a.theta - b.theta).norm(), 0.05) << "elapsed " << elapsed << " t " << k * 0.01;
    }
    // The report says where the warm start came from and how far off its guess was.
    ASSERT_TRUE(job.report.contains("warm_start"));
    EXPECT_EQ(job.report["warm_start"]["source"], "in-process");
    EXPECT_TRUE(job.report["warm_start"]["guess_worst_violation"].is_number());
  }
}

// A replan stopped before it converges returns its best iterate, which still starts at
// the given state.
TEST(Replan, NonConvergedReplanStillStartsAtTheState) {
  const Fixture& f = First();
  ASSERT_TRUE(f.job.problem) << f.job.message;
  ProblemConfig c = f.config;
  c.initial_state = InitialStateFromTrajectory(f.job.problem->trajectory(),
                                               f.job.problem->schedule().initial_phase_time(), 0.4);
  c.initial_state->velocity.y() += 0.5;  // a push
  c.max_outer_iterations = 1;
  c.max_inner_iterations = 2;
  PlanJobOptions o;
  o.model = f.model;
  PlanJobResult job = RunPlanJob(c, o);
  ASSERT_TRUE(job.problem) << job.message;
  EXPECT_NE(job.exit_code, kExitSuccess);
  EXPECT_GT(job.solve.violations.Worst(), c.tolerance);
  ExpectStartsAt(job.problem->trajectory(), *c.initial_state);
}

}  // namespace
}  // namespace vertebra
