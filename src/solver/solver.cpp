#include "vertebra/solver/solver.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include <ceres/ceres.h>

#include "vertebra/problem/constraint_families.h"


namespace vertebra {
namespace {

using Clock = std::chrono::steady_clock;

// Penalty growth for families whose violation fell by less than 4x, and its cap;
// the multiplier update per family is FamilyInfo::multipliers.
constexpr double kProgress = 0.25;
constexpr double kRhoFactor = 10.0;
constexpr double kRhoMax = 1e6;


double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Natural-unit violation of one block (Constraint::NaturalViolation).
double BlockViolation(const Constraint& c) { return c.CurrentNaturalViolation(); }

// Whether every block is within `tol`; stops at the first one that is not (the
// answer does not depend on the order or the thread count).
bool AllBlocksWithin(const PlanningProblem& problem, double tol) {
  const std::vector<AugmentedLagrangianResidual*>& blocks = problem.constraints();
  std::atomic<bool> violated{false};
  problem.evaluator().ParallelFor(static_cast<int>(blocks.size()), [&](int i) {
    if (violated.load(std::memory_order_relaxed)) return;
    if (!(BlockViolation(blocks[i]->constraint()) <= tol)) violated.store(true, std::memory_order_relaxed);
  });
  return !violated.load();
}

// Stops an inner solve when every family is within tolerance, when the
// budget is spent, or on cancellation.
class StopCallback final : public ceres::IterationCallback {
 public:
  StopCallback(const PlanningProblem& p, const SolverOptions& o, Clock::time_point start)
      : problem_(p), options_(o), start_(start) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (options_.cancel && options_.cancel->load()) {
      reason_ = SolveStatus::kCancelled;
      return ceres::SOLVER_ABORT;
    }
    if (Seconds(start_, Clock::now()) > options_.max_time_s) {
      reason_ = SolveStatus::kTimeLimit;
      return ceres::SOLVER_ABORT;
    }
    if (s.iteration > 0 && s.step_is_successful) {
      const auto t0 = Clock::now();
      const bool done = AllBlocksWithin(problem_, options_.tolerance);
      check_s_ += Seconds(t0, Clock::now());
      if (done) {
        reason_ = SolveStatus::kSuccess;
        return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
      }
    }
    return ceres::SOLVER_CONTINUE;
  }
  std::optional<SolveStatus> reason_;
  double check_s_ = 0.0;  // [s] spent in MeasureViolations

 private:
  const PlanningProblem& problem_;
  const SolverOptions& options_;
  Clock::time_point start_;
};

}  // namespace

const char* SolveStatusName(SolveStatus s) {
  switch (s) {
    case SolveStatus::kSuccess: return "success";
    case SolveStatus::kInfeasible: return "infeasible";
    case SolveStatus::kTimeLimit: return "time_limit";
    case SolveStatus::kCancelled: return "cancelled";
  }
  return "unknown";
}

void SolveTiming::Add(const SolveTiming& o) {
  evaluation_s += o.evaluation_s;
  linear_solver_s += o.linear_solver_s;
  preprocess_s += o.preprocess_s;
  violation_check_s += o.violation_check_s;
  other_s += o.other_s;
}

double FamilyViolations::Worst() const { return *std::max_element(max.begin(), max.end()); }

bool FamilyViolations::AllWithin(double tol) const {
  for (double v : max)
    if (!(v <= tol)) return false;
  return true;
}

SolverOptions SolverOptions::FromConfig(const ProblemConfig& c) {
  SolverOptions o;
  o.tolerance = c.tolerance;
  o.max_outer_iterations = c.max_outer_iterations;
  o.max_inner_iterations = c.max_inner_iterations;
  o.restart_after = c.restart_after;
  o.max_time_s = c.max_time;
  o.threads = c.threads;
  o.use_suite_sparse = c.sparse_library == "suite_sparse";
  return o;
}

