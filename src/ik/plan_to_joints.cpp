#include "vertebra/ik/plan_to_joints.h"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <thread>

#include "vertebra/common/euler.h"
#include "vertebra/common/finite_json.h"
#include "vertebra/common/limits.h"
#include "vertebra/model/tree_kinematics.h"

namespace vertebra {
namespace {

constexpr double kTimeMatch = 1e-9;    // [s] a sample is at a collocation time
constexpr double kLimitSlack = 1e-9;   // position/velocity limit tolerance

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
  explicit SampleStats(int max_listed) : max_listed(max_listed) {
    singular_times.reserve(max_listed);
    unreachable_times.reserve(max_listed);
    clamped_times.reserve(max_listed);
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

nlohmann::json PerFoot(const std::array<int, kNumFeet>& a) {
  nlohmann::json j = nlohmann::json::object();
  for (int f = 0; f < kNumFeet; ++f) j[FootName(f)] = a[f];
  return j;
}

// Torques of `tau` (num_joints x N) against the URDF effort limits.
nlohmann::json TorqueCheck(const RobotModel& model, const JointTrajectory& jt, const Eigen::MatrixXd& tau,
                           bool legs_only) {
  const int nj = model.num_joints();
  const int N = jt.num_samples();
  double worst_ratio = 0.0;
  nlohmann::json worst = nullptr, per = nlohmann::json::object();
  int violations = 0;
  for (int j = 0; j < nj; ++j) {
    if (legs_only && jt.leg_joint_feet[j] < 0) continue;
    const double effort = model.joint(j).limits.effort;
    double m = 0.0, mt = 0.0;
    for (int k = 0; k < N; ++k) {
      const double v = tau(j, k);
      if (std::abs(v) > m) m = std::abs(v), mt = jt.t[k];
      const double ratio = std::isfinite(effort) && effort > 0 ? std::abs(v) / effort : 0.0;
      if (ratio > 1.0) ++violations;
      if (ratio > worst_ratio) {
        worst_ratio = ratio;
        worst = {{"joint", jt.joint_names[j]}, {"t", jt.t[k]}, {"tau", v}, {"effort", effort}, {"ratio", ratio}};
      }
    }
    per[jt.joint_names[j]] = {{"max_abs", m}, {"t", mt},
                              {"effort", std::isfinite(effort) ? nlohmann::json(effort) : nlohmann::json(nullptr)}};
  }
  return {{"worst_ratio", worst_ratio}, {"worst", worst}, {"violations", violations}, {"per_joint", per}};
}

const char* Unit(JointType type, int derivative_or_torque) {
  // 0 position, 1 velocity, 2 torque
  const bool rev = type == JointType::kRevolute;
  switch (derivative_or_torque) {
    case 0: return rev ? "rad" : "m";
    case 1: return rev ? "rad/s" : "m/s";
    default: return rev ? "N m" : "N";
  }
}

// The worst ratio to its limit over all joints and samples, per family
// (joints_schema.md, "joint_limits"). family: 0 position (q_needed against
// [lower, upper], ratio |q - mid| / half range; joints with a continuous or
// one-sided range are skipped), 1 velocity (|qd| / velocity), 2 torque
// (|tau| / effort, full-body or quasi-static).
nlohmann::json WorstRatio(const RobotModel& model, const JointTrajectory& jt, int family,
                          const Eigen::MatrixXd& values, bool legs_only) {
  const int nj = model.num_joints(), N = jt.num_samples();
  double worst = -1.0, worst_mid = 0.0, worst_limit = 0.0;
  int worst_j = -1, worst_k = -1, exceeded = 0;
  for (int j = 0; j < nj; ++j) {
    if (legs_only && jt.leg_joint_feet[j] < 0) continue;
    const JointInfo& info = model.joint(j);
    const JointLimits& l = info.limits;
    double mid = 0.0, half = 0.0;
    if (family == 0) {
      if (info.continuous || !std::isfinite(l.lower) || !std::isfinite(l.upper) || !(l.upper > l.lower)) continue;
      mid = 0.5 * (l.lower + l.upper), half = 0.5 * (l.upper - l.lower);
    } else {
      half = family == 1 ? l.velocity : l.effort;
      if (!std::isfinite(half) || !(half > 0.0)) continue;
    }
    for (int k = 0; k < N; ++k) {
      const double v = values(j, k);
      const double ratio = std::abs(v - mid) / half;
      const double excess = std::abs(v - mid) - half;
      if (ratio > 1.0 && excess > kLimitSlack) ++exceeded;
      if (ratio > worst) {
        worst = ratio, worst_j = j, worst_k = k, worst_mid = mid;
        worst_limit = family == 0 ? (v >= mid ? l.upper : l.lower) : half;
      }
    }
  }
  if (worst_j < 0) return nullptr;
  const double v = values(worst_j, worst_k);
  nlohmann::json out = {{"joint", jt.joint_names[worst_j]}, {"value", v}, {"limit", worst_limit},
                        {"ratio", worst}, {"t", jt.t[worst_k]}, {"unit", Unit(model.joint(worst_j).type, family)},
                        {"exceeded_samples", exceeded}};
  if (family == 0) out["bound"] = v >= worst_mid ? "upper" : "lower";
  return out;
}

std::string Num4(double v) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.4g", v);
  return buf;
}

// The "joint_limits" block: worst ratios, verdict and one-line message.
nlohmann::json JointLimitsBlock(const RobotModel& model, const JointTrajectory& jt, const SampleStats& reach) {
  nlohmann::json b;
  b["position"] = WorstRatio(model, jt, 0, jt.q_needed, false);
  b["velocity"] = WorstRatio(model, jt, 1, jt.qd, false);
  b["torque"] = WorstRatio(model, jt, 2, jt.tau, false);
  b["torque_quasi_static"] = WorstRatio(model, jt, 2, jt.tau_qs, true);
  b["torque_model"] = "full-body inverse dynamics (see torque.model); torque_quasi_static is -J^T f, not part of the verdict";
  b["feet_out_of_reach"] = {{"samples", reach.unreachable_samples},
                            {"worst", reach.unreachable_samples > 0
                                          ? nlohmann::json{{"foot", FootName(reach.unr_max_foot)},
                                                           {"distance", reach.unr_max_distance},
                                                           {"t", reach.unr_max_t}}
                                          : nlohmann::json(nullptr)}};
  // Exceeded families, worst ratio first.
  struct Hit {
    const char* family;
    const nlohmann::json* w;
  };
  std::vector<Hit> hits;
  for (const char* f : {"position", "velocity", "torque"}) {
    const nlohmann::json& w = b[f];
    if (w.is_object() && w["exceeded_samples"].get<int>() > 0) hits.push_back({f, &w});
  }
  std::stable_sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& c) {
    return (*a.w)["ratio"].get<double>() > (*c.w)["ratio"].get<double>();
  });
  std::string msg;
  if (!hits.empty()) {
    const nlohmann::json& w = *hits[0].w;
    const std::string fam = hits[0].family;
    const std::string unit = w["unit"].get<std::string>();
    const std::string what = fam == "torque" ? "effort" : fam == "velocity" ? "velocity limit"
                                                                              : w["bound"].get<std::string>() + " limit";
    char t[32];
    std::snprintf(t, sizeof(t), "%.3f", w["t"].get<double>());
    msg = "joint limit exceeded: " + w["joint"].get<std::string>() + " " + fam + " " + Num4(w["value"].get<double>()) +
          " " + unit + " beyond " + what + " " + Num4(w["limit"].get<double>()) + " " + unit + " at t = " + t + " s";
    for (size_t i = 1; i < hits.size(); ++i) {
      msg += i == 1 ? " (also " : ", ";
      msg += std::string(hits[i].family) + " " + (*hits[i].w)["joint"].get<std::string>() + " " +
             Num4((*hits[i].w)["ratio"].get<double>()) + "x its limit";
    }
    if (hits.size() > 1) msg += ")";
  }
  if (reach.unreachable_samples > 0) {
    char t[32];
    std::snprintf(t, sizeof(t), "%.3f", reach.unr_max_t);
    const std::string r = std::string("foot ") + FootName(reach.unr_max_foot) + " out of reach by " +
                          Num4(reach.unr_max_distance) + " m at t = " + t + " s";
    msg = msg.empty() ? "plan not executable: " + r : msg + "; " + r;
  }
  b["within"] = msg.empty();
  b["message"] = msg;
  return b;
}

