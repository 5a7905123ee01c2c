#include "mpc/mpc_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>

namespace vertebra::mpc {

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = p * (v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

ReplanOutcome LocalReplanner::Replan(const ProblemConfig& config, bool warm, double elapsed) {
  PlanJobOptions opts;
  opts.model = model_;
  if (warm && good_.problem)
    opts.warm_start = PlanWarmStart{&good_.problem->trajectory(), elapsed, good_.problem.get(), "in-process", carry_multipliers_};
  last_ = RunPlanJob(config, opts);
  ReplanOutcome o;
  o.warm = opts.warm_start.has_value();
  if (last_.problem) {
    o.has_plan = true;
    o.success = last_.solve.status == SolveStatus::kSuccess;
    o.dense_success = last_.dense.passed();
    o.inner = last_.solve.inner_iterations;
    o.outer = last_.solve.outer_iterations;
    o.refinements = static_cast<int>(last_.refinements.size());
    o.status = SolveStatusName(last_.solve.status);
    if (o.warm) o.guess_violation = last_.warm_start_violations.Worst();
  } else {
    o.status = "rejected: " + last_.message;
  }
  o.message = last_.message;
  return o;
}

LoopResult RunLoop(const LoopOptions& opt, const InitialState& start, Replanner* replanner) {
  LoopResult out;
  const double period = opt.period, horizon = opt.horizon;
  std::ostream* exec = opt.executed;
  if (exec) {
    *exec << std::setprecision(10);
    *exec << "t,x,y,z,roll,pitch,yaw,vx,vy,vz";
    for (int i = 0; i < kNumFeet; ++i)
      *exec << "," << FootName(i) << "_x," << FootName(i) << "_y," << FootName(i) << "_z," << FootName(i)
            << "_contact";
    *exec << ",replan\n";
  }
  InitialState state = start;
  // The plan in force (replanner->plan_in_force()): the last replan that succeeded at
  // its constraint points (a failed replan is reported, and the robot goes on along
  // this one), and its start time.
  double good_start = 0.0;
  bool pushed = false, stopping = false;
  const Vec2 goal = opt.goal;
  const int steps = static_cast<int>(std::ceil(opt.max_sim_time / period - 1e-9));
  for (int k = 0; k < steps; ++k) {
    const double t = CanonicalTime(k * period);
    bool pushed_now = false;
    if (!pushed && opt.push && t >= opt.push_time - 1e-9) {
      state.velocity += opt.push_velocity;
      pushed = pushed_now = true;
      out.push_replan = k;
    }
    ProblemConfig cfg = opt.base;
    const Vec2 here = state.position.head<2>();
    // Distance planned over the horizon: the mean of the current and the commanded speed.
    const double v_now = state.velocity.head<2>().norm();
    Vec2 target;
    if (opt.velocity_mode) {
      target = here + Vec2(0.5 * (state.velocity.x() + opt.velocity) * horizon, 0.0);
      cfg.final_at_rest = false;
    } else {
      const Vec2 to_goal = goal - here;
      // A uniform stop from the current speed within the horizon less the final
      // stance covers half the speed times that time; once stopping, keep stopping.
      const double reach = 0.5 * std::max(v_now, 0.2) * std::max(period, horizon - 0.3) + 0.02;
      stopping = stopping || to_goal.norm() <= reach;
      if (stopping) {
        target = goal;
        cfg.final_at_rest = true;
      } else {
        target = here + to_goal.normalized() * 0.5 * (std::min(v_now, 1.5 * opt.speed) + opt.speed) * horizon;
        cfg.final_at_rest = false;
      }
    }
    cfg.goal_xy = Eigen::Vector2d(target.x(), target.y());
    cfg.initial_state = state;
    const double elapsed = CanonicalTime(t - good_start);
    const bool warm = !opt.cold && replanner->has_plan_in_force();
    const auto wall0 = std::chrono::steady_clock::now();
    ReplanOutcome o = replanner->Replan(cfg, warm, elapsed);
    const double wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall0).count();
    ReplanRecord rec;
    rec.index = k;
    rec.t = t;
    rec.wall_ms = wall_ms;
    rec.elapsed = warm ? elapsed : 0.0;
    rec.goal_x = target.x();
    rec.goal_y = target.y();
    rec.final_at_rest = cfg.final_at_rest;
    rec.config = cfg;
    rec.outcome = o;
    out.records.push_back(rec);
    // Right after a push no earlier plan starts at the robot's state: the replan's best
    // iterate (which does) is executed even if it did not converge.
    if (o.has_plan && (o.success || pushed_now)) {
      replanner->Accept();
      good_start = t;
    } else if (!replanner->has_plan_in_force()) {
      out.stop_reason = "replan " + std::to_string(k) + " at t = " + std::to_string(t) +
                        " s failed with nothing to fall back on: " + (o.has_plan ? o.message : o.status);
      if (opt.log) *opt.log << "vertebra-mpc: " << out.stop_reason << "\n";
      break;
    }
    // Execute one period of the plan in force.
    const double from = CanonicalTime(t - good_start), to = CanonicalTime(from + period);
    const Trajectory& tr = replanner->plan_in_force();
    if (to > tr.duration() + 1e-9) {
      out.stop_reason = "the last successful plan (from t = " + std::to_string(good_start) + " s) ran out";
      if (opt.log) *opt.log << "vertebra-mpc: " << out.stop_reason << "\n";
      break;
    }
    if (exec) {
      const int rows = std::max(1, static_cast<int>(std::llround(period * opt.rate)));
      for (int r = 0; r < rows; ++r) {
        const double tl = CanonicalTime(from + period * r / rows);
        TrajectorySample smp;
        tr.Sample(tl, &smp);
        *exec << t + (tl - from) << "," << smp.r.x() << "," << smp.r.y() << "," << smp.r.z() << "," << smp.theta.x()
              << "," << smp.theta.y() << "," << smp.theta.z() << "," << smp.r_d.x() << "," << smp.r_d.y() << ","
              << smp.r_d.z();
        for (int i = 0; i < kNumFeet; ++i)
          *exec << "," << smp.p[i].x() << "," << smp.p[i].y() << "," << smp.p[i].z() << ","
                << (smp.contact[i] ? 1 : 0);
        *exec << "," << k << "\n";
      }
    }
    state = InitialStateFromTrajectory(tr, replanner->plan_in_force_phase_time(), to);
    if (opt.log) {
      *opt.log << "vertebra-mpc: t " << std::fixed << std::setprecision(2) << t << " s  x " << std::setprecision(3)
               << state.position.x() << " y " << state.position.y() << "  " << o.status.substr(0, 60)
               << (o.dense_success ? " dense" : " not-dense") << "  " << std::setprecision(1) << wall_ms
               << " ms  inner " << o.inner << std::defaultfloat;
      if (!o.warm_note.empty()) *opt.log << "  [" << o.warm_note.substr(0, 80) << "]";
      *opt.log << "\n";
    }
    if (!opt.velocity_mode && (state.position.head<2>() - goal).norm() <= opt.goal_tolerance &&
        state.velocity.norm() <= 0.1) {
      out.reached = true;
      out.reached_time = CanonicalTime((k + 1) * period);
      break;
    }
  }
  out.final_state = state;
  return out;
}

}  // namespace vertebra::mpc
