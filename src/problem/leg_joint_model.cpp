#include "vertebra/problem/leg_joint_model.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

#include "vertebra/model/dynamics_residual.h"

namespace vertebra {

namespace {
constexpr double kDamping = 0.02;    // [m/rad] lambda of the damped inverse
// J counts as singular when a lower bound of its smallest singular value,
// sigma_3 >= sigma_1 sigma_2 sigma_3 / (sigma_1 sigma_2) >= 2 |det J| / |J|_F^2,
// is below this (|J^-1| > 100 rad/m).
constexpr double kMinSingular = 0.01;  // [m/rad]
constexpr double kReachedTol = 1e-9; // [m]
}  // namespace

double JointTorqueScale(const RobotModel& model) {
  return model.total_mass() * kGravity * model.nominal_base_height();
}

std::optional<LegJointModel> LegJointModel::Make(const RobotModel& model, int foot, const JointLimitConfig& cfg) {
  const LegInfo& leg = model.leg(foot);
  if (leg.joints.size() != 3) return std::nullopt;
  auto kin = LegKinematics::Create(leg.chain);
  if (!kin.ok()) return std::nullopt;
  LegJointModel m(std::move(kin).value());
  m.foot = foot;
  m.n = 3;
  m.ik = LegClosedFormIk::Create(m.kin, leg.nominal);
  if (m.ik.kind() != LegClosedFormKind::kHaaHfeKfe) return std::nullopt;
  for (int i = 0; i < 3; ++i) {
    m.joint[i] = leg.joints[i];
    const JointInfo& j = model.joint(leg.joints[i]);
    m.nominal[i] = leg.nominal[i];
    m.lower[i] = j.continuous ? -INFINITY : j.limits.lower + cfg.position_margin;
    m.upper[i] = j.continuous ? INFINITY : j.limits.upper - cfg.position_margin;
    m.velocity[i] = j.limits.velocity * cfg.velocity_scale;
    m.effort[i] = j.limits.effort * cfg.effort_scale;
  }
  const LegClosedFormIk::PlanarGeometry& p = m.ik.planar();
  const double cb = std::cos(cfg.min_knee_bend);
  const double ll = p.l1 * p.l1 + p.l2 * p.l2, l12 = 2.0 * p.l1 * p.l2;
  m.reach_max = std::sqrt(ll + l12 * cb);
  m.reach_min = std::sqrt(std::max(0.0, ll - l12 * cb));
  return m;
}

void LegJointModel::Solve(const Vec3& r_SF_S, State* s) const {
  s->reach = ik.CalcReach(r_SF_S);
  const double reach_bound = std::clamp(s->reach.value, reach_min, reach_max);
  s->projected = reach_bound != s->reach.value && !s->reach.radial.isZero();
  const Vec3 target = s->projected ? Vec3(r_SF_S - (s->reach.value - reach_bound) * s->reach.radial) : r_SF_S;
  const bool clamped = ik.Solve(target, &s->q);
  for (int i = 0; i < n; ++i) {
    const double d = s->q[i] - nominal[i];
    if (!(std::abs(d) <= M_PI)) s->q[i] = nominal[i] + std::remainder(d, 2.0 * M_PI);
  }
  kin.CalcJointFrames(s->q, &s->frames);
  kin.CalcFootJacobianFromAxes(s->frames.origin_S, s->frames.axis_S, s->frames.r_SF_S, &s->J);
  const Mat3 J = s->J;
  const double det = J.determinant();
  const double sigma_min_bound = 2.0 * std::abs(det) / std::max(1e-300, J.squaredNorm());
  const bool invertible =
      !clamped && sigma_min_bound >= kMinSingular && (s->frames.r_SF_S - target).norm() <= 1e-6 + kReachedTol;
  s->exact = invertible && !s->projected;
  s->invertible = invertible;
  if (invertible) {
    s->J_inv = J.inverse();
  } else {
    s->J_inv = J.transpose() * (J * J.transpose() + kDamping * kDamping * Mat3::Identity()).inverse();
  }
  s->dq_dr = s->J_inv;
  // P = 1 - w (d|y|/dr at the projected target): with it the KFE row of dq/dr is
  // exactly zero (on the bound the knee angle is fixed); w is the same at r and r'.
  if (s->projected) s->dq_dr -= (s->J_inv * s->reach.radial) * ik.CalcReach(target).d_r;
}

std::vector<LimitRow> SymmetricLimitRows(const Eigen::Vector3d& limit, int n) {
  std::vector<LimitRow> rows;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(limit[i])) continue;
    rows.push_back({i, 1.0, -limit[i]});
    rows.push_back({i, -1.0, -limit[i]});
  }
  return rows;
}

}  // namespace vertebra