// Summary of the stored trajectory (limits, velocities, torques).
nlohmann::json TrajectoryChecks(const RobotModel& model, const JointTrajectory& jt) {
  const int nj = model.num_joints();
  const int N = jt.num_samples();
  nlohmann::json out;
  // Maximum joint velocity and acceleration.
  {
    nlohmann::json per = nlohmann::json::object(), per_acc = nlohmann::json::object();
    double best = -1.0, best_t = 0.0;
    std::string best_joint;
    for (int j = 0; j < nj; ++j) {
      double m = 0.0, mt = 0.0, ma = 0.0, mat = 0.0;
      for (int k = 0; k < N; ++k) {
        const double v = std::abs(jt.qd(j, k)), a = std::abs(jt.qdd(j, k));
        if (v > m) m = v, mt = jt.t[k];
        if (a > ma) ma = a, mat = jt.t[k];
      }
      per[jt.joint_names[j]] = {{"value", m}, {"t", mt}};
      per_acc[jt.joint_names[j]] = {{"value", ma}, {"t", mat}};
      if (m > best) best = m, best_t = mt, best_joint = jt.joint_names[j];
    }
    out["max_joint_velocity"] = {
        {"overall", {{"joint", best_joint}, {"value", std::max(best, 0.0)}, {"t", best_t}}},
        {"per_joint", per}};
    out["max_joint_acceleration"] = {{"per_joint", per_acc}};
  }
  // Position and velocity limits.
  auto limit_check = [&](bool velocity) {
    int count = 0, samples = 0;
    nlohmann::json per = nlohmann::json::object();
    double worst = 0.0;
    nlohmann::json worst_j = nullptr;
    std::vector<char> sample_bad(N, 0);
    for (int j = 0; j < nj; ++j) {
      const JointLimits& l = model.joint(j).limits;
      const bool cont = model.joint(j).continuous;
      int jc = 0;
      for (int k = 0; k < N; ++k) {
        double excess = 0.0, limit = 0.0;
        const double v = velocity ? jt.qd(j, k) : jt.q_needed(j, k);
        if (velocity) {
          limit = l.velocity;
          excess = std::abs(v) - l.velocity;
        } else if (!cont) {
          if (v < l.lower) excess = l.lower - v, limit = l.lower;
          if (v > l.upper) excess = v - l.upper, limit = l.upper;
        }
        if (excess > kLimitSlack) {
          ++jc;
          sample_bad[k] = 1;
          if (excess > worst) {
            worst = excess;
            worst_j = {{"joint", jt.joint_names[j]}, {"t", jt.t[k]}, {"value", v},
                       {"limit", limit}, {"excess", excess}};
          }
        }
      }
      count += jc;
      if (jc > 0) per[jt.joint_names[j]] = jc;
    }
    for (char c : sample_bad) samples += c;
    return nlohmann::json{{"violations", count}, {"samples", samples}, {"worst", worst_j},
                          {"per_joint", per}};
  };
  out["position_limits"] = limit_check(false);
  out["velocity_limits"] = limit_check(true);
  out["torque"] = TorqueCheck(model, jt, jt.tau, /*legs_only=*/false);
  out["torque"]["model"] =
      "full-body inverse dynamics: recursive Newton-Euler over every link of the URDF tree with the plan's base "
      "motion, the converted joint motion and the planned contact forces at the feet";
  out["torque_quasi_static"] = TorqueCheck(model, jt, jt.tau_qs, /*legs_only=*/true);
  out["torque_quasi_static"]["model"] = "quasi-static legs: tau = -J^T f, J = d r_IF / d q_leg in I (legs massless, as TRBD)";
  return out;
}

