// The augmented-Lagrangian wrapper (augmented_lagrangian.h): residual values
// and Jacobians of active and inactive rows against central differences, the
// multiplier update with its clamping, and the PHR property
// 1/2 |e|^2 = psi(c, lambda, rho) + const. First on a small constraint with
// known rows (so both sides of every kink are reached on purpose), then on
// every constraint of a real problem (Spot, URDF from config/robots).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "vertebra/problem/augmented_lagrangian.h"
#include "vertebra/problem/planning_problem.h"

namespace vertebra {
namespace {

// Rows: c0 = x0 x1 - 0.3 (equality), c1 = x0^2 + sin(x1) - 0.5 (inequality),
// c2 = 2 x1 - x0 (inequality). One parameter block of size 2.
class TestConstraint final : public Constraint {
 public:
  explicit TestConstraint(double* x) : Constraint(ConstraintFamily::kBaseHeight, 0.0, 1.0) {
    params_.Add(x, 2);
    Finalize({RowType::kEquality, RowType::kInequality, RowType::kInequality});
  }
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    const double a = p[0][0], b = p[0][1];
    r[0] = a * b - 0.3;
    r[1] = a * a + std::sin(b) - 0.5;
    r[2] = 2 * b - a;
    if (J && J[0]) {
      const double j[6] = {b, a, 2 * a, std::cos(b), -1.0, 2.0};
      std::copy(j, j + 6, J[0]);
    }
    return true;
  }
};

std::array<double, kNumConstraintFamilies> Rho(double value) {
  std::array<double, kNumConstraintFamilies> rho;
  rho.fill(value);
  return rho;
}

// Residuals and Jacobian (rows x 2) of `f` at x.
void Eval(const ceres::CostFunction& f, const double* x, Eigen::Vector3d* r, Eigen::Matrix<double, 3, 2>* J) {
  const double* p[] = {x};
  Eigen::Matrix<double, 3, 2, Eigen::RowMajor> Jr;
  double* jp[] = {Jr.data()};
  ASSERT_TRUE(f.Evaluate(p, r->data(), J ? jp : nullptr));
  if (J) *J = Jr;
}

TEST(AugmentedLagrangian, ActiveAndInactiveRowsValuesAndJacobians) {
  double x[2] = {0.7, 0.2};
  const auto rho = Rho(4.0);
  AugmentedLagrangianResidual al(std::make_unique<TestConstraint>(x), rho.data());
  const double sr = 2.0;  // sqrt(rho)
  // lambda / rho chosen so row 1 is active (s > 0) and row 2 inactive (s < 0) at x.
  al.SetMultipliers({1.0, 2.0, 0.4});
  Eigen::Vector3d c, e;
  Eigen::Matrix<double, 3, 2> Jc, Je;
  Eval(al.constraint(), x, &c, &Jc);
  Eval(al, x, &e, &Je);
  const double s1 = c[1] + 2.0 / 4.0, s2 = c[2] + 0.4 / 4.0;
  ASSERT_GT(s1, 0.0);
  ASSERT_LT(s2, 0.0);
  EXPECT_NEAR(e[0], sr * (c[0] + 1.0 / 4.0), 1e-15);
  EXPECT_NEAR(e[1], sr * s1, 1e-15);
  EXPECT_EQ(e[2], 0.0);
  EXPECT_TRUE(Je.row(0).isApprox(sr * Jc.row(0)));
  EXPECT_TRUE(Je.row(1).isApprox(sr * Jc.row(1)));
  EXPECT_TRUE(Je.row(2).isZero(0.0));
  // Central differences on both sides of the kinks (away from s = 0).
  for (const auto& point : {std::array<double, 2>{0.7, 0.2}, {0.1, 0.4}, {-0.9, -0.3}, {1.2, 0.9}}) {
    double y[2] = {point[0], point[1]};
    Eval(al, y, &e, &Je);
    Eigen::Matrix<double, 3, 2> fd;
    for (int k = 0; k < 2; ++k) {
      const double h = 1e-6, keep = y[k];
      Eigen::Vector3d rp, rm;
      y[k] = keep + h;
      Eval(al, y, &rp, nullptr);
      y[k] = keep - h;
      Eval(al, y, &rm, nullptr);
      y[k] = keep;
      fd.col(k) = (rp - rm) / (2 * h);
    }
    EXPECT_LT((fd - Je).norm(), 1e-8) << point[0] << ", " << point[1] << "\n" << fd << "\n" << Je;
  }
}

TEST(AugmentedLagrangian, MultiplierUpdateAndClamping) {
  double x[2] = {0.7, 0.2};
  const auto rho = Rho(10.0);
  AugmentedLagrangianResidual al(std::make_unique<TestConstraint>(x), rho.data());
  Eigen::Vector3d c;
  Eval(al.constraint(), x, &c, nullptr);
  ASSERT_LT(c[0], 0.0);  // 0.14 - 0.3
  ASSERT_GT(c[1], 0.0);  // violated inequality
  ASSERT_LT(c[2], 0.0);  // satisfied inequality
  al.SetMultipliers({0.5, 0.5, 0.5});
  al.UpdateMultipliers();
  std::vector<double> lambda = al.multipliers();
  EXPECT_NEAR(lambda[0], 0.5 + 10.0 * c[0], 1e-14);  // equality: any sign
  EXPECT_LT(lambda[0], 0.0);
  EXPECT_NEAR(lambda[1], 0.5 + 10.0 * c[1], 1e-14);
  EXPECT_EQ(lambda[2], 0.0);  // 0.5 + 10 c2 < 0: clamped at zero
  ASSERT_LT(0.5 + 10.0 * c[2], 0.0);
  // A satisfied inequality with a large multiplier only shrinks it.
  al.SetMultipliers({0.0, 0.0, 50.0});
  al.UpdateMultipliers();
  EXPECT_NEAR(al.multipliers()[2], 50.0 + 10.0 * c[2], 1e-12);
  EXPECT_GT(al.multipliers()[2], 0.0);
  // The penalty comes from the caller's array at each evaluation.
  al.ResetMultipliers();
  EXPECT_EQ(al.multipliers(), std::vector<double>(3, 0.0));
  al.SetMultipliers({1.0, 2.0});  // wrong size: ignored
  EXPECT_EQ(al.multipliers(), std::vector<double>(3, 0.0));
}

// 1/2 |e|^2 is the PHR augmented Lagrangian up to a constant in x:
//   equality   lambda c + rho/2 c^2
//   inequality (max(0, lambda + rho c)^2 - lambda^2) / (2 rho)
TEST(AugmentedLagrangian, HalfSquaredResidualIsThePhrTerm) {
  double x[2] = {0.0, 0.0};
  auto rho = Rho(3.0);
  AugmentedLagrangianResidual al(std::make_unique<TestConstraint>(x), rho.data());
  const std::vector<double> lambda = {-0.7, 0.9, 0.2};
  al.SetMultipliers(lambda);
  auto phr = [&](const double* y) {
    Eigen::Vector3d c;
    Eval(al.constraint(), y, &c, nullptr);
    const double r = rho[0];
    double psi = lambda[0] * c[0] + 0.5 * r * c[0] * c[0];
    for (int i = 1; i < 3; ++i) {
      const double m = std::max(0.0, lambda[i] + r * c[i]);
      psi += (m * m - lambda[i] * lambda[i]) / (2 * r);
    }
    return psi;
  };
  auto half_sq = [&](const double* y) {
    Eigen::Vector3d e;
    Eval(al, y, &e, nullptr);
    return 0.5 * e.squaredNorm();
  };
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  double y0[2] = {0.3, -0.2};
  const double offset = half_sq(y0) - phr(y0);
  for (int k = 0; k < 50; ++k) {
    double y[2] = {u(rng), u(rng)};
    EXPECT_NEAR(half_sq(y) - phr(y), offset, 1e-12);
  }
  // Doubling rho in the caller's array changes the residual without rebuilding.
  Eigen::Vector3d before, after;
  Eval(al, y0, &before, nullptr);
  rho.fill(12.0);
  Eval(al, y0, &after, nullptr);
  EXPECT_NE(before[0], after[0]);
}

// Every constraint of a real problem, wrapped: with multipliers large enough
// to make every inequality row active, and with zero multipliers at points
// where the rows are clearly on one side of their kink, the wrapper's
// Jacobian matches central differences.
TEST(AugmentedLagrangian, RealProblemJacobiansMatchCentralDifferences) {
  auto model = LoadRobot(std::string(VERTEBRA_CONFIG_DIR_FOR_TESTS) + "/robots/spot_articulated.yaml");
  ASSERT_TRUE(model.ok()) << model.status().message();
  ProblemConfig config;
  config.gait = "trot";
  config.terrain = "slope";
  config.duration = 1.2;
  config.distance = 0.4;
  auto problem = PlanningProblem::Build(*model, config);
  ASSERT_TRUE(problem.ok()) << problem.status().message();
  double* rho = (*problem)->rho();
  for (int f = 0; f < kNumConstraintFamilies; ++f) rho[f] = 2.0 + f;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  int checked = 0, rows_active = 0, rows_inactive = 0, merged = 0;
  for (AugmentedLagrangianResidual* al : (*problem)->constraints()) {
    const Constraint& con = al->constraint();
    const int nr = con.num_residuals();
    const int ns = al->num_residuals();  // slots (Constraint::AugmentedLagrangianSlots)
    const auto& sizes = con.parameter_block_sizes();
    std::vector<double*> ptr = con.parameters().blocks();
    // Pure constraint values decide which side of the kink each row is on.
    std::vector<double> c(nr);
    ASSERT_TRUE(con.Evaluate(ptr.data(), c.data(), nullptr));
    const double r = rho[static_cast<int>(con.family())];
    std::vector<double> lambda(nr);
    // Every third block: every inequality row active (more active rows than slots, so
    // rows are merged); the others alternate far inside (active) and far outside.
    const bool all_active = checked % 3 == 0;
    int active = 0;
    double half_sq = 0.0;  // the PHR form's 1/2 |e|^2 over the constraint's rows
    for (int i = 0; i < nr; ++i) {
      const bool ineq = con.row_types()[i] == RowType::kInequality;
      lambda[i] = ineq ? (all_active || (checked + i) % 2 == 0 ? std::max(0.0, r * (1.0 - c[i])) : 0.0) : noise(rng);
      if (ineq && lambda[i] == 0.0 && c[i] > -1e-3) lambda[i] = r * (1.0 - c[i]);  // too close to the kink
      const double s = c[i] + lambda[i] / r;
      const bool row_active = !ineq || s > 0.0;
      (row_active ? rows_active : rows_inactive)++;
      active += row_active;
      if (row_active) half_sq += 0.5 * r * s * s;
    }
    merged += active > ns;
    al->SetMultipliers(lambda);
    std::vector<double> e(ns), ep(ns), em(ns);
    std::vector<std::vector<double>> J(sizes.size());
    std::vector<double*> jp;
    for (std::size_t b = 0; b < sizes.size(); ++b) {
      J[b].assign(ns * sizes[b], 0.0);
      jp.push_back(J[b].data());
    }
    ASSERT_TRUE(al->Evaluate(ptr.data(), e.data(), jp.data()));
    double e_half_sq = 0.0;
    for (double v : e) e_half_sq += 0.5 * v * v;
    EXPECT_NEAR(e_half_sq, half_sq, 1e-12 * std::max(1.0, half_sq)) << FamilyName(con.family());
    double worst = 0.0;
    for (std::size_t b = 0; b < sizes.size(); ++b) {
      Eigen::MatrixXd fd(ns, sizes[b]), an(ns, sizes[b]);
      for (int k = 0; k < sizes[b]; ++k) {
        double& v = ptr[b][k];
        const double keep = v, h = 1e-7 * std::max(1.0, std::abs(keep));
        v = keep + h;
        al->Evaluate(ptr.data(), ep.data(), nullptr);
        v = keep - h;
        al->Evaluate(ptr.data(), em.data(), nullptr);
        v = keep;
        for (int i = 0; i < ns; ++i) fd(i, k) = (ep[i] - em[i]) / (2 * h), an(i, k) = J[b][i * sizes[b] + k];
      }
      worst = std::max(worst, (fd - an).norm() / std::max(1.0, fd.norm()));
    }
    EXPECT_LT(worst, 1e-6) << FamilyName(con.family()) << " at t = " << con.time();
    ++checked;
  }
  EXPECT_GT(checked, 100);
  EXPECT_GT(rows_active, 100);
  EXPECT_GT(rows_inactive, 100);
  EXPECT_GT(merged, 50);
}

}  // namespace
}  // namespace vertebra

