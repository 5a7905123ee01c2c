// Internal to the IK layer: statistics gathered sample by sample while a plan
// is converted to joint space (IK reach and clamping, singularity, base
// residual of the inverse dynamics, model accuracy), mergeable chunk by chunk
// so that the result does not depend on the thread count, and the summary
// JSON built from them (joints_schema.md).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <nlohmann/json.hpp>

#include "vertebra/ik/plan_to_joints.h"

namespace vertebra::internal {

// Accumulates |a - b| of base accelerations: angular rows 0-2, linear 3-5.
struct ErrorStats {
  int count = 0;
  double ang_max = 0.0, ang_sq = 0.0, ang_t = 0.0;
  double lin_max = 0.0, lin_sq = 0.0, lin_t = 0.0;
  void Add(double t, const Vec6& a, const Vec6& b) {
    const double ea = (a.head<3>() - b.head<3>()).norm();
    const double el = (a.tail<3>() - b.tail<3>()).norm();
    ++count;
    ang_sq += ea * ea;
    lin_sq += el * el;
    if (ea > ang_max || count == 1) ang_max = ea, ang_t = t;
    if (el > lin_max || count == 1) lin_max = el, lin_t = t;
  }
  // Appends the statistics of later samples (maxima keep the earliest time on ties).
  void Merge(const ErrorStats& o) {
    if (o.count == 0) return;
    if (count == 0 || o.ang_max > ang_max) ang_max = o.ang_max, ang_t = o.ang_t;
    if (count == 0 || o.lin_max > lin_max) lin_max = o.lin_max, lin_t = o.lin_t;
    ang_sq += o.ang_sq;
    lin_sq += o.lin_sq;
    count += o.count;
  }
  nlohmann::json Json() const {
    const double n = std::max(count, 1);
    return {{"count", count},
            {"linear_max", lin_max},
            {"linear_rms", std::sqrt(lin_sq / n)},
            {"linear_max_t", lin_t},
            {"angular_max", ang_max},
            {"angular_rms", std::sqrt(ang_sq / n)},
            {"angular_max_t", ang_t}};
  }
};

struct AccuracyStats {
  ErrorStats cd_vs_plan, cd_vs_trbd, trbd_vs_plan;
  void Merge(const AccuracyStats& o) {
    cd_vs_plan.Merge(o.cd_vs_plan);
    cd_vs_trbd.Merge(o.cd_vs_trbd);
    trbd_vs_plan.Merge(o.trbd_vs_plan);
  }
  nlohmann::json Json() const {
    return {{"count", cd_vs_plan.count},
            {"cd_vs_plan", cd_vs_plan.Json()},
            {"cd_vs_trbd", cd_vs_trbd.Json()},
            {"trbd_vs_plan", trbd_vs_plan.Json()}};
  }
};

// Per-sample IK and singularity bookkeeping (times are capped and reserved:
// no allocation per sample).
struct SampleStats {
  explicit SampleStats(int max_listed_times) : max_listed(max_listed_times) {
    singular_times.reserve(max_listed_times);
    unreachable_times.reserve(max_listed_times);
    clamped_times.reserve(max_listed_times);
  }
  int max_listed;
  int singular_samples = 0, unreachable_samples = 0, clamped_samples = 0;
  std::array<int, kNumFeet> singular_per_foot{}, unreachable_per_foot{}, clamped_per_foot{};
  std::vector<double> singular_times, unreachable_times, clamped_times;
  double min_sigma = std::numeric_limits<double>::infinity(), min_sigma_t = 0.0;
  int min_sigma_foot = 0;
  double max_cond = 0.0, max_cond_t = 0.0;
  int max_cond_foot = 0;
  double max_distance = 0.0, max_distance_t = 0.0;
  double max_vel_err = 0.0, max_acc_err = 0.0;
  // The farthest unreachable target [m] (IK distance), its foot and time.
  double unr_max_distance = -1.0, unr_max_t = 0.0;  // -1: none yet
  int unr_max_foot = 0;
  // Largest base residual of the full-body inverse dynamics: |moment| [N m], |force| [N].
  double res_moment_max = 0.0, res_moment_t = 0.0, res_force_max = 0.0, res_force_t = 0.0;