FamilyViolations MeasureViolations(const PlanningProblem& problem) {
  const std::vector<AugmentedLagrangianResidual*>& blocks = problem.constraints();
  // Per block in parallel, reduced in block order (independent of the thread count).
  thread_local std::vector<double> viol;
  viol.resize(blocks.size());
  double* out = viol.data();  // thread_local: the workers must write to this thread's copy
  problem.evaluator().ParallelFor(static_cast<int>(blocks.size()), [&blocks, out](int i) {
    out[i] = BlockViolation(blocks[i]->constraint());
  });
  FamilyViolations v;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const Constraint& c = blocks[i]->constraint();
    const int f = static_cast<int>(c.family());
    if (viol[i] > v.max[f] || v.count[f] == 0) {
      v.max[f] = std::max(v.max[f], viol[i]);
      v.worst_time[f] = c.time();
    }
    ++v.count[f];
  }
  return v;
}

SolveResult Solve(PlanningProblem* problem, const SolverOptions& options) {
  const auto start = Clock::now();
  SolveResult result;
  ceres::Problem& cp = problem->ceres_problem();
  result.num_parameters = cp.NumParameters();
  result.num_residuals = cp.NumResiduals();
  result.num_residual_blocks = cp.NumResidualBlocks();
  double* rho = problem->rho();

  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.sparse_linear_algebra_library_type = options.use_suite_sparse ? ceres::SUITE_SPARSE : ceres::EIGEN_SPARSE;
  // Ceres evaluates on one thread; the constraint blocks are computed ahead on
  // `threads` threads (parallel_evaluation.h), so the plan does not depend on it.
  so.num_threads = 1;
  ParallelConstraintEvaluator& evaluator = problem->evaluator();
  evaluator.set_threads(options.threads > 0 ? options.threads
                                            : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  evaluator.Invalidate();
  so.use_nonmonotonic_steps = true;
  so.max_num_iterations = options.max_inner_iterations;
  so.function_tolerance = 1e-14;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-14;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.update_state_every_iteration = true;
  StopCallback callback(*problem, options, start);
  so.callbacks.push_back(&callback);

  FamilyViolations prev = MeasureViolations(*problem);
  result.violations = prev;
  // The best iterate (smallest worst violation) is restored if the solve
  // does not succeed.
  std::vector<double*> blocks;
  cp.GetParameterBlocks(&blocks);
  auto snapshot = [&](std::vector<double>* out) {
    out->clear();
    for (double* b : blocks) out->insert(out->end(), b, b + cp.ParameterBlockSize(b));
  };
  std::vector<double> best;
  snapshot(&best);
  double best_worst = prev.Worst();
  FamilyViolations best_violations = prev;
  if (options.accept_feasible_start && prev.AllWithin(options.tolerance)) {
    result.status = SolveStatus::kSuccess;
    result.message = "the warm start already meets every tolerance (no iteration)";
    result.solve_time_s = Seconds(start, Clock::now());
    result.threads = evaluator.threads();
    return result;
  }
  for (int outer = 1; outer <= options.max_outer_iterations; ++outer) {
    const double remaining = options.max_time_s - Seconds(start, Clock::now());
    if (remaining <= 0.0) {
      result.status = SolveStatus::kTimeLimit;
      break;
    }
    so.max_solver_time_in_seconds = remaining;
    so.max_num_iterations =
        outer == 1 && options.first_inner_iterations > 0 ? options.first_inner_iterations : options.max_inner_iterations;
    callback.reason_.reset();
    ceres::Solver::Summary summary;
    ceres::Solve(so, &cp, &summary);
    result.timing.evaluation_s +=
        summary.residual_evaluation_time_in_seconds + summary.jacobian_evaluation_time_in_seconds;
    result.timing.linear_solver_s += summary.linear_solver_time_in_seconds;
    result.timing.preprocess_s += summary.preprocessor_time_in_seconds;
    OuterIteration it;
    it.outer = outer;
    it.inner_iterations = static_cast<int>(summary.iterations.size()) - 1;
    it.cost = summary.final_cost;
    const auto check_start = Clock::now();
    it.violations = MeasureViolations(*problem);
    result.timing.violation_check_s += Seconds(check_start, Clock::now());
    it.elapsed_s = Seconds(start, Clock::now());
    result.history.push_back(it);
    result.outer_iterations = outer;
    result.inner_iterations += std::max(0, it.inner_iterations);
    result.violations = it.violations;
    if (options.on_outer_iteration) options.on_outer_iteration(it);

    if (it.violations.AllWithin(options.tolerance)) {
      result.status = SolveStatus::kSuccess;
      break;
    }
    if (it.violations.Worst() < best_worst) {
      best_worst = it.violations.Worst();
      best_violations = it.violations;
      snapshot(&best);
    }
    if (callback.reason_ == SolveStatus::kCancelled) {
      result.status = SolveStatus::kCancelled;
      break;
    }
    if (callback.reason_ == SolveStatus::kTimeLimit || it.elapsed_s >= options.max_time_s) {
      result.status = SolveStatus::kTimeLimit;
      break;
    }
    if (summary.termination_type == ceres::FAILURE) {
      result.status = SolveStatus::kInfeasible;
      result.message = "Ceres failed: " + summary.message;
      break;
    }
    // Multiplier and penalty updates (MultiplierUpdate in constraint_families.h).
    evaluator.Invalidate();
    // A restart instead (solver.restart_after): a stalled solve ends with penalties at
    // their cap and multipliers that fight each other; from the current iterate it
    // starts over as a cold solve does.
    if (options.restart_after > 0 && outer % options.restart_after == 0 && outer < options.max_outer_iterations) {
      for (AugmentedLagrangianResidual* al : problem->constraints()) al->ResetMultipliers();
      std::fill(rho, rho + kNumConstraintFamilies, 1.0);
      ++result.restarts;
      result.history.back().restart = true;
      prev = it.violations;
      result.status = SolveStatus::kInfeasible;
      continue;
    }
    // The multipliers are updated with the penalties of this outer iteration,
    // then the penalties grow.
    std::array<bool, kNumConstraintFamilies> progressed{};
    for (int f = 0; f < kNumConstraintFamilies; ++f) {
      const double v = it.violations.max[f];
      progressed[f] = !(v > options.tolerance && v > kProgress * prev.max[f]);
    }
    for (AugmentedLagrangianResidual* al : problem->constraints()) {
      const int f = static_cast<int>(al->constraint().family());
      if (progressed[f] || kFamilies[f].multipliers == MultiplierUpdate::kAlways) al->UpdateMultipliers();
    }
    for (int f = 0; f < kNumConstraintFamilies; ++f)
      if (!progressed[f]) rho[f] = std::min(rho[f] * kRhoFactor, kRhoMax);
    prev = it.violations;
    result.status = SolveStatus::kInfeasible;
  }
  evaluator.Invalidate();
  if (result.status != SolveStatus::kSuccess && result.violations.Worst() > best_worst) {
    std::size_t k = 0;
    for (double* b : blocks) {
      const int n = cp.ParameterBlockSize(b);
      std::copy(best.begin() + k, best.begin() + k + n, b);
      k += n;
    }
    result.violations = best_violations;
  }
  result.solve_time_s = Seconds(start, Clock::now());
  result.threads = evaluator.threads();
  result.timing.violation_check_s += callback.check_s_;
  result.timing.other_s = std::max(0.0, result.solve_time_s - result.timing.evaluation_s -
                                            result.timing.linear_solver_s - result.timing.preprocess_s -
                                            result.timing.violation_check_s);
  if (result.message.empty()) {
    if (result.status == SolveStatus::kSuccess) {
      result.message = "every constraint family is within tolerance";
    } else if (result.status == SolveStatus::kInfeasible) {
      int worst = 0;
      for (int f = 1; f < kNumConstraintFamilies; ++f)
        if (result.violations.max[f] > result.violations.max[worst]) worst = f;
      result.message = std::string("not feasible within ") + std::to_string(options.max_outer_iterations) +
                       " outer iterations; largest violation: " + FamilyName(static_cast<ConstraintFamily>(worst)) +
                       " = " + std::to_string(result.violations.max[worst]) + " " +
                       FamilyUnit(static_cast<ConstraintFamily>(worst));
    } else if (result.status == SolveStatus::kTimeLimit) {
      result.message = "time budget of " + std::to_string(options.max_time_s) + " s reached; best iterate kept";
    } else {
      result.message = "cancelled";
    }
  }
  return result;
}

}  // namespace vertebra