nlohmann::json SampleStatsJson(const SampleStats& st, const PlanToJointsOptions& o) {
  return {
      {"ik",
       {{"unreachable_samples", st.unreachable_samples},
        {"unreachable_per_foot", PerFoot(st.unreachable_per_foot)},
        {"unreachable_times", st.unreachable_times},
        {"limit_clamped_samples", st.clamped_samples},
        {"limit_clamped_per_foot", PerFoot(st.clamped_per_foot)},
        {"limit_clamped_times", st.clamped_times},
        {"max_distance", st.max_distance},
        {"max_distance_t", st.max_distance_t},
        {"max_velocity_error", st.max_vel_err},
        {"max_acceleration_error", st.max_acc_err}}},
      {"singular",
       {{"sigma_min_threshold", o.singular_sigma_min},
        {"condition_threshold", o.singular_condition},
        {"samples", st.singular_samples},
        {"per_foot", PerFoot(st.singular_per_foot)},
        {"times", st.singular_times},
        {"min_sigma", {{"foot", FootName(st.min_sigma_foot)}, {"t", st.min_sigma_t},
                       {"value", std::isfinite(st.min_sigma) ? st.min_sigma : 0.0}}},
        {"max_condition", {{"foot", FootName(st.max_cond_foot)}, {"t", st.max_cond_t},
                           {"value", std::isfinite(st.max_cond) ? nlohmann::json(st.max_cond)
                                                                : nlohmann::json(nullptr)}}}}}};
}

JointTrajectory MakeJointTrajectory(const RobotModel& model, int N) {
  JointTrajectory jt;
  const int nj = model.num_joints();
  jt.joint_names = model.joint_names();
  jt.leg_joint_feet.assign(nj, -1);
  for (int f = 0; f < kNumFeet; ++f)
    for (int idx : model.leg(f).joints) jt.leg_joint_feet[idx] = f;
  jt.t.resize(N);
  jt.q.resize(nj, N);
  jt.qd.resize(nj, N);
  jt.qdd.resize(nj, N);
  jt.tau.resize(nj, N);
  jt.tau_qs.resize(nj, N);
  jt.q_needed.resize(nj, N);
  jt.contact.resize(N);
  return jt;
}

void Store(const JointSample& js, int k, JointTrajectory* jt) {
  jt->t[k] = js.t;
  jt->q.col(k) = js.q;
  jt->qd.col(k) = js.qd;
  jt->qdd.col(k) = js.qdd;
  jt->tau.col(k) = js.tau;
  jt->tau_qs.col(k) = js.tau_qs;
  jt->q_needed.col(k) = js.q_needed;
  jt->contact[k] = js.contact;
}

bool NearAny(double t, const std::vector<double>& times) {
  auto it = std::lower_bound(times.begin(), times.end(), t - kTimeMatch);
  return it != times.end() && std::abs(*it - t) <= kTimeMatch;
}

nlohmann::json Summary(const RobotModel& model, const PlanToJointsOptions& o,
                       const JointTrajectory& jt, const SampleStats& st,
                       const AccuracyStats* at, const AccuracyStats* between) {
  nlohmann::json s;
  s["robot"] = {{"id", model.id()}, {"model_hash", model.hash()}};
  s["num_samples"] = jt.num_samples();
  s["t_begin"] = jt.t.empty() ? 0.0 : jt.t.front();
  s["t_end"] = jt.t.empty() ? 0.0 : jt.t.back();
  s["joints"] = jt.joint_names;
  {
    std::vector<std::string> torso;
    for (int j = 0; j < model.num_torso_joints(); ++j) torso.push_back(model.joint(j).name);
    s["torso_joints"] = torso;
  }
  s.update(TrajectoryChecks(model, jt));
  s.update(SampleStatsJson(st, o));
  s["joint_limits"] = JointLimitsBlock(model, jt, st);
  s["torque"]["base_residual"] = {
      {"description",
       "wrench the full tree would still need at the base for the plan's base motion and contact forces (in B "
       "about B's origin); nonzero because the plan's model (TRBD) lumps the legs"},
      {"moment_max", st.res_moment_max}, {"moment_max_t", st.res_moment_t},
      {"force_max", st.res_force_max}, {"force_max_t", st.res_force_t}};
  if (at != nullptr) {
    s["model_accuracy"] = {
        {"description",
         "base accelerations (omegad_IB_B [rad/s^2]; d/dt v_IB_B [m/s^2]): cd = full tree with the "
         "IK joint trajectory, trbd = dynamics tree, plan = the plan's splines; norms of the "
         "differences"},
        {"collocation_dt", o.collocation_dt},
        {"at_collocation", at->Json()},
        {"between", between->Json()}};
  }
  return s;
}

}  // namespace

// ---------------------------------------------------------------- converter

JointTrajectoryConverter::JointTrajectoryConverter(RobotModelPtr model, RobotIk ik, RobotIk ik_unbounded,
                                                   const PlanToJointsOptions& options)
    : model_(std::move(model)),
      ik_(std::move(ik)),
      ik_unbounded_(std::move(ik_unbounded)),
      options_(options),
      segments_(model_->trbd_tree()),
      cd_data_(model_->full_tree()),
      trbd_data_(model_->trbd_tree()),
      id_data_(model_->full_tree()),
      torso_q_(model_->trbd_tree().num_joints()),
      torso_qd_(model_->trbd_tree().num_joints()),
      torso_qdd_(model_->trbd_tree().num_joints()) {}

