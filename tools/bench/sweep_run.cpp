// SweepProblem and FillFromReport; see sweep_run.h.
#include "bench/sweep_run.h"

#include "vertebra/problem/constraint.h"

namespace vertebra::bench {

ProblemConfig SweepProblem(const std::string& robot, const std::string& gait, double distance, double duration,
                           bool rigid, double max_time, int threads) {
  ProblemConfig c;
  c.robot = robot;
  c.gait = gait;
  c.distance = distance;
  c.duration = duration;
  c.rigid = rigid;
  c.terrain = "flat";
  c.max_time = max_time;
  c.threads = threads;
  return c;
}

void SetJointLimitFamilies(bool on, ProblemConfig* c) {
  c->joint_limits.leg_position = c->joint_limits.leg_velocity = on;
  c->joint_limits.leg_torque = c->joint_limits.torso_torque = on;
}

void FillFromReport(const nlohmann::json& report, SweepRun* run) {
  if (!report.is_object()) return;
  if (report.contains("status") && report["status"].is_string()) run->status = report["status"].get<std::string>();
  if (report.contains("iterations") && report["iterations"].is_object()) {
    run->outer = report["iterations"].value("outer", 0);
    run->inner = report["iterations"].value("inner", 0);
  }
  run->solve_time_s = report.value("solve_time_s", run->solve_time_s);
  if (report.contains("sizes") && report["sizes"].is_object()) {
    run->variables = report["sizes"].value("variables", 0);
    run->residuals = report["sizes"].value("residuals", 0);
  }
  if (!report.contains("violations") || !report["violations"].is_object()) return;
  const nlohmann::json& v = report["violations"];
  // A family is present in report.json exactly when it has constraint points
  // (SolveResult::violations.count > 0), so this is sweep.cpp's in-process choice.
  for (int f = 0; f < kNumConstraintFamilies; ++f) {
    const char* name = FamilyName(static_cast<ConstraintFamily>(f));
    if (!v.contains(name) || !v[name].is_object() || !v[name].contains("max") || !v[name]["max"].is_number())
      continue;
    const double m = v[name]["max"].get<double>();
    if (run->worst_family.empty() || m > run->max_violation) {
      run->max_violation = m;
      run->worst_family = name;
    }
  }
}

}  // namespace vertebra::bench
