#include "vertebra/io/report_json.h"

namespace vertebra {
namespace {

nlohmann::json ViolationsJson(const FamilyViolations& v) {
  nlohmann::json j = nlohmann::json::object();
  for (int f = 0; f < kNumConstraintFamilies; ++f) {
    if (v.count[f] == 0) continue;
    const auto fam = static_cast<ConstraintFamily>(f);
    j[FamilyName(fam)] = {{"max", v.max[f]}, {"unit", FamilyUnit(fam)}, {"points", v.count[f]},
                          {"worst_time_s", v.worst_time[f]}};
  }
  return j;
}

}  // namespace

nlohmann::json RejectedReportJson(bool infeasible, const std::string& message) {
  return {{"schema_version", 1}, {"status", infeasible ? "rejected_infeasible" : "bad_input"}, {"message", message}};
}

nlohmann::json ReportJson(const ProblemConfig& config, const RobotModel& model, const PlanningProblem& problem,
                          const SolveResult& r, const DenseCheck& d, const std::vector<RefinementRound>& refinements,
                          double build_s, double dense_check_s) {
  nlohmann::json rep;
  rep["schema_version"] = 1;
  rep["status"] = SolveStatusName(r.status);
  rep["success"] = r.status == SolveStatus::kSuccess;
  rep["best_iterate"] = r.status != SolveStatus::kSuccess;
  rep["message"] = r.message;
  rep["robot"] = model.id();
  rep["model_hash"] = model.hash();
  rep["tolerance"] = config.tolerance;
  rep["iterations"] = {{"outer", r.outer_iterations}, {"inner", r.inner_iterations}, {"restarts", r.restarts}};
  rep["solve_time_s"] = r.solve_time_s;
  // Where the time went [s]; solve_time_s is the sum of the first five.
  rep["timing"] = {{"evaluation_s", r.timing.evaluation_s},
                   {"linear_solver_s", r.timing.linear_solver_s},
                   {"preprocess_s", r.timing.preprocess_s},
                   {"violation_check_s", r.timing.violation_check_s},
                   {"other_s", r.timing.other_s},
                   {"build_s", build_s},
                   {"dense_check_s", dense_check_s},
                   {"threads", r.threads}};
  rep["sizes"] = {{"variables", r.num_parameters}, {"residuals", r.num_residuals},
                  {"residual_blocks", r.num_residual_blocks}};
  rep["violations"] = ViolationsJson(r.violations);
  rep["gait"] = {{"name", config.gait}, {"cycles", problem.schedule().num_cycles()},
                 {"cycle_duration_s", problem.schedule().cycle_duration()},
                 {"cycle_scale", problem.cycle_scale()}};
    nlohmann::json dense = {{"rate_hz", d.rate_hz},
                          {"samples", static_cast<int>(d.samples.size())},
                          {"passed", d.passed()},
                          {"worst", DenseFamilyName(d.worst())}};
  for (int f = 0; f < kNumDenseFamilies; ++f) {
    const DenseFamilyResult& fr = d.families[f];
    if (!fr.present) continue;
    const auto fam = static_cast<DenseFamily>(f);
    dense[DenseFamilyName(fam)] = {{"max", fr.max}, {"rms", fr.rms}, {"tolerance", fr.tolerance},
                                   {"unit", DenseFamilyUnit(fam)}, {"worst_time_s", fr.worst_time},
                                   {"worst_side", fr.worst_before ? "before" : "after"},
                                   {"passed", fr.passed()}};
  }
  rep["dense"] = dense;
  for (int k = 0; k < static_cast<int>(JointRatioKind::kCount); ++k)
    if (const JointLimitRatio& jr = d.joint_ratios[k]; jr.present)
      rep["joint_limit_ratios"][JointRatioName(static_cast<JointRatioKind>(k))] = {
          {"ratio", jr.ratio}, {"joint", jr.joint}, {"value", jr.value}, {"limit", jr.limit}, {"t", jr.t}};
  nlohmann::json rounds = nlohmann::json::array();
  for (const RefinementRound& rr : refinements)
    rounds.push_back({{"knots_added", rr.knots_added}, {"outer", rr.outer_iterations},
                      {"inner", rr.inner_iterations}, {"solve_time_s", rr.solve_time_s}});
  rep["refinement"] = {{"rounds", static_cast<int>(refinements.size())},
                       {"base_pieces", problem.trajectory().base_position().num_pieces()},
                       {"history", rounds}};
  nlohmann::json hist = nlohmann::json::array();
  for (const auto& it : r.history)
    hist.push_back({{"outer", it.outer}, {"inner", it.inner_iterations}, {"cost", it.cost},
                    {"elapsed_s", it.elapsed_s}, {"worst_violation", it.violations.Worst()},
                    {"restart", it.restart}});
  rep["history"] = hist;
  return rep;
}

}  // namespace vertebra