Result<JointTrajectoryConverter> JointTrajectoryConverter::Create(RobotModelPtr model,
                                                                  const PlanToJointsOptions& o) {
  if (model == nullptr) return InvalidArgument("JointTrajectoryConverter: model is null");
  if (!(o.collocation_dt > 0.0) || !std::isfinite(o.collocation_dt))
    return InvalidArgument("collocation_dt: must be a finite number > 0");
  if (o.collocation_dt < limits::kMinCollocationDt || o.collocation_dt > limits::kMaxDuration)
    return InvalidArgument("collocation_dt: must be in [" + ShortestDecimal(limits::kMinCollocationDt) + ", " +
                           ShortestDecimal(limits::kMaxDuration) + "] s, got " + ShortestDecimal(o.collocation_dt));
  if (!(o.singular_sigma_min >= 0.0) || !(o.singular_condition > 0.0))
    return InvalidArgument("singular thresholds: must be >= 0 and > 0");
  if (model->trbd_tree().num_joints() != model->num_torso_joints())
    return Internal("JointTrajectoryConverter: TRBD tree joints != torso joints");
  if (model->full_tree().num_joints() != model->num_joints())
    return Internal("JointTrajectoryConverter: full tree joints != robot joints");
  Result<RobotIk> ik = RobotIk::FromModel(*model, o.ik, o.dls);
  if (!ik.ok()) return ik.status();
  // The same legs without position limits: the positions a clamped sample needs.
  std::array<RobotIkLeg, kNumFeet> free_legs;
  for (int f = 0; f < kNumFeet; ++f) {
    const LegInfo& info = model->leg(f);
    free_legs[f].chain = info.chain;
    free_legs[f].nominal = info.nominal;
    free_legs[f].joint_indices = info.joints;
    free_legs[f].segment = info.segment;
    free_legs[f].limits.assign(info.joints.size(), JointLimits{});
  }
  Result<RobotIk> ik_free = RobotIk::Create(free_legs, model->num_joints(), o.ik, o.dls);
  if (!ik_free.ok()) return ik_free.status();
  return JointTrajectoryConverter(std::move(model), std::move(*ik), std::move(*ik_free), o);
}

JointSample JointTrajectoryConverter::MakeSample() const {
  JointSample s;
  const int nj = model_->num_joints();
  s.q = model_->nominal_joint_positions();
  s.qd = Eigen::VectorXd::Zero(nj);
  s.qdd = Eigen::VectorXd::Zero(nj);
  s.tau = Eigen::VectorXd::Zero(nj);
  s.tau_qs = Eigen::VectorXd::Zero(nj);
  s.q_needed = s.q;
  return s;
}

namespace {
Status SetTorso(const RobotModel& m, const TrajectorySample& s, Eigen::VectorXd* q,
                Eigen::VectorXd* qd, Eigen::VectorXd* qdd) {
  const int nt = m.num_torso_joints();
  if (s.q.size() == nt && s.q_d.size() == nt && s.q_dd.size() == nt) {
    *q = s.q;
    *qd = s.q_d;
    *qdd = s.q_dd;
  } else if (s.q.size() == 0 && s.q_d.size() == 0 && s.q_dd.size() == 0) {
    *q = m.nominal_joint_positions().head(nt);
    qd->setZero();
    qdd->setZero();
  } else {
    return InvalidArgument("sample torso joints: expected " + std::to_string(nt) +
                           " (or 0 for a rigid plan), got " + std::to_string(s.q.size()));
  }
  return Status::Ok();
}
}  // namespace

Status JointTrajectoryConverter::Calc(const TrajectorySample& s, JointSample* out) {
  const int nj = model_->num_joints();
  if (out->q.size() != nj || out->qd.size() != nj || out->qdd.size() != nj ||
      out->tau.size() != nj || out->tau_qs.size() != nj || out->q_needed.size() != nj)
    return InvalidArgument("JointTrajectoryConverter::Calc: output not sized (use MakeSample)");
  VERTEBRA_RETURN_IF_ERROR(SetTorso(*model_, s, &torso_q_, &torso_qd_, &torso_qdd_));
  BaseState b;
  b.r = s.r, b.r_d = s.r_d, b.r_dd = s.r_dd;
  b.theta = s.theta, b.theta_d = s.theta_d, b.theta_dd = s.theta_dd;
  VERTEBRA_RETURN_IF_ERROR(segments_.Calc(b, torso_q_, torso_qd_, torso_qdd_));
  const int nt = model_->num_torso_joints();
  out->t = s.t;
  out->q.head(nt) = torso_q_;
  out->qd.head(nt) = torso_qd_;
  out->qdd.head(nt) = torso_qdd_;
  for (int f = 0; f < kNumFeet; ++f) {
    if (!s.p[f].allFinite() || !s.p_d[f].allFinite() || !s.p_dd[f].allFinite() ||
        !s.f[f].allFinite())
      return InvalidArgument(std::string("sample foot ") + FootName(f) + ": non-finite value");
  }
  VERTEBRA_RETURN_IF_ERROR(
      ik_.CalcLegJointPositions(segments_.segments(), s.p, &out->q, &out->ik, &frames_));
  VERTEBRA_RETURN_IF_ERROR(ik_.CalcLegJointRates(segments_.segments(), s.p, s.p_d, s.p_dd, out->q,
                                                 &out->qd, &out->qdd, &out->rates,
                                                 &jacobians_, &frames_));
  // Quasi-static torques tau = -J^T f with J = R_IS J_r_SF (world frame).
  for (int f = 0; f < kNumFeet; ++f) {
    const std::vector<int>& idx = ik_.joint_indices(f);
    const int n = static_cast<int>(idx.size());
    const LegJacobian& J = jacobians_[f];  // at the IK positions, from the rates pass
    const Mat3 R_IS = segments_.segments()[ik_.segment(f)].X_IS.linear();
    const Vec3 f_S = R_IS.transpose() * s.f[f];  // J_I^T f_I = J_S^T R_IS^T f_I
    for (int k = 0; k < n; ++k) out->tau_qs[idx[k]] = -J.col(k).dot(f_S);
  }
  // Positions needed: legs held at a joint limit get the unbounded IK answer.
  out->q_needed = out->q;
  bool clamped = false;
  for (int f = 0; f < kNumFeet; ++f) clamped = clamped || out->ik[f].limit_clamped;
  if (clamped) {
    VERTEBRA_RETURN_IF_ERROR(
        ik_unbounded_.CalcLegJointPositions(segments_.segments(), s.p, &out->q_needed, &ik_unbounded_results_));
    for (int f = 0; f < kNumFeet; ++f)
      if (!out->ik[f].limit_clamped)
        for (int idx : ik_.joint_indices(f)) out->q_needed[idx] = out->q[idx];
  }
  // Full-body inverse dynamics (inverse_dynamics.h) with the plan's base
  // motion, gravity folded into the base acceleration (A0 = A - R_IB^T g_I),
  // and the planned contact forces at the full tree's foot points.
  {
    const RigidBodyTree& tree = model_->full_tree();
    CalcTreePositions(tree, out->q, &id_data_.tree);
    Mat3 R_IB;
    Vec6 V_B, A0;
    CalcBaseTwistAndAcceleration(b, &R_IB, &V_B, &A0);
    A0.tail<3>() += R_IB.transpose() * Vec3(0.0, 0.0, kGravity);
    std::array<PointForce, kNumFeet> forces;
    for (int f = 0; f < kNumFeet; ++f) {
      const int body = model_->foot_body(f);
      forces[f].body = body;
      forces[f].r_BP_B = id_data_.tree.r_BS[body] + id_data_.tree.R_BS[body] * model_->foot_in_body(f);
      forces[f].f_B = R_IB.transpose() * s.f[f];
    }
    out->base_residual =
        CalcInverseDynamics(tree, &id_data_, V_B, A0, out->qd, out->qdd, forces.data(), kNumFeet, out->tau);
  }
  out->contact = s.contact;
  return Status::Ok();
}

