// report.json: what a solve did and how good its plan is (schema: schemas.md
// next to this header). Assembled from the solver's result and the dense
// check; written by job/plan_job.h (vertebra-solve) and sent by the service.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vertebra/model/robot_model.h"
#include "vertebra/problem/planning_problem.h"
#include "vertebra/problem/problem_config.h"
#include "vertebra/solver/dense_check.h"
#include "vertebra/solver/solver.h"

namespace vertebra {

// One round of mesh refinement (job/plan_job.cpp): knots added at the midpoints of the
// base pieces where the dense check failed, and the warm-started solve after it.
struct RefinementRound {
  std::vector<double> knots_added;  // [s]
  int outer_iterations = 0;
  int inner_iterations = 0;
  double solve_time_s = 0.0;
};

// The report of a request rejected before solving: status "rejected_infeasible"
// (the problem cannot be feasible) or "bad_input", and the message.
nlohmann::json RejectedReportJson(bool infeasible, const std::string& message);

// The report of a solved problem. `r` covers every round (iterations and times
// summed, history renumbered); build_s and dense_check_s [s] over every round.
nlohmann::json ReportJson(const ProblemConfig& config, const RobotModel& model, const PlanningProblem& problem,
                          const SolveResult& r, const DenseCheck& d, const std::vector<RefinementRound>& refinements,
                          double build_s, double dense_check_s);

}  // namespace vertebra