namespace vertebra {
namespace {
// A bound of `distance` [m] over 1.2 s on spot_articulated (URDF from config/robots),
// optionally with the (off by default) swing-leg torque family.
Result<std::unique_ptr<PlanningProblem>> BuildSpotBound(double distance, bool swing_torque = false) {
  auto model = LoadRobot(std::string(VERTEBRA_CONFIG_DIR_FOR_TESTS) + "/robots/spot_articulated.yaml");
  if (!model.ok()) return model.status();
  ProblemConfig config;
  config.gait = "bound";
  config.duration = 1.2;
  config.distance = distance;
  config.joint_limits.leg_swing_torque = swing_torque;
  return PlanningProblem::Build(*model, config);
}
}  // namespace

// Every inequality-only block evaluates its residual first and skips its Jacobian when
// no row is active (Constraint::PreferResidualFirst); blocks with an equality row do
// not. An inequality-only block of n rows hands Ceres ceil(n / 2) slots
// (Constraint::AugmentedLagrangianSlots), others one per row. Checked against the PHR
// form built here from the constraint's own values and Jacobian:
// - with at most as many active rows as slots, the slots hold the active rows in row
//   order and then zeros, bit for bit (so Ceres' cost, gradient and J^T J are the PHR
//   form's, without the zero rows);
// - with more, 1/2 |e|^2 and the gradient J^T e equal the PHR form's (to rounding).
TEST(AugmentedLagrangian, ResidualFirstBlocksEqualThePhrFormOfTheFullEvaluation) {
  auto problem = BuildSpotBound(0.6, /*swing_torque=*/true);
  ASSERT_TRUE(problem.ok()) << problem.status().message();
  double* rho = (*problem)->rho();
  for (int f = 0; f < kNumConstraintFamilies; ++f) rho[f] = 3.0 + f;
  (*problem)->evaluator().Invalidate();
  int residual_first = 0, skipped = 0, full = 0, residual_first_active = 0, swing = 0, fewer_slots = 0;
  int exact = 0, merged = 0;
  int block = 0;
  for (AugmentedLagrangianResidual* al : (*problem)->constraints()) {
    const Constraint& con = al->constraint();
    const int nr = con.num_residuals();
    const int ns = al->num_residuals();
    const auto& sizes = con.parameter_block_sizes();
    const std::vector<double*> ptr = con.parameters().blocks();
    bool inequality_only = true;
    for (RowType t : con.row_types()) inequality_only = inequality_only && t == RowType::kInequality;
    const std::string where = std::string(FamilyName(con.family())) + " at t = " + std::to_string(con.time());
    EXPECT_EQ(con.PreferResidualFirst(), inequality_only) << where;
    EXPECT_EQ(ns, inequality_only ? (nr + 1) / 2 : nr) << where;
    fewer_slots += ns < nr;
    residual_first += con.PreferResidualFirst();
    swing += con.family() == ConstraintFamily::kLegSwingTorque;
    // Every fifth inequality-only block with every row active (more active rows than slots).
    if (inequality_only && ++block % 5 == 0) {
      std::vector<double> c(nr), lambda(nr);
      ASSERT_TRUE(con.Evaluate(ptr.data(), c.data(), nullptr));
      const double r = rho[static_cast<int>(con.family())];
      for (int i = 0; i < nr; ++i) lambda[i] = std::max(0.0, r * (0.5 - c[i]));
      al->SetMultipliers(lambda);
      (*problem)->evaluator().Invalidate();
    }
    std::vector<double> c(nr), e(ns);
    std::vector<std::vector<double>> Jc(sizes.size()), J(sizes.size());
    std::vector<double*> jcp, jp;
    for (std::size_t b = 0; b < sizes.size(); ++b) {
      Jc[b].assign(nr * sizes[b], 0.0);
      J[b].assign(ns * sizes[b], -1.0);  // must be overwritten
      jcp.push_back(Jc[b].data());
      jp.push_back(J[b].data());
    }
    ASSERT_TRUE(con.Evaluate(ptr.data(), c.data(), jcp.data()));
    ASSERT_TRUE(al->Evaluate(ptr.data(), e.data(), jp.data()));
    const double r = rho[static_cast<int>(con.family())], sr = std::sqrt(r);
    std::vector<int> active;
    for (int i = 0; i < nr; ++i) {
      const double s = c[i] + al->multipliers()[i] / r;
      if (con.row_types()[i] == RowType::kEquality || s > 0.0) active.push_back(i);
    }
    if (static_cast<int>(active.size()) <= ns) {
      ++exact;
      for (int j = 0; j < ns; ++j) {
        const int i = j < static_cast<int>(active.size()) ? active[j] : -1;
        ASSERT_EQ(e[j], i >= 0 ? sr * (c[i] + al->multipliers()[i] / r) : 0.0) << where << " slot " << j;
        for (std::size_t b = 0; b < sizes.size(); ++b)
          for (int k = 0; k < sizes[b]; ++k)
            ASSERT_EQ(J[b][j * sizes[b] + k], i >= 0 ? sr * Jc[b][i * sizes[b] + k] : 0.0)
                << where << " slot " << j << " block " << b;
      }
    } else {
      ++merged;
      double half_sq = 0.0, e_half_sq = 0.0;
      for (int i : active) {
        const double s = c[i] + al->multipliers()[i] / r;
        half_sq += 0.5 * r * s * s;
      }
      for (double v : e) e_half_sq += 0.5 * v * v;
      EXPECT_NEAR(e_half_sq, half_sq, 1e-12 * std::max(1.0, half_sq)) << where;
      for (std::size_t b = 0; b < sizes.size(); ++b)
        for (int k = 0; k < sizes[b]; ++k) {
          double g = 0.0, g_phr = 0.0;  // d(1/2 |e|^2) / dx_k
          for (int j = 0; j < ns; ++j) g += e[j] * J[b][j * sizes[b] + k];
          for (int i : active) g_phr += r * (c[i] + al->multipliers()[i] / r) * Jc[b][i * sizes[b] + k];
          ASSERT_NEAR(g, g_phr, 1e-10 * std::max(1.0, std::abs(g_phr))) << where << " block " << b;
        }
    }
    (con.PreferResidualFirst() && active.empty() ? skipped : full)++;
    residual_first_active += con.PreferResidualFirst() && !active.empty();
  }
  // Both paths are taken at the initial guess: inactive blocks skip their Jacobian,
  // residual-first blocks with an active row and equality blocks evaluate it.
  EXPECT_GT(residual_first, 500);
  EXPECT_GT(skipped, 500);
  EXPECT_GT(full, 50);
  EXPECT_GT(residual_first_active, 10);
  EXPECT_GT(swing, 10);
  EXPECT_GT(fewer_slots, 500);
  EXPECT_GT(exact, 500);
  EXPECT_GT(merged, 50);
}

// The results that ParallelConstraintEvaluator computes ahead on two threads are
// what each block computes by itself, bit for bit; after Invalidate() (or a
// parameter change followed by Invalidate) a block computes afresh.
TEST(AugmentedLagrangian, ParallelEvaluationCacheEqualsDirectEvaluation) {
  auto problem = BuildSpotBound(0.4);
  ASSERT_TRUE(problem.ok()) << problem.status().message();
  ParallelConstraintEvaluator& ev = (*problem)->evaluator();
  ev.set_threads(2);
  const auto& blocks = (*problem)->constraints();
  ASSERT_GT(blocks.size(), 100u);
  auto evaluate_all = [&](std::vector<double>* out) {
    out->clear();
    for (const AugmentedLagrangianResidual* al : blocks) {
      const auto& sizes = al->parameter_block_sizes();
      std::vector<double> r(al->num_residuals());
      std::vector<std::vector<double>> j(sizes.size());
      std::vector<double*> jp(sizes.size());
      // A sentinel: every entry must be written (zeros too, for blocks with no active row).
      for (std::size_t b = 0; b < sizes.size(); ++b) {
        j[b].assign(static_cast<std::size_t>(al->num_residuals()) * sizes[b], -12345.0);
        jp[b] = j[b].data();
      }
      ASSERT_TRUE(al->Evaluate(al->constraint().parameters().blocks().data(), r.data(), jp.data()));
      out->insert(out->end(), r.begin(), r.end());
      for (const auto& v : j) {
        for (double x : v) ASSERT_NE(x, -12345.0) << FamilyName(al->constraint().family()) << ": entry not written";
        out->insert(out->end(), v.begin(), v.end());
      }
    }
  };
  std::vector<double> direct, cached, after;
  ev.Invalidate();
  evaluate_all(&direct);
  ev.PrepareForEvaluation(/*evaluate_jacobians=*/true, /*new_evaluation_point=*/true);
  ASSERT_TRUE(ev.valid());
  evaluate_all(&cached);
  ASSERT_EQ(direct.size(), cached.size());
  for (std::size_t i = 0; i < direct.size(); ++i) ASSERT_EQ(direct[i], cached[i]) << "entry " << i;
  // Move the base: an invalidated cache must not be read.
  double* base = blocks.front()->constraint().parameters().blocks().front();
  base[0] += 0.05;
  ev.Invalidate();
  evaluate_all(&after);
  bool differs = false;
  for (std::size_t i = 0; i < after.size() && !differs; ++i) differs = after[i] != cached[i];
  EXPECT_TRUE(differs) << "the evaluation after Invalidate() still returned the cached values";
  // An accepted step: the residuals of a point, then its Jacobian (same point). The
  // residual-first blocks take their active rows from the first fill. Before it, the
  // cache holds Jacobians of many active rows (multipliers of 1e3 on every row); with
  // the multipliers back at zero most of those rows are inactive, and the result must
  // be the direct evaluation, bit for bit, not what the cache held.
  for (AugmentedLagrangianResidual* al : blocks) al->SetMultipliers(std::vector<double>(al->multipliers().size(), 1e3));
  ev.Invalidate();
  ev.PrepareForEvaluation(/*evaluate_jacobians=*/true, /*new_evaluation_point=*/true);
  for (AugmentedLagrangianResidual* al : blocks) al->ResetMultipliers();
  ev.Invalidate();
  std::vector<double> reference, two_pass;
  evaluate_all(&reference);
  ev.PrepareForEvaluation(/*evaluate_jacobians=*/false, /*new_evaluation_point=*/true);
  ev.PrepareForEvaluation(/*evaluate_jacobians=*/true, /*new_evaluation_point=*/false);
  evaluate_all(&two_pass);
  ASSERT_EQ(reference.size(), two_pass.size());
  for (std::size_t i = 0; i < reference.size(); ++i) ASSERT_EQ(reference[i], two_pass[i]) << "entry " << i;
  int inactive = 0, active = 0;
  for (const AugmentedLagrangianResidual* al : blocks) {
    if (!al->constraint().PreferResidualFirst()) continue;
    std::vector<double> r(al->num_residuals());
    ASSERT_TRUE(al->Evaluate(al->constraint().parameters().blocks().data(), r.data(), nullptr));
    bool any = false;
    for (double x : r) any |= x != 0.0;
    ++(any ? active : inactive);
  }
  EXPECT_GT(inactive, 100) << "the no-active-row path of the second fill is not exercised";
  EXPECT_GT(active, 10) << "the known-active path of the second fill is not exercised";
}

}  // namespace vertebra

// The persistent worker pool of ParallelConstraintEvaluator: every index is
// visited exactly once per loop, over many loops (the pool is reused), loop
// sizes around the chunk size, a thread-count change (the pool restarts) and
// destruction with live workers (joins them).
TEST(ParallelConstraintEvaluator, PoolVisitsEveryIndexOnceInEveryLoop) {
  std::vector<vertebra::AugmentedLagrangianResidual*> none;
  for (int threads : {2, 3, 1, 4}) {
    vertebra::ParallelConstraintEvaluator evaluator(&none);
    evaluator.set_threads(threads);
    for (int loop = 0; loop < 300; ++loop) {
      const int n = (loop * 37) % 500;
      std::vector<int> hits(n, 0);
      evaluator.ParallelFor(n, [&](int i) { ++hits[i]; });
      for (int i = 0; i < n; ++i) ASSERT_EQ(hits[i], 1) << "threads " << threads << " loop " << loop << " i " << i;
      if (loop == 150) evaluator.set_threads(threads + 1);
    }
  }
}