Vec6 JointTrajectoryConverter::PlanBaseAcceleration(const TrajectorySample& s) {
  BaseState b;
  b.r = s.r, b.r_d = s.r_d, b.r_dd = s.r_dd;
  b.theta = s.theta, b.theta_d = s.theta_d, b.theta_dd = s.theta_dd;
  Vec6 A;
  CalcBaseTwistAndAcceleration(b, nullptr, nullptr, &A);
  return A;
}

void JointTrajectoryConverter::FillDynamicsInput(const TrajectorySample& s,
                                                 DynamicsInput* in) const {
  in->theta = s.theta, in->theta_d = s.theta_d, in->theta_dd = s.theta_dd;
  in->r = s.r, in->r_d = s.r_d, in->r_dd = s.r_dd;
  in->num_feet = kNumFeet;
  for (int f = 0; f < kNumFeet; ++f) {
    in->p[f] = s.p[f];
    in->f[f] = s.f[f];
  }
}

Vec6 JointTrajectoryConverter::CdBaseAcceleration(const TrajectorySample& s,
                                                  const JointSample& joints) {
  DynamicsInput in;
  FillDynamicsInput(s, &in);
  in.q = joints.q.data();
  in.q_d = joints.qd.data();
  in.q_dd = joints.qdd.data();
  Vec6 A;
  SolveBaseAcceleration(model_->full_tree(), in, &cd_data_, &A);
  return A;
}

Vec6 JointTrajectoryConverter::TrbdBaseAcceleration(const TrajectorySample& s) {
  if (!SetTorso(*model_, s, &torso_q_, &torso_qd_, &torso_qdd_).ok())
    return Vec6::Constant(std::numeric_limits<double>::quiet_NaN());
  DynamicsInput in;
  FillDynamicsInput(s, &in);
  in.q = torso_q_.data();
  in.q_d = torso_qd_.data();
  in.q_dd = torso_qdd_.data();
  Vec6 A;
  SolveBaseAcceleration(model_->trbd_tree(), in, &trbd_data_, &A);
  return A;
}

// --------------------------------------------------------------- whole plan

std::vector<double> OutputSampleTimes(double T, double rate) {
  std::vector<double> t;
  const double period = 1.0 / rate;
  for (long k = 0;; ++k) {
    const double tk = static_cast<double>(k) / rate;
    if (tk >= T - 1e-6 * period) break;
    t.push_back(tk);
  }
  t.push_back(T);
  return t;
}

std::vector<double> CollocationTimes(double T, double dt) { return UniformSampleTimes(dt, T); }

namespace {

void AccumulateAccuracy(JointTrajectoryConverter* conv, const TrajectorySample& s,
                        const JointSample& js, AccuracyStats* acc) {
  const Vec6 plan = JointTrajectoryConverter::PlanBaseAcceleration(s);
  const Vec6 cd = conv->CdBaseAcceleration(s, js);
  const Vec6 trbd = conv->TrbdBaseAcceleration(s);
  acc->cd_vs_plan.Add(s.t, cd, plan);
  acc->cd_vs_trbd.Add(s.t, cd, trbd);
  acc->trbd_vs_plan.Add(s.t, trbd, plan);
}

// Samples are converted in fixed chunks of kChunkSamples, each with its own
// statistics, merged in chunk order: the result does not depend on the number
// of threads.
constexpr int kChunkSamples = 256;

// What the conversion loop does with the model-accuracy check at a sample that
// lies on a collocation time.
enum class AtCollocation {
  kSkip,        // done separately at the exact collocation times (plan input)
  kAccumulate,  // counted as a collocation-point sample (trajectory.csv input)
};

struct ChunkResult {
  explicit ChunkResult(int max_listed) : st(max_listed) {}
  SampleStats st;
  AccuracyStats at, between;
  Status status;
};

int NumThreads(const PlanToJointsOptions& o, int num_chunks) {
  int n = o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency());
  return std::clamp(n, 1, std::max(num_chunks, 1));
}

