#include "plan_statistics.h"

#include <string>

#include "vertebra/io/joints_summary.h"

namespace vertebra::internal {

nlohmann::json SampleStatsJson(const SampleStats& st, const PlanToJointsOptions& o) {
  return {
      {"ik",
       {{"unreachable_samples", st.unreachable_samples},
        {"unreachable_per_foot", PerFootJson(st.unreachable_per_foot)},
        {"unreachable_times", st.unreachable_times},
        {"limit_clamped_samples", st.clamped_samples},
        {"limit_clamped_per_foot", PerFootJson(st.clamped_per_foot)},
        {"limit_clamped_times", st.clamped_times},
        {"max_distance", st.max_distance},
        {"max_distance_t", st.max_distance_t},
        {"max_velocity_error", st.max_vel_err},
        {"max_acceleration_error", st.max_acc_err}}},
      {"singular",
       {{"sigma_min_threshold", o.singular_sigma_min},
        {"condition_threshold", o.singular_condition},
        {"samples", st.singular_samples},
        {"per_foot", PerFootJson(st.singular_per_foot)},
        {"times", st.singular_times},
        {"min_sigma", {{"foot", FootName(st.min_sigma_foot)}, {"t", st.min_sigma_t},
                       {"value", std::isfinite(st.min_sigma) ? st.min_sigma : 0.0}}},
        {"max_condition", {{"foot", FootName(st.max_cond_foot)}, {"t", st.max_cond_t},
                           {"value", std::isfinite(st.max_cond) ? nlohmann::json(st.max_cond)
                                                                : nlohmann::json(nullptr)}}}}}};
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
  s.update(JointTrajectoryChecks(model, jt));
  s.update(SampleStatsJson(st, o));
  s["joint_limits"] = JointLimitsJson(model, jt, {st.unreachable_samples, st.unr_max_foot, st.unr_max_distance, st.unr_max_t});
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


}  // namespace vertebra::internal
