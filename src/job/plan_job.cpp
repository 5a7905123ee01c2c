#include "vertebra/job/plan_job.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "../common/atomic_file.h"
#include "vertebra/common/finite_json.h"
#include "vertebra/io/dense_csv.h"
#include "vertebra/io/plan_io.h"
#include "vertebra/io/trajectory_csv.h"

namespace vertebra {
namespace {

std::string ProgressLine(const OuterIteration& it) {
  std::ostringstream os;
  os << "outer " << it.outer << "  inner " << it.inner_iterations << "  cost " << std::setprecision(4)
     << it.cost << "  t " << std::fixed << std::setprecision(3) << it.elapsed_s << " s |";
  os << std::scientific << std::setprecision(1);
  for (int f = 0; f < kNumConstraintFamilies; ++f)
    if (it.violations.count[f] > 0) {
      os << " " << FamilyName(static_cast<ConstraintFamily>(f)) << "=" << it.violations.max[f];
      if (std::getenv("VERTEBRA_DEBUG")) os << "@" << it.violations.worst_time[f];
    }
  return os.str();
}

}  // namespace

PlanJobResult RunPlanJob(const ProblemConfig& config, const PlanJobOptions& options) {
  PlanJobResult job;
  job.problem_json = ProblemConfigToJson(config);
  RobotModelPtr model = options.model;
  if (!model) {
    auto loaded = LoadRobot(config.robot);
    if (!loaded.ok()) {
      job.exit_code = kExitBadInput;
      job.message = loaded.status().message();
      return job;
    }
    model = *loaded;
  }
  using JobClock = std::chrono::steady_clock;
  auto since = [](JobClock::time_point t0) { return std::chrono::duration<double>(JobClock::now() - t0).count(); };
  auto t_build = JobClock::now();
  auto problem = PlanningProblem::Build(model, config);
  job.build_s += since(t_build);
  if (!problem.ok()) {
    job.exit_code = problem.status().code() == StatusCode::kFailedPrecondition ? kExitInfeasible : kExitBadInput;
    job.message = problem.status().message();
    job.report = RejectedReportJson(job.exit_code == kExitInfeasible, job.message);
    return job;
  }
  job.problem = std::move(problem).value();
  if (options.warm_start) {
    const PlanWarmStart& ws = *options.warm_start;
    t_build = JobClock::now();
    job.problem->WarmStartShifted(*ws.trajectory, ws.elapsed, ws.carry_multipliers ? ws.problem : nullptr);
    job.build_s += since(t_build);
    job.warm_start_violations = MeasureViolations(*job.problem);
  }
  SolverOptions so = SolverOptions::FromConfig(config);
  so.cancel = options.cancel;
  so.on_outer_iteration = options.on_outer_iteration;
  so.accept_feasible_start = options.warm_start.has_value();
  if (options.warm_start && options.warm_start->problem && options.warm_start->carry_multipliers)
    so.first_inner_iterations = config.warm_first_inner_iterations;
  job.solve = Solve(job.problem.get(), so);
  auto t_dense = JobClock::now();
  job.dense = CheckDense(*job.problem);
  job.dense_check_s += since(t_dense);
  // Mesh refinement: split every base piece that holds a failing dense sample, warm
  // start from the current plan and solve again.
  while (job.solve.status == SolveStatus::kSuccess && !job.dense.passed() &&
         static_cast<int>(job.refinements.size()) < config.max_refinements) {
    const NodeSpline& base = job.problem->trajectory().base_position();
    // Per failing piece: its worst sample (largest value / tolerance over the families).
    std::map<int, std::pair<double, double>> pieces;  // piece -> (ratio, time)
    for (size_t k = 0; k < job.dense.samples.size(); ++k)
      for (int f = 0; f < kNumDenseFamilies; ++f) {
        const DenseFamilyResult& r = job.dense.families[f];
        const double ratio = job.dense.values[k * kNumDenseFamilies + f] / r.tolerance;
        if (!r.present || !(ratio > 1.0)) continue;
        const int p = base.Locate(job.dense.samples[k].t, job.dense.samples[k].side).piece;
        auto [it, fresh] = pieces.try_emplace(p, ratio, job.dense.samples[k].t);
        if (!fresh && ratio > it->second.first) it->second = {ratio, job.dense.samples[k].t};
      }
    PlanningProblem::Mesh mesh = job.problem->mesh();
    std::vector<double> knots = base.node_times(), added;
    for (const auto& [p, worst] : pieces) {
      mesh.check_times.push_back(worst.second);
      const double a = knots[p], b = knots[p + 1];
      if (b - a < 4e-3) continue;  // [s] pieces are not split below 2 ms
      // The interpolation error of a piece shrinks with the square of its length: a
      // piece whose worst sample is `ratio` times its tolerance is cut into
      // ceil(sqrt(ratio)) equal parts, at least 2 and at most 6.
      const int n = std::clamp(static_cast<int>(std::ceil(std::sqrt(worst.first))), 2, 6);
      for (int j = 1; j < n; ++j) {
        const double tj = CanonicalTime(TickTime(NearestTick(a + (b - a) * j / n)));
        if (tj > a && tj < b) added.push_back(tj);
      }
    }
    if (pieces.empty()) break;
    knots.insert(knots.end(), added.begin(), added.end());
    std::sort(knots.begin(), knots.end());
    knots.erase(std::unique(knots.begin(), knots.end()), knots.end());
    mesh.node_times = knots;
    t_build = JobClock::now();
    auto next = PlanningProblem::Build(model, config, mesh);
    if (!next.ok()) break;
    (*next)->WarmStartFrom(*job.problem);
    job.build_s += since(t_build);
    SolverOptions round = so;
    round.accept_feasible_start = false;
    round.first_inner_iterations = 0;
    round.max_time_s = std::max(1e-3, config.max_time - job.solve.solve_time_s);
    // Outer iterations are numbered on from the earlier rounds (progress and history).
    const int offset = job.solve.outer_iterations;
    if (so.on_outer_iteration)
      round.on_outer_iteration = [&so, offset](const OuterIteration& it) {
        OuterIteration shifted = it;
        shifted.outer += offset;
        so.on_outer_iteration(shifted);
      };
    SolveResult r = Solve(next->get(), round);
    for (OuterIteration& it : r.history) it.outer += offset;
    job.refinements.push_back({added, r.outer_iterations, r.inner_iterations, r.solve_time_s});
    r.outer_iterations += job.solve.outer_iterations;
    r.inner_iterations += job.solve.inner_iterations;
    r.restarts += job.solve.restarts;
    r.solve_time_s += job.solve.solve_time_s;
    r.timing.Add(job.solve.timing);
    r.history.insert(r.history.begin(), job.solve.history.begin(), job.solve.history.end());
    job.solve = std::move(r);
    job.problem = std::move(next).value();
    t_dense = JobClock::now();
    job.dense = CheckDense(*job.problem);
    job.dense_check_s += since(t_dense);
  }
  if (job.solve.status == SolveStatus::kSuccess && !job.dense.passed()) {
    job.solve.status = SolveStatus::kInfeasible;
    job.solve.message = "every family holds at its constraint points, but " + job.dense.WorstMessage() +
                        " (after " + std::to_string(job.refinements.size()) + " mesh refinements)";
  }
  switch (job.solve.status) {
    case SolveStatus::kSuccess: job.exit_code = kExitSuccess; break;
    case SolveStatus::kInfeasible: job.exit_code = kExitInfeasible; break;
    case SolveStatus::kTimeLimit: job.exit_code = kExitTimeLimit; break;
    case SolveStatus::kCancelled: job.exit_code = kExitCancelled; break;
  }
  // Name the joint-space families still violated (their natural units differ from the
  // family the solver calls largest).
  for (const FamilyInfo& fam : kFamilies) {
    const int f = static_cast<int>(fam.family);
    if (fam.group != FamilyGroup::kJointLimits || job.solve.status == SolveStatus::kSuccess) continue;
    if (job.solve.violations.count[f] > 0 && job.solve.violations.max[f] > config.tolerance) {
      std::ostringstream os;
      os << "; joint limit exceeded: " << fam.name << " by " << job.solve.violations.max[f] << " " << fam.unit
         << " at t = " << job.solve.violations.worst_time[f] << " s";
      job.solve.message += os.str();
    }
  }
  job.message = job.solve.message;
  job.report = ReportJson(config, *model, *job.problem, job.solve, job.dense, job.refinements, job.build_s,
                          job.dense_check_s);
  if (options.warm_start) {
    const PlanWarmStart& ws = *options.warm_start;
    nlohmann::json guess = nlohmann::json::object(), guess_time = nlohmann::json::object();
    for (int f = 0; f < kNumConstraintFamilies; ++f)
      if (job.warm_start_violations.count[f] > 0) {
        guess[FamilyName(static_cast<ConstraintFamily>(f))] = job.warm_start_violations.max[f];
        guess_time[FamilyName(static_cast<ConstraintFamily>(f))] = job.warm_start_violations.worst_time[f];
      }
    job.report["warm_start"] = {
        {"source", ws.source},
        {"elapsed_s", ws.elapsed},
        {"multipliers", ws.problem && ws.carry_multipliers
                            ? "carried over (the default), with the penalties capped at 1e4"
                        : ws.problem ? "not carried (curves only): they restart at zero and the penalties at 1"
                                     : "not carried: plan.json does not store the augmented-Lagrangian multipliers, "
                                       "they restart at zero"},
        {"guess_worst_violation", job.warm_start_violations.Worst()},
        {"guess_violations", guess},
        {"guess_worst_time_s", guess_time}};
  }
  if (config.initial_state) {
    const GaitSchedule& sch = job.problem->schedule();
    nlohmann::json feet = nlohmann::json::object();
    for (int i = 0; i < kNumFeet; ++i) feet[FootName(i)] = sch.initial_phase_time()[i];
    job.report["initial_state"] = {{"cycle_offset_s", sch.cycle_offset()}, {"phase_time_used_s", feet}};
  }
  return job;
}

namespace {
std::string ReportText(const PlanJobResult& job) { return job.report.dump(2) + "\n"; }
std::vector<std::string> TorsoNames(const PlanningProblem& p) {
  std::vector<std::string> names;
  for (int j = 0; j < p.trajectory().num_torso_joints(); ++j) names.push_back(p.model().joint(j).name);
  return names;
}
}  // namespace

Status WritePlanOutputs(const PlanJobResult& job, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return InvalidArgument("--out: cannot create directory '" + dir + "': " + ec.message());
  VERTEBRA_RETURN_IF_ERROR(CheckFiniteJson(job.report, dir + "/report.json"));
  VERTEBRA_RETURN_IF_ERROR(internal::WriteFileAtomically(dir + "/report.json", ReportText(job)));
  if (!job.problem) return Status::Ok();
  const PlanningProblem& p = *job.problem;
  VERTEBRA_RETURN_IF_ERROR(WriteTrajectoryCsv(dir + "/trajectory.csv", p.trajectory(), TorsoNames(p),
                                              p.config().output_rate));
  VERTEBRA_RETURN_IF_ERROR(internal::WriteFileAtomically(dir + "/dense.csv", DenseCsvText(job.dense)));
  return WritePlanJson(dir + "/plan.json", p.trajectory(), p.model(), p.config().rigid, job.problem_json,
                       SolveStatusName(job.solve.status));
}

Result<PlanOutputs> SerializePlanOutputs(const PlanJobResult& job, bool with_csv) {
  PlanOutputs out;
  VERTEBRA_RETURN_IF_ERROR(CheckFiniteJson(job.report, "report.json"));
  try {
    out.report_json = ReportText(job);
  } catch (const std::exception& e) {
    return Internal(std::string("report.json: cannot serialize the report: ") + e.what());
  }
  if (!job.problem) return out;
  const PlanningProblem& p = *job.problem;
  if (with_csv) {
    Result<std::string> csv = TrajectoryCsvText(p.trajectory(), TorsoNames(p), p.config().output_rate);
    if (!csv.ok()) return csv.status();
    out.trajectory_csv = std::move(csv).value();
    out.dense_csv = DenseCsvText(job.dense);
  }
  Result<std::string> plan = PlanJsonText(p.trajectory(), p.model(), p.config().rigid, job.problem_json,
                                          SolveStatusName(job.solve.status));
  if (!plan.ok()) return plan.status().WithContext("plan.json");
  out.plan_json = std::move(plan).value();
  return out;
}

int RunSolveAndWrite(const ProblemConfig& config, const std::string& out_dir, std::ostream& log) {
  return RunSolveAndWrite(config, out_dir, log, PlanJobOptions{});
}

int RunSolveAndWrite(const ProblemConfig& config, const std::string& out_dir, std::ostream& log, PlanJobOptions opts) {
  opts.on_outer_iteration = [&log](const OuterIteration& it) { log << ProgressLine(it) << std::endl; };
  PlanJobResult job = RunPlanJob(config, opts);
  if (job.exit_code == kExitBadInput) {
    log << "vertebra-solve: " << job.message << "\n";
    return kExitBadInput;
  }
  Status w = WritePlanOutputs(job, out_dir);
  if (!w.ok()) {
    log << "vertebra-solve: " << w.message() << "\n";
    return kExitBadInput;
  }
  log << "vertebra-solve: " << (job.problem ? SolveStatusName(job.solve.status) : "rejected") << ": " << job.message;
  if (job.problem)
    log << " (" << job.solve.outer_iterations << " outer, " << job.solve.inner_iterations << " inner iterations, "
        << (job.solve.restarts > 0 ? std::to_string(job.solve.restarts) + " restarts, " : std::string())
        << job.solve.solve_time_s << " s; worst violation " << job.solve.violations.Worst() << ")";
  log << "\n";
  return job.exit_code;
}

}  // namespace vertebra
