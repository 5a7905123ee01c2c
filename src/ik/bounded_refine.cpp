#include "bounded_refine.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

namespace vertebra {
namespace internal {

namespace {

using SmallMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                               kMaxLegJoints, kMaxLegJoints>;

// Joint i is blocked when it sits on a bound and the descent direction -g
// points out of the box.
bool Blocked(double qi, double gi, double lo, double hi) {
  const double eps = 1e-12 * (1.0 + std::abs(qi));
  return (qi <= lo + eps && gi > 0.0) || (qi >= hi - eps && gi < 0.0);
}

}  // namespace

RefineReport RefineBounded(const LegKinematics& kin, const Vec3& target_S, const LegVector& lower,
                           const LegVector& upper, int max_iterations, double tolerance,
                           LegVector* q) {
  const int n = kin.num_joints();
  for (int i = 0; i < n; ++i) (*q)[i] = std::clamp((*q)[i], lower[i], upper[i]);

  RefineReport report;
  Vec3 r;
  LegJacobian J;
  kin.CalcFootJacobian(*q, &r, &J);
  Vec3 e = r - target_S;
  double cost = e.squaredNorm();
  double mu = 1e-9;  // [m^2/rad^2] LM damping
  LegVector g(n), step(n), q_try(n);
  int free_idx[kMaxLegJoints];
  bool converged = false;

  for (int it = 0; it < max_iterations; ++it) {
    report.iterations = it;
    if (std::sqrt(cost) <= tolerance) break;
    g.noalias() = J.transpose() * e;
    int m = 0;
    for (int i = 0; i < n; ++i) {
      if (!Blocked((*q)[i], g[i], lower[i], upper[i])) free_idx[m++] = i;
    }
    double gfree = 0.0;
    for (int k = 0; k < m; ++k) gfree = std::max(gfree, std::abs(g[free_idx[k]]));
    // Stationary on the free set: |g| [m^2/rad] tiny relative to |e| [m].
    if (m == 0 || gfree <= 1e-13 * std::sqrt(cost)) break;

    SmallMat H(m, m);
    LegVector b(m);
    for (int a = 0; a < m; ++a) {
      b[a] = -g[free_idx[a]];
      for (int c = 0; c < m; ++c) H(a, c) = J.col(free_idx[a]).dot(J.col(free_idx[c]));
    }
    bool accepted = false;
    while (!accepted && mu < 1e12) {
      SmallMat Hd = H;
      for (int a = 0; a < m; ++a) Hd(a, a) += mu * (1.0 + H(a, a));
      Eigen::LDLT<SmallMat> ldlt(Hd);
      const LegVector dq = ldlt.solve(b);
      q_try = *q;
      for (int a = 0; a < m; ++a) {
        const int i = free_idx[a];
        q_try[i] = std::clamp(q_try[i] + dq[a], lower[i], upper[i]);
      }
      step = q_try - *q;
      if (step.norm() < 1e-16) {
        mu = 1e12;  // no progress possible
        break;
      }
      const Vec3 e_try = kin.CalcFootPosition(q_try) - target_S;
      const double cost_try = e_try.squaredNorm();
      if (cost_try < cost) {
        converged = cost - cost_try <= 1e-15 * cost;  // no more relative progress
        *q = q_try;
        kin.CalcFootJacobian(*q, &r, &J);
        e = r - target_S;
        cost = e.squaredNorm();
        mu = std::max(mu * 0.1, 1e-15);
        accepted = true;
      } else {
        mu *= 10.0;
      }
    }
    if (!accepted || converged) break;
  }
  report.distance = std::sqrt(cost);
  g.noalias() = J.transpose() * e;
  for (int i = 0; i < n; ++i) {
    if (std::abs(g[i]) > 1e-14 * (1.0 + e.norm()) && Blocked((*q)[i], g[i], lower[i], upper[i])) {
      report.at_bound = true;
    }
  }
  return report;
}

int NumRangeStarts(int n) { return 2 + (1 << std::min(n, 4)); }

void RangeStart(int s, const LegVector& nominal, const LegVector& lower, const LegVector& upper,
                LegVector* x) {
  *x = nominal;
  if (s == 0) return;
  for (int i = 0; i < x->size(); ++i) {
    const bool finite = std::isfinite(lower[i]) && std::isfinite(upper[i]);
    const double f = s == 1 ? 0.5 : (i < 4 && (((s - 2) >> i) & 1)) ? 0.75 : 0.25;
    (*x)[i] = finite ? lower[i] + f * (upper[i] - lower[i]) : nominal[i] + 2.0 * (f - 0.5);
  }
}

}  // namespace internal
}  // namespace vertebra
