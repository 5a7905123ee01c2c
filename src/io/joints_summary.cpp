#include "vertebra/io/joints_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace vertebra {
namespace {

constexpr double kLimitSlack = 1e-9;   // position/velocity limit tolerance

}  // namespace

nlohmann::json PerFootJson(const std::array<int, kNumFeet>& a) {
  nlohmann::json j = nlohmann::json::object();
  for (int f = 0; f < kNumFeet; ++f) j[FootName(f)] = a[f];
  return j;
}

namespace {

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

}  // namespace

nlohmann::json JointLimitsJson(const RobotModel& model, const JointTrajectory& jt, const FootReach& reach) {
  nlohmann::json b;
  b["position"] = WorstRatio(model, jt, 0, jt.q_needed, false);
  b["velocity"] = WorstRatio(model, jt, 1, jt.qd, false);
  b["torque"] = WorstRatio(model, jt, 2, jt.tau, false);
  b["torque_quasi_static"] = WorstRatio(model, jt, 2, jt.tau_qs, true);
  b["torque_model"] = "full-body inverse dynamics (see torque.model); torque_quasi_static is -J^T f, not part of the verdict";
  b["feet_out_of_reach"] = {{"samples", reach.unreachable_samples},
                            {"worst", reach.unreachable_samples > 0
                                          ? nlohmann::json{{"foot", FootName(reach.worst_foot)},
                                                           {"distance", reach.worst_distance},
                                                           {"t", reach.worst_t}}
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
    std::snprintf(t, sizeof(t), "%.3f", reach.worst_t);
    const std::string r = std::string("foot ") + FootName(reach.worst_foot) + " out of reach by " +
                          Num4(reach.worst_distance) + " m at t = " + t + " s";
    msg = msg.empty() ? "plan not executable: " + r : msg + "; " + r;
  }
  b["within"] = msg.empty();
  b["message"] = msg;
  return b;
}

nlohmann::json JointTrajectoryChecks(const RobotModel& model, const JointTrajectory& jt) {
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


}  // namespace vertebra