  void Add(const JointSample& js, double sigma_eps, double cond_max) {
    bool sing = false, unr = false, clamp = false;
    for (int f = 0; f < kNumFeet; ++f) {
      const DlsReport& d = js.rates[f].dls;
      if (d.sigma_min < sigma_eps || d.condition_number > cond_max) {
        sing = true;
        ++singular_per_foot[f];
      }
      if (d.sigma_min < min_sigma) min_sigma = d.sigma_min, min_sigma_t = js.t, min_sigma_foot = f;
      if (d.condition_number > max_cond) max_cond = d.condition_number, max_cond_t = js.t, max_cond_foot = f;
      if (js.ik[f].unreachable) {
        unr = true, ++unreachable_per_foot[f];
        if (js.ik[f].distance > unr_max_distance)
          unr_max_distance = js.ik[f].distance, unr_max_t = js.t, unr_max_foot = f;
      }
      if (js.ik[f].limit_clamped) clamp = true, ++clamped_per_foot[f];
      if (js.ik[f].distance > max_distance) max_distance = js.ik[f].distance, max_distance_t = js.t;
      max_vel_err = std::max(max_vel_err, js.rates[f].velocity_error);
      max_acc_err = std::max(max_acc_err, js.rates[f].acceleration_error);
    }
    const double rm = js.base_residual.head<3>().norm(), rf = js.base_residual.tail<3>().norm();
    if (rm > res_moment_max) res_moment_max = rm, res_moment_t = js.t;
    if (rf > res_force_max) res_force_max = rf, res_force_t = js.t;
    auto note = [&](bool flag, int* count, std::vector<double>* times) {
      if (!flag) return;
      ++*count;
      if (static_cast<int>(times->size()) < max_listed) times->push_back(js.t);
    };
    note(sing, &singular_samples, &singular_times);
    note(unr, &unreachable_samples, &unreachable_times);
    note(clamp, &clamped_samples, &clamped_times);
  }

  // Appends the statistics of later samples (extrema keep the earliest on ties).
  void Merge(const SampleStats& o) {
    auto merge_list = [&](int* count, std::vector<double>* times, int o_count,
                          const std::vector<double>& o_times) {
      *count += o_count;
      for (double t : o_times)
        if (static_cast<int>(times->size()) < max_listed) times->push_back(t);
    };
    merge_list(&singular_samples, &singular_times, o.singular_samples, o.singular_times);
    merge_list(&unreachable_samples, &unreachable_times, o.unreachable_samples, o.unreachable_times);
    merge_list(&clamped_samples, &clamped_times, o.clamped_samples, o.clamped_times);
    for (int f = 0; f < kNumFeet; ++f) {
      singular_per_foot[f] += o.singular_per_foot[f];
      unreachable_per_foot[f] += o.unreachable_per_foot[f];
      clamped_per_foot[f] += o.clamped_per_foot[f];
    }
    if (o.min_sigma < min_sigma)
      min_sigma = o.min_sigma, min_sigma_t = o.min_sigma_t, min_sigma_foot = o.min_sigma_foot;
    if (o.max_cond > max_cond)
      max_cond = o.max_cond, max_cond_t = o.max_cond_t, max_cond_foot = o.max_cond_foot;
    if (o.max_distance > max_distance) max_distance = o.max_distance, max_distance_t = o.max_distance_t;
    if (o.res_moment_max > res_moment_max) res_moment_max = o.res_moment_max, res_moment_t = o.res_moment_t;
    if (o.res_force_max > res_force_max) res_force_max = o.res_force_max, res_force_t = o.res_force_t;
    if (o.unr_max_distance > unr_max_distance)
      unr_max_distance = o.unr_max_distance, unr_max_t = o.unr_max_t, unr_max_foot = o.unr_max_foot;
    max_vel_err = std::max(max_vel_err, o.max_vel_err);
    max_acc_err = std::max(max_acc_err, o.max_acc_err);
  }
};

// The "ik" and "singular" blocks.
nlohmann::json SampleStatsJson(const SampleStats& st, const PlanToJointsOptions& o);

// The whole summary of a converted plan; `at` (collocation points) and
// `between` (other samples) are the model-accuracy statistics, `at` null when
// options.model_accuracy is off.
nlohmann::json Summary(const RobotModel& model, const PlanToJointsOptions& o, const JointTrajectory& jt,
                       const SampleStats& st, const AccuracyStats* at, const AccuracyStats* between);

}  // namespace vertebra::internal
