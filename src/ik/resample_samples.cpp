// ResampleSamples (plan_to_joints.h): trajectory samples at a new rate by
// quintic Hermite interpolation between rows.
#include "output_rate.h"
#include "vertebra/ik/plan_to_joints.h"

namespace vertebra {

namespace {

// Quintic Hermite interpolation on [t0, t0 + h] at s = (t - t0) / h in [0, 1]
// from value, rate and acceleration at both ends; writes x, xd, xdd at t.
template <typename V>
void QuinticHermite(const V& x0, const V& v0, const V& a0, const V& x1, const V& v1,
                    const V& a1, double h, double s, V* x, V* xd, V* xdd) {
  // x(s) = sum_k c_k s^k with c0 = x0, c1 = h v0, c2 = h^2 a0 / 2 and c3..c5
  // from the end conditions (X, W, A: what c0..c2 leave of x1, h v1, h^2 a1).
  const V c0 = x0, c1 = h * v0, c2 = 0.5 * h * h * a0;
  const V X = x1 - c0 - c1 - c2, W = h * v1 - c1 - 2.0 * c2, A = h * h * a1 - 2.0 * c2;
  const V c3 = 10.0 * X - 4.0 * W + 0.5 * A;
  const V c4 = -15.0 * X + 7.0 * W - A;
  const V c5 = 6.0 * X - 3.0 * W + 0.5 * A;
  *x = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))));
  *xd = (c1 + s * (2.0 * c2 + s * (3.0 * c3 + s * (4.0 * c4 + s * 5.0 * c5)))) / h;
  *xdd = (2.0 * c2 + s * (6.0 * c3 + s * (12.0 * c4 + s * 20.0 * c5))) / (h * h);
}

}  // namespace

Result<std::vector<TrajectorySample>> ResampleSamples(const std::vector<TrajectorySample>& in,
                                                      double rate_hz) {
  if (in.empty()) return InvalidArgument("samples: empty");
  const double t0 = in.front().t, t_end = in.back().t;
  VERTEBRA_RETURN_IF_ERROR(internal::CheckRate(rate_hz, t_end - t0));
  const std::vector<double> offsets = OutputSampleTimes(t_end - t0, rate_hz);
  std::vector<TrajectorySample> out(offsets.size());
  size_t row = 0;  // in[row].t <= t < in[row + 1].t
  for (size_t k = 0; k < offsets.size(); ++k) {
    const double t = k + 1 == offsets.size() ? t_end : t0 + offsets[k];
    while (row + 1 < in.size() && in[row + 1].t <= t) ++row;
    TrajectorySample& o = out[k];
    const TrajectorySample& a = in[row];
    if (row + 1 == in.size() || a.t == t) {
      o = a;
      o.t = t;
      continue;
    }
    const TrajectorySample& b = in[row + 1];
    if (a.q.size() != b.q.size())
      return InvalidArgument("samples: rows " + std::to_string(row) + " and " +
                             std::to_string(row + 1) + " have different torso joint counts");
    const double h = b.t - a.t, s = (t - a.t) / h;
    o.t = t;
    QuinticHermite(a.r, a.r_d, a.r_dd, b.r, b.r_d, b.r_dd, h, s, &o.r, &o.r_d, &o.r_dd);
    QuinticHermite(a.theta, a.theta_d, a.theta_dd, b.theta, b.theta_d, b.theta_dd, h, s,
                   &o.theta, &o.theta_d, &o.theta_dd);
    Eigen::VectorXd q, qd, qdd;
    QuinticHermite<Eigen::VectorXd>(a.q, a.q_d, a.q_dd, b.q, b.q_d, b.q_dd, h, s, &q, &qd, &qdd);
    o.q = q, o.q_d = qd, o.q_dd = qdd;
    for (int f = 0; f < kNumFeet; ++f) {
      QuinticHermite(a.p[f], a.p_d[f], a.p_dd[f], b.p[f], b.p_d[f], b.p_dd[f], h, s, &o.p[f],
                     &o.p_d[f], &o.p_dd[f]);
      o.f[f] = (1.0 - s) * a.f[f] + s * b.f[f];
    }
    o.contact = a.contact;
  }
  return out;
}


}  // namespace vertebra