// Converts samples 0..N-1, sample k given by sample_at(k, &s) (thread-safe),
// into jt (sized for N), with the statistics merged into st / at / between.
template <typename SampleAt>
Status ConvertSamples(const RobotModelPtr& model, const PlanToJointsOptions& options, int N,
                      const std::vector<double>& colloc, AtCollocation at_colloc,
                      const SampleAt& sample_at, JointTrajectory* jt, SampleStats* st,
                      AccuracyStats* at, AccuracyStats* between) {
  const int num_chunks = (N + kChunkSamples - 1) / kChunkSamples;
  std::vector<ChunkResult> chunks(num_chunks, ChunkResult(options.max_listed_times));
  std::atomic<int> next_chunk{0};
  auto work = [&](JointTrajectoryConverter* conv) {
    TrajectorySample s;
    JointSample js = conv->MakeSample();
    for (int c = next_chunk++; c < num_chunks; c = next_chunk++) {
      ChunkResult& r = chunks[c];
      const int end = std::min(N, (c + 1) * kChunkSamples);
      for (int k = c * kChunkSamples; k < end; ++k) {
        sample_at(k, &s);
        if (Status st_k = conv->Calc(s, &js); !st_k.ok()) {
          r.status = st_k.WithContext("t = " + std::to_string(s.t));
          break;
        }
        Store(js, k, jt);
        r.st.Add(js, options.singular_sigma_min, options.singular_condition);
        if (!options.model_accuracy) continue;
        if (!NearAny(s.t, colloc)) {
          AccumulateAccuracy(conv, s, js, &r.between);
        } else if (at_colloc == AtCollocation::kAccumulate) {
          AccumulateAccuracy(conv, s, js, &r.at);
        }
      }
    }
  };
  const int num_threads = NumThreads(options, num_chunks);
  std::vector<JointTrajectoryConverter> convs;
  convs.reserve(num_threads);
  for (int i = 0; i < num_threads; ++i) {
    Result<JointTrajectoryConverter> conv = JointTrajectoryConverter::Create(model, options);
    if (!conv.ok()) return conv.status();
    convs.push_back(std::move(*conv));
  }
  {
    std::vector<std::thread> threads;
    for (int i = 1; i < num_threads; ++i) threads.emplace_back(work, &convs[i]);
    work(&convs[0]);
    for (std::thread& t : threads) t.join();
  }
  for (const ChunkResult& r : chunks) {  // the earliest failing sample's error
    if (!r.status.ok()) return r.status;
    st->Merge(r.st);
    at->Merge(r.at);
    between->Merge(r.between);
  }
  return Status::Ok();
}

}  // namespace

namespace {

// Output rate [Hz] over `span` [s]: limits::kMaxIkRate and limits::kMaxSamples.
Status CheckRate(double rate_hz, double span) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz) || rate_hz > limits::kMaxIkRate)
    return InvalidArgument("rate: must be a finite number in (0, " + ShortestDecimal(limits::kMaxIkRate) +
                           "] Hz, got " + ShortestDecimal(rate_hz));
  const double samples = std::ceil(span * rate_hz - 1e-6) + 1.0;  // as OutputSampleTimes
  if (!(samples <= limits::kMaxSamples))
    return InvalidArgument("rate: " + ShortestDecimal(rate_hz) + " Hz over " + ShortestDecimal(span) + " s gives " +
                           ShortestDecimal(samples) + " samples, at most " + ShortestDecimal(limits::kMaxSamples) +
                           " allowed");
  return Status::Ok();
}

}  // namespace

Result<JointTrajectory> PlanToJoints(const RobotModelPtr& model, const Trajectory& trajectory,
                                     const PlanToJointsOptions& options) {
  VERTEBRA_RETURN_IF_ERROR(CheckRate(options.rate_hz, trajectory.duration()));
  Result<JointTrajectoryConverter> conv = JointTrajectoryConverter::Create(model, options);
  if (!conv.ok()) return conv.status();
  const int nt = trajectory.num_torso_joints();
  if (nt != 0 && nt != model->num_torso_joints())
    return FailedPrecondition("plan has " + std::to_string(nt) + " torso joints; robot '" +
                              model->id() + "' has " + std::to_string(model->num_torso_joints()));
  const double T = trajectory.duration();
  const std::vector<double> times = OutputSampleTimes(T, options.rate_hz);
  const std::vector<double> colloc = CollocationTimes(T, options.collocation_dt);
  const int N = static_cast<int>(times.size());
  JointTrajectory jt = MakeJointTrajectory(*model, N);
  SampleStats st(options.max_listed_times);
  AccuracyStats at, between;
  auto sample_at = [&](int k, TrajectorySample* s) {
    trajectory.Sample(times[k], s);
    s->t = times[k];
  };
  VERTEBRA_RETURN_IF_ERROR(ConvertSamples(model, options, N, colloc, AtCollocation::kSkip,
                                          sample_at, &jt, &st, &at, &between));
  if (options.model_accuracy) {
    TrajectorySample s;
    JointSample js = conv->MakeSample();
    for (double t : colloc) {
      trajectory.Sample(t, &s);
      s.t = t;
      VERTEBRA_RETURN_IF_ERROR(conv->Calc(s, &js));
      AccumulateAccuracy(&*conv, s, js, &at);
    }
  }
  jt.summary = Summary(*model, options, jt, st, options.model_accuracy ? &at : nullptr, &between);
  jt.summary["rate_hz"] = options.rate_hz;
  jt.summary["duration"] = T;
  return jt;
}

Result<JointTrajectory> SamplesToJoints(const RobotModelPtr& model,
                                        const std::vector<TrajectorySample>& samples,
                                        const PlanToJointsOptions& options) {
  Result<JointTrajectoryConverter> conv = JointTrajectoryConverter::Create(model, options);
  if (!conv.ok()) return conv.status();
  if (samples.empty()) return InvalidArgument("samples: empty");
  const double T = samples.back().t;
  const std::vector<double> colloc = CollocationTimes(T, options.collocation_dt);
  const int N = static_cast<int>(samples.size());
  JointTrajectory jt = MakeJointTrajectory(*model, N);
  SampleStats st(options.max_listed_times);
  AccuracyStats at, between;
  auto sample_at = [&](int k, TrajectorySample* s) { *s = samples[k]; };
  VERTEBRA_RETURN_IF_ERROR(ConvertSamples(model, options, N, colloc, AtCollocation::kAccumulate,
                                          sample_at, &jt, &st, &at, &between));
  jt.summary = Summary(*model, options, jt, st, options.model_accuracy ? &at : nullptr, &between);
  jt.summary["duration"] = T;
  return jt;
}

// --------------------------------------------------------------- resampling

