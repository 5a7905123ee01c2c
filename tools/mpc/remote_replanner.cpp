#include "mpc/remote_replanner.h"

#include <cmath>

namespace vertebra::mpc {

ReplanOutcome RemoteReplanner::Replan(const ProblemConfig& config, bool warm, double elapsed) {
  ReplanOutcome o;
  last_ = LoadedPlan{};
  service::PlanCallOptions call;
  call.target = target_;
  call.deadline_s = deadline_s_;
  call.max_resends = 0;  // the cached plan lives on this server only
  call.omit_csv = true;   // the loop reads plan_json and report_json only
  call.request_id = client_->NewRequestId();
  if (warm && has_plan_in_force()) {
    call.warm_start_id = good_id_;
    call.warm_start_elapsed = elapsed;
  }
  Result<service::PlanReply> reply = client_->Plan(config, call).get();
  if (!reply.ok()) {
    o.status = "no reply: " + reply.status().message();
    o.message = o.status;
    return o;
  }
  o.warm_note = reply->warm_start;
  o.warm = reply->warm_start.rfind("warm start", 0) == 0;
  o.solve_ms = 1e3 * reply->solve_time_s;
  o.message = reply->message;
  if (!reply->has_plan) {
    o.status = std::string(service::PlanCodeName(reply->code)) + ": " + reply->message;
    return o;
  }
  try {
    const nlohmann::json report = nlohmann::json::parse(reply->report_json);
    o.status = report.value("status", "unknown");
    o.success = report.value("success", false);
    o.dense_success = report.contains("dense") && report["dense"].value("passed", false);
    o.inner = report["iterations"].value("inner", 0);
    o.outer = report["iterations"].value("outer", 0);
    if (report.contains("refinement")) o.refinements = report["refinement"].value("rounds", 0);
    if (report.contains("warm_start") && report["warm_start"].contains("guess_worst_violation") &&
        report["warm_start"]["guess_worst_violation"].is_number())
      o.guess_violation = report["warm_start"]["guess_worst_violation"].get<double>();
    last_phase_ = {};
    if (config.initial_state)
      for (int i = 0; i < kNumFeet; ++i) last_phase_[i] = config.initial_state->feet[i].phase_time;
    if (report.contains("initial_state"))
      for (int i = 0; i < kNumFeet; ++i)
        last_phase_[i] = report["initial_state"]["phase_time_used_s"][FootName(i)].get<double>();
    Result<LoadedPlan> plan = PlanFromJson(nlohmann::json::parse(reply->plan_json), model_.get());
    if (!plan.ok()) {
      o.status = "bad reply: " + plan.status().message();
      return o;
    }
    last_ = std::move(plan).value();
  } catch (const std::exception& e) {
    o.status = std::string("bad reply: ") + e.what();
    return o;
  }
  last_id_ = reply->request_id;
  o.has_plan = true;
  return o;
}

}  // namespace vertebra::mpc
