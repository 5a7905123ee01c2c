// Augmented-Lagrangian outer loop around Ceres (sparse normal Cholesky) that
// runs until every constraint family meets its tolerance at its constraint
// points, the iteration limits are reached, or the time budget runs out.
#pragma once

#include <array>
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "vertebra/problem/constraint.h"
#include "vertebra/problem/planning_problem.h"

namespace vertebra {

enum class SolveStatus {
  kSuccess = 0,       // every family within tolerance
  kInfeasible = 3,    // not feasible within the iteration limits
  kTimeLimit = 4,     // the time budget ran out; the best iterate is kept
  kCancelled = 6,     // stopped by the caller
};
const char* SolveStatusName(SolveStatus s);

// Largest violation of each family at its constraint points, natural units.
struct FamilyViolations {
  std::array<double, kNumConstraintFamilies> max{};
  std::array<int, kNumConstraintFamilies> count{};  // residual blocks per family
  std::array<double, kNumConstraintFamilies> worst_time{};  // [s] where max occurs
  double Worst() const;
  bool AllWithin(double tolerance) const;
};

struct OuterIteration {
  int outer = 0;
  int inner_iterations = 0;
  double cost = 0.0;
  double elapsed_s = 0.0;
  FamilyViolations violations;
  bool restart = false;  // the augmented Lagrangian restarted after it (SolverOptions::restart_after)
};

// Where the solve time went [s], summed over outer iterations (and mesh-refinement
// rounds in a plan job). From Ceres' summaries, plus the violation checks of the
// outer loop; `other` is the rest of the wall time (Ceres' step logic, multiplier
// updates, snapshots).
struct SolveTiming {
  double evaluation_s = 0.0;     // residuals and Jacobians (parallel_evaluation.h)
  double linear_solver_s = 0.0;  // J^T J, sparse Cholesky, triangular solves
  double preprocess_s = 0.0;     // Ceres' per-solve setup (ordering, structures)
  double violation_check_s = 0.0;
  double other_s = 0.0;
  void Add(const SolveTiming& o);
};

struct SolveResult {
  SolveStatus status = SolveStatus::kInfeasible;
  std::string message;
  int outer_iterations = 0;
  int inner_iterations = 0;
  int restarts = 0;  // augmented-Lagrangian restarts (SolverOptions::restart_after)
  double solve_time_s = 0.0;
  int num_parameters = 0;
  int num_residuals = 0;
  int num_residual_blocks = 0;
  FamilyViolations violations;
  std::vector<OuterIteration> history;
  SolveTiming timing;
  int threads = 1;  // evaluation threads used (the plan does not depend on it)
};

struct SolverOptions {
  double tolerance = 1e-4;
  int max_outer_iterations = 40;
  int max_inner_iterations = 30;   // measured: 30 halves the total inner iterations of 100 (default bound 375 vs 787)
  // After this many outer iterations without success (and again after as many more), every
  // multiplier is set to 0 and every penalty to 1 at the current iterate (not after the
  // last outer iteration, where nothing would follow); 0: never.
  int restart_after = 15;
  // Ceres iterations of the first outer iteration only (0: max_inner_iterations); plan
  // jobs set it for warm starts that carry the multipliers (solver.warm_first_inner_iterations).
  int first_inner_iterations = 0;
  double max_time_s = 60.0;
  int threads = 0;                     // 0: hardware concurrency
  bool use_suite_sparse = true;        // else Eigen's sparse Cholesky
  // Return at once (success, no iteration, the plan unchanged) when the starting point
  // already meets every family's tolerance: for warm starts (a replan whose shifted
  // guess is already feasible). Off for cold solves and mesh-refinement rounds.
  bool accept_feasible_start = false;
  std::function<void(const OuterIteration&)> on_outer_iteration;  // progress
  const std::atomic<bool>* cancel = nullptr;
  static SolverOptions FromConfig(const ProblemConfig& config);
};

// Violations at the current parameter values. Dynamics is measured as the
// exact base-acceleration error (A_G base columns)^-1 g_d.
FamilyViolations MeasureViolations(const PlanningProblem& problem);

SolveResult Solve(PlanningProblem* problem, const SolverOptions& options);

}  // namespace vertebra