namespace {

// Quintic Hermite interpolation on [t0, t0 + h] at s = (t - t0) / h in [0, 1]
// from value, rate and acceleration at both ends; writes x, xd, xdd at t.
template <typename V>
void QuinticHermite(const V& x0, const V& v0, const V& a0, const V& x1, const V& v1,
                    const V& a1, double h, double s, V* x, V* xd, V* xdd) {
  // x(s) = sum_k c_k s^k with c0 = x0, c1 = h v0, c2 = h^2 a0 / 2 and c3..c5
  // from the end conditions (X, W, A: what c0..c2 leave of x1, h v1, h^2 a1).
  const V c0 = x0, c1 = h * v0, c2 = 0.5 * h * h * a0;
  const V X = x1 - c0 - c1 - c2, W = h * v1 - c1 - 2.0 * c2, A = h * h * a1 - 2.0 * c2;
  const V c3 = 10.0 * X - 4.0 * W + 0.5 * A;
  const V c4 = -15.0 * X + 7.0 * W - A;
  const V c5 = 6.0 * X - 3.0 * W + 0.5 * A;
  *x = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))));
  *xd = (c1 + s * (2.0 * c2 + s * (3.0 * c3 + s * (4.0 * c4 + s * 5.0 * c5)))) / h;
  *xdd = (2.0 * c2 + s * (6.0 * c3 + s * (12.0 * c4 + s * 20.0 * c5))) / (h * h);
}

}  // namespace

Result<std::vector<TrajectorySample>> ResampleSamples(const std::vector<TrajectorySample>& in,
                                                      double rate_hz) {
  if (in.empty()) return InvalidArgument("samples: empty");
  const double t0 = in.front().t, t_end = in.back().t;
  VERTEBRA_RETURN_IF_ERROR(CheckRate(rate_hz, t_end - t0));
  const std::vector<double> offsets = OutputSampleTimes(t_end - t0, rate_hz);
  std::vector<TrajectorySample> out(offsets.size());
  size_t row = 0;  // in[row].t <= t < in[row + 1].t
  for (size_t k = 0; k < offsets.size(); ++k) {
    const double t = k + 1 == offsets.size() ? t_end : t0 + offsets[k];
    while (row + 1 < in.size() && in[row + 1].t <= t) ++row;
    TrajectorySample& o = out[k];
    const TrajectorySample& a = in[row];
    if (row + 1 == in.size() || a.t == t) {
      o = a;
      o.t = t;
      continue;
    }
    const TrajectorySample& b = in[row + 1];
    if (a.q.size() != b.q.size())
      return InvalidArgument("samples: rows " + std::to_string(row) + " and " +
                             std::to_string(row + 1) + " have different torso joint counts");
    const double h = b.t - a.t, s = (t - a.t) / h;
    o.t = t;
    QuinticHermite(a.r, a.r_d, a.r_dd, b.r, b.r_d, b.r_dd, h, s, &o.r, &o.r_d, &o.r_dd);
    QuinticHermite(a.theta, a.theta_d, a.theta_dd, b.theta, b.theta_d, b.theta_dd, h, s,
                   &o.theta, &o.theta_d, &o.theta_dd);
    Eigen::VectorXd q, qd, qdd;
    QuinticHermite<Eigen::VectorXd>(a.q, a.q_d, a.q_dd, b.q, b.q_d, b.q_dd, h, s, &q, &qd, &qdd);
    o.q = q, o.q_d = qd, o.q_dd = qdd;
    for (int f = 0; f < kNumFeet; ++f) {
      QuinticHermite(a.p[f], a.p_d[f], a.p_dd[f], b.p[f], b.p_d[f], b.p_dd[f], h, s, &o.p[f],
                     &o.p_d[f], &o.p_dd[f]);
      o.f[f] = (1.0 - s) * a.f[f] + s * b.f[f];
    }
    o.contact = a.contact;
  }
  return out;
}

// ---------------------------------------------------------------------- CSV

Result<std::vector<TrajectorySample>> SamplesFromCsv(const CsvTable& table,
                                                     const RobotModel& model) {
  auto col = [&](const std::string& name, int* idx) -> Status {
    *idx = table.FindColumn(name);
    if (*idx < 0) return InvalidArgument(table.source + ": missing column '" + name + "'");
    return Status::Ok();
  };
  auto col3 = [&](const char* a, const char* b, const char* c, std::array<int, 3>* idx) {
    VERTEBRA_RETURN_IF_ERROR(col(a, &(*idx)[0]));
    VERTEBRA_RETURN_IF_ERROR(col(b, &(*idx)[1]));
    return col(c, &(*idx)[2]);
  };
  int it;
  VERTEBRA_RETURN_IF_ERROR(col("t", &it));
  std::array<int, 3> r, rd, rdd, th, thd, thdd;
  VERTEBRA_RETURN_IF_ERROR(col3("x", "y", "z", &r));
  VERTEBRA_RETURN_IF_ERROR(col3("dx", "dy", "dz", &rd));
  VERTEBRA_RETURN_IF_ERROR(col3("ddx", "ddy", "ddz", &rdd));
  VERTEBRA_RETURN_IF_ERROR(col3("roll", "pitch", "yaw", &th));
  VERTEBRA_RETURN_IF_ERROR(col3("droll", "dpitch", "dyaw", &thd));
  VERTEBRA_RETURN_IF_ERROR(col3("ddroll", "ddpitch", "ddyaw", &thdd));
  const int nt = model.num_torso_joints();
  std::vector<std::array<int, 3>> torso(nt);
  int present = 0;
  for (int j = 0; j < nt; ++j) {
    const std::string& n = model.joint(j).name;
    torso[j] = {table.FindColumn(n), table.FindColumn("d_" + n), table.FindColumn("dd_" + n)};
    present += (torso[j][0] >= 0) + (torso[j][1] >= 0) + (torso[j][2] >= 0);
  }
  if (present != 0 && present != 3 * nt) {
    for (int j = 0; j < nt; ++j) {
      const std::string& n = model.joint(j).name;
      const std::string names[3] = {n, "d_" + n, "dd_" + n};
      for (int c = 0; c < 3; ++c)
        if (torso[j][c] < 0)
          return InvalidArgument(table.source + ": missing column '" + names[c] +
                                 "' (torso joint columns must be all present or all absent)");
    }
  }
  const bool has_torso = present > 0;
  std::array<std::array<int, 3>, kNumFeet> p, pd, pdd, fc;
  std::array<int, kNumFeet> contact;
  for (int f = 0; f < kNumFeet; ++f) {
    const std::string F = FootName(f);
    auto c3 = [&](const std::string& suffix, std::array<int, 3>* idx) {
      return col3((F + "_" + suffix + "x").c_str(), (F + "_" + suffix + "y").c_str(),
                  (F + "_" + suffix + "z").c_str(), idx);
    };
    VERTEBRA_RETURN_IF_ERROR(c3("", &p[f]));
    VERTEBRA_RETURN_IF_ERROR(c3("d", &pd[f]));
    VERTEBRA_RETURN_IF_ERROR(c3("dd", &pdd[f]));
    VERTEBRA_RETURN_IF_ERROR(c3("f", &fc[f]));
    VERTEBRA_RETURN_IF_ERROR(col(F + "_contact", &contact[f]));
  }
  std::vector<TrajectorySample> out(table.num_rows());
  double t_prev = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < table.num_rows(); ++k) {
    const std::vector<double>& row = table.rows[k];
    TrajectorySample& s = out[k];
    auto v3 = [&](const std::array<int, 3>& i) { return Vec3(row[i[0]], row[i[1]], row[i[2]]); };
    s.t = row[it];
    if (!(s.t > t_prev)) {
      return InvalidArgument(table.source + ":" + std::to_string(k + 2) +
                             ": column 't': times must increase");
    }
    t_prev = s.t;
    s.r = v3(r), s.r_d = v3(rd), s.r_dd = v3(rdd);
    s.theta = v3(th), s.theta_d = v3(thd), s.theta_dd = v3(thdd);
    const int n = has_torso ? nt : 0;
    s.q.resize(n), s.q_d.resize(n), s.q_dd.resize(n);
    for (int j = 0; j < n; ++j) {
      s.q[j] = row[torso[j][0]];
      s.q_d[j] = row[torso[j][1]];
      s.q_dd[j] = row[torso[j][2]];
    }
    for (int f = 0; f < kNumFeet; ++f) {
      s.p[f] = v3(p[f]), s.p_d[f] = v3(pd[f]), s.p_dd[f] = v3(pdd[f]), s.f[f] = v3(fc[f]);
      const double c = row[contact[f]];
      if (c != 0.0 && c != 1.0)
        return InvalidArgument(table.source + ":" + std::to_string(k + 2) + ": column '" + FootName(f) +
                               "_contact': expected 0 or 1, got " + ShortestDecimal(c));
      s.contact[f] = c == 1.0;
    }
  }
  if (out.empty()) return InvalidArgument(table.source + ": no rows");
  return out;
}

namespace {

// The first non-finite number of `jt`, named by column and time; Ok if none.
Status CheckJointsFinite(const std::string& path, const JointTrajectory& jt) {
  const int nj = static_cast<int>(jt.joint_names.size());
  for (int k = 0; k < jt.num_samples(); ++k) {
    if (!std::isfinite(jt.t[k]))
      return InvalidArgument(path + ": refusing to write row " + std::to_string(k) + ": t = " + ShortestDecimal(jt.t[k]));
    for (const auto& [prefix, m] : {std::pair<const char*, const Eigen::MatrixXd*>{"", &jt.q},
                                    {"d_", &jt.qd}, {"dd_", &jt.qdd}, {"tau_", &jt.tau}}) {
      for (int j = 0; j < nj && j < m->rows(); ++j) {
        if (!std::isfinite((*m)(j, k)))
          return InvalidArgument(path + ": refusing to write column '" + prefix + jt.joint_names[j] + "' at t = " +
                                 ShortestDecimal(jt.t[k]) + " s: " + ShortestDecimal((*m)(j, k)) +
                                 " is not a finite number");
      }
    }
  }
  return Status::Ok();
}

}  // namespace

JointLimitVerdict JointLimitVerdictOf(const nlohmann::json& summary) {
  JointLimitVerdict v;
  if (!summary.is_object() || !summary.contains("joint_limits") || !summary["joint_limits"].is_object()) {
    v.within = false;
    v.message = "summary has no joint_limits block";
    return v;
  }
  const nlohmann::json& b = summary["joint_limits"];
  v.within = b.value("within", false);
  v.message = b.value("message", std::string());
  return v;
}

Status WriteJointsCsv(const std::string& path, const JointTrajectory& jt) {
  VERTEBRA_RETURN_IF_ERROR(CheckJointsFinite(path, jt));
  std::ofstream os(path, std::ios::binary | std::ios::trunc);
  if (!os) return NotFound(path + ": cannot open for writing");
  const int nj = static_cast<int>(jt.joint_names.size());
  std::string line = "t";
  for (int j = 0; j < nj; ++j) line += "," + jt.joint_names[j];
  for (int j = 0; j < nj; ++j) line += ",d_" + jt.joint_names[j];
  for (int j = 0; j < nj; ++j) line += ",dd_" + jt.joint_names[j];
  for (int j = 0; j < nj; ++j) line += ",tau_" + jt.joint_names[j];
  for (int f = 0; f < kNumFeet; ++f) line += std::string(",") + FootName(f) + "_contact";
  os << line << "\n";
  char buf[64];
  std::string row;
  auto put = [&](double v) {
    const auto res = std::to_chars(buf, buf + sizeof(buf), v);
    row.append(buf, res.ptr);
  };
  for (int k = 0; k < jt.num_samples(); ++k) {
    row.clear();
    put(jt.t[k]);
    for (const Eigen::MatrixXd* m : {&jt.q, &jt.qd, &jt.qdd})
      for (int j = 0; j < nj; ++j) row.push_back(','), put((*m)(j, k));
    for (int j = 0; j < nj; ++j) row.push_back(','), put(jt.tau(j, k));
    for (int f = 0; f < kNumFeet; ++f) row += jt.contact[k][f] ? ",1" : ",0";
    row.push_back('\n');
    os << row;
  }
  os.close();
  if (!os) return Internal(path + ": write failed");
  return Status::Ok();
}

}  // namespace vertebra
