#include "vertebra/solver/dense_check.h"

#include <algorithm>
#include <limits>
#include <optional>
#include <cmath>
#include <sstream>

#include "vertebra/common/euler.h"
#include "vertebra/model/dynamics_residual.h"
#include "vertebra/model/tree_kinematics.h"
#include "vertebra/problem/leg_joint_model.h"
#include "vertebra/problem/leg_swing_torque_constraint.h"

namespace vertebra {
namespace {

using F = DenseFamily;

double Excess(double v, double lo, double hi) { return std::max({0.0, v - hi, lo - v}); }

}  // namespace

const char* JointRatioName(JointRatioKind kind) {
  switch (kind) {
    case JointRatioKind::kLegVelocity: return "leg_velocity";
    case JointRatioKind::kLegTorque: return "leg_torque";
    case JointRatioKind::kTorsoVelocity: return "torso_velocity";
    case JointRatioKind::kTorsoTorque: return "torso_torque";
    case JointRatioKind::kCount: break;
  }
  return "unknown";
}

double DenseTolerance(const ProblemConfig& c, DenseFamily f) { return Dense(f).tolerance(c); }

bool DenseCheck::passed() const {
  for (const DenseFamilyResult& r : families)
    if (!r.passed()) return false;
  return true;
}

DenseFamily DenseCheck::worst() const {
  int worst = 0;
  double ratio = -1.0;
  for (int f = 0; f < kNumDenseFamilies; ++f) {
    const DenseFamilyResult& r = families[f];
    if (!r.present) continue;
    const double q = r.max / r.tolerance;
    if (q > ratio) ratio = q, worst = f;
  }
  return static_cast<DenseFamily>(worst);
}

std::string DenseCheck::WorstMessage() const {
  const DenseFamily f = worst();
  const DenseFamilyResult& r = families[static_cast<int>(f)];
  std::ostringstream os;
  os << "dense check: " << DenseFamilyName(f) << " = " << r.max << " " << DenseFamilyUnit(f) << " at t = "
     << r.worst_time << " s" << (r.worst_before ? " (left-hand limit)" : "") << ", tolerance " << r.tolerance << " "
     << DenseFamilyUnit(f);
  return os.str();
}

std::vector<DenseSample> DenseSampleTimes(const Trajectory& tr, double rate_hz) {
  const double T = tr.duration();
  std::vector<DenseSample> out;
  const long n = std::max(1L, std::lround(T * rate_hz));
  for (long k = 0; k < n; ++k) {
    const double t = CanonicalTime(static_cast<double>(k) / rate_hz);
    if (t >= T) break;
    out.push_back({t, Side::kAfter});
  }
  out.push_back({CanonicalTime(T), Side::kAfter});
  std::vector<double> breaks = tr.base_position().node_times();
  std::array<ContactPhases, kNumFeet> phases;
  for (int i = 0; i < kNumFeet; ++i) phases[i] = tr.phases(i);
  for (double s : PhaseSwitchTimes(phases)) breaks.push_back(s);
  for (double b : breaks) {
    if (!(b > 0.0 && b < T)) continue;
    out.push_back({b, Side::kBefore});
    out.push_back({b, Side::kAfter});
  }
  // Time order, a left-hand limit before the right-hand one; no repeats.
  std::sort(out.begin(), out.end(), [](const DenseSample& a, const DenseSample& b) {
    return a.t != b.t ? a.t < b.t : (a.side == Side::kBefore && b.side == Side::kAfter);
  });
  out.erase(std::unique(out.begin(), out.end(),
                        [](const DenseSample& a, const DenseSample& b) { return a.t == b.t && a.side == b.side; }),
            out.end());
  return out;
}

DenseCheck CheckDense(const PlanningProblem& problem) {
  const Trajectory& tr = problem.trajectory();
  const RobotModel& m = problem.model();
  const ProblemConfig& cfg = problem.config();
  const RigidBodyTree& tree = problem.dynamics_tree();
  const RigidBodyTree& trbd = m.trbd_tree();
  const Terrain& terrain = problem.terrain();
  const double mu = problem.friction_coefficient();
  const double h0 = m.nominal_base_height();
  const int nt = tr.num_torso_joints();

  DenseCheck out;
  out.rate_hz = cfg.dense_rate;
  out.samples = DenseSampleTimes(tr, cfg.dense_rate);
  for (int f = 0; f < kNumDenseFamilies; ++f) {
    out.families[f].present = true;
    out.families[f].tolerance = DenseTolerance(cfg, static_cast<DenseFamily>(f));
  }
  // Torso families exist for the limits the robot gives.
  bool has_limit[3] = {false, false, false};
  for (int j = 0; j < nt; ++j) {
    const JointLimits& l = m.joint(j).limits;
    has_limit[0] |= std::isfinite(l.lower) || std::isfinite(l.upper);
    has_limit[1] |= std::isfinite(l.velocity);
    has_limit[2] |= std::isfinite(l.acceleration);
  }
  out.families[static_cast<int>(F::kTorsoPosition)].present = has_limit[0];
  out.families[static_cast<int>(F::kTorsoVelocity)].present = has_limit[1];
  out.families[static_cast<int>(F::kTorsoAcceleration)].present = has_limit[2];

  // Leg joint families: HAA-HFE-KFE legs, the limits the URDF gives, each family on.
  const JointLimitConfig& jl = cfg.joint_limits;
  std::array<std::optional<LegJointModel>, kNumFeet> legs;
  bool leg_vel = false, leg_tau = false, any_leg = false;
  for (int i = 0; i < kNumFeet; ++i) {
    legs[i] = LegJointModel::Make(m, i, jl);
    if (!legs[i]) continue;
    any_leg = true;
    leg_vel |= legs[i]->velocity.array().isFinite().any();
    leg_tau |= legs[i]->effort.array().isFinite().any();
  }
  out.families[static_cast<int>(F::kLegJointPosition)].present = any_leg && jl.leg_position;
  out.families[static_cast<int>(F::kLegJointVelocity)].present = leg_vel && jl.leg_velocity;
  out.families[static_cast<int>(F::kLegJointTorque)].present = leg_tau && jl.leg_torque;
  std::array<std::optional<LegSwingDynamics>, kNumFeet> swing;
  bool swing_tau = false;
  if (jl.leg_swing_torque)
    for (int i = 0; i < kNumFeet; ++i)
      if (legs[i] && legs[i]->effort.array().isFinite().any()) {
        swing[i] = LegSwingDynamics::Make(m, std::make_shared<const LegJointModel>(*legs[i]));
        swing_tau |= swing[i].has_value();
      }
  out.families[static_cast<int>(F::kLegSwingTorque)].present = swing_tau;
  // Torso joint torque: joints with a finite effort, on the TRBD tree (not in rigid mode).
  std::vector<double> torso_effort(nt, std::numeric_limits<double>::infinity());
  bool torso_tau = false;
  for (int j = 0; j < nt; ++j) {
    torso_effort[j] = m.joint(j).limits.effort * jl.effort_scale;
    torso_tau |= std::isfinite(torso_effort[j]);
  }
  out.families[static_cast<int>(F::kTorsoJointTorque)].present = torso_tau && jl.torso_torque && !cfg.rigid;
  std::vector<Vec6> W(tree.num_bodies(), Vec6::Zero());
  Eigen::VectorXd tau_torso = Eigen::VectorXd::Zero(tree.num_joints());
  LegJointModel::State leg_state;
  auto ratio = [&](JointRatioKind kind, int joint, double value, double limit, double t) {
    if (!std::isfinite(limit) || !(limit > 0.0)) return;
    JointLimitRatio& r = out.joint_ratios[static_cast<int>(kind)];
    const double q = std::abs(value) / limit;
    if (r.present && !(q > r.ratio)) return;
    r = {true, q, value, limit, t, m.joint(joint).name};
  };

  DynamicsData dyn(tree);
  TreeData seg(trbd);
  TrajectorySample s;
  Eigen::VectorXd q_seg = m.nominal_torso_positions();
  const int ns = static_cast<int>(out.samples.size());
  out.values.assign(static_cast<size_t>(ns) * kNumDenseFamilies, 0.0);
  std::array<double, kNumDenseFamilies> sum_sq{};
  const Vec2 fwd = problem.forward_B();

  for (int k = 0; k < ns; ++k) {
    const double t = out.samples[k].t;
    const Side side = out.samples[k].side;
    double* v = &out.values[static_cast<size_t>(k) * kNumDenseFamilies];
    auto worst = [&](F f, double x) { v[static_cast<int>(f)] = std::max(v[static_cast<int>(f)], x); };
    tr.Sample(t, &s, side);

    DynamicsInput in;
    in.theta = s.theta;
    in.theta_d = s.theta_d;
    in.theta_dd = s.theta_dd;
    in.r = s.r;
    in.r_d = s.r_d;
    in.r_dd = s.r_dd;
    in.q = s.q.data();
    in.q_d = s.q_d.data();
    in.q_dd = s.q_dd.data();
    in.num_feet = 0;
    for (int i = 0; i < kNumFeet; ++i) {
      if (!s.contact[i]) continue;
      in.p[in.num_feet] = s.p[i];
      in.f[in.num_feet] = s.f[i];
      ++in.num_feet;
    }
    const Vec6 e = BaseAccelerationError(dyn, CalcDynamicsResidual(tree, in, &dyn, nullptr));
    worst(F::kDynamicsAngular, e.head<3>().norm());
    worst(F::kDynamicsLinear, e.tail<3>().norm());
    if (torso_tau && !cfg.rigid) {
      // CalcDynamicsResidual left V, A and IV of the TRBD tree in dyn.tree.
      std::fill(W.begin(), W.end(), Vec6::Zero());
      const Mat3 R_IB = dyn.R_IB;
      for (int i = 0; i < kNumFeet; ++i) {
        if (!s.contact[i]) continue;
        const Vec3 y = R_IB.transpose() * (s.p[i] - s.r), fB = R_IB.transpose() * s.f[i];
        W[m.leg(i).segment].head<3>() += y.cross(fB);
        W[m.leg(i).segment].tail<3>() += fB;
      }
      Vec6 V_B;
      V_B << dyn.omega_IB_B, dyn.v_IB_B;
      CalcJointTorques(tree, dyn.tree, V_B, &W, tau_torso, nullptr);
      for (int j = 0; j < nt; ++j) {
        worst(F::kTorsoJointTorque, std::max(0.0, std::abs(tau_torso[j]) - torso_effort[j]));
        ratio(JointRatioKind::kTorsoTorque, j, tau_torso[j], torso_effort[j], t);
      }
    }

    if (nt > 0) q_seg = s.q;
    CalcTreePositions(trbd, q_seg, &seg);
    CalcTreeVelocities(trbd, nt > 0 ? Eigen::VectorXd(s.q_d) : Eigen::VectorXd::Zero(trbd.num_joints()), &seg);
    const Mat3 R = RotationFromEulerZyx(s.theta);
    for (int i = 0; i < kNumFeet; ++i) {
      const HeightDerivatives h = terrain.CalcHeightDerivatives(s.p[i].x(), s.p[i].y());
      if (s.contact[i]) {
        const ContactPhases& ph = tr.phases(i);
        const int phase = ph.PhaseAt(t, side);
        Vec3 touch_down;
        tr.foot(i).Evaluate(ph.StartTime(phase), &touch_down, nullptr, nullptr, Side::kAfter);
        worst(F::kStanceSlip, (s.p[i] - touch_down).norm());
        worst(F::kTerrainStance, std::abs(s.p[i].z() - h.h));
        worst(F::kTerrainSlope, std::max(0.0, std::atan(h.grad.norm()) - cfg.max_stance_slope));
        Vec3 nrm;
        Terrain::CalcNormalFromDerivatives(h, &nrm, nullptr);
        const double fn = s.f[i].dot(nrm);
        const double ft = (s.f[i] - fn * nrm).norm();
        worst(F::kUnilateralForce, std::max(0.0, -fn));
        worst(F::kFriction, std::max(0.0, ft - mu * fn));
        worst(F::kMaxNormalForce, std::max(0.0, fn - m.max_normal_force()));
      } else {
        worst(F::kTerrainSwing, std::max(0.0, h.h + cfg.swing_clearance - s.p[i].z()));
      }
      const LegInfo& leg = m.leg(i);
      const Vec3 y = R.transpose() * (s.p[i] - s.r);
      const Vec3 r_SF = seg.R_BS[leg.segment].transpose() * (y - seg.r_BS[leg.segment]);
      const Vec3 d = (r_SF - leg.rom.center).cwiseAbs() - leg.rom.half_extents;
      worst(F::kRangeOfMotion, std::max(0.0, d.maxCoeff()));
      if (const std::optional<LegJointModel>& lm = legs[i]) {
        // The same quantities as the constraint families (foot_in_segment.h).
        const Mat3& R_BS = seg.R_BS[leg.segment];
        const Vec6& VS = seg.V_rel[leg.segment];
        const Vec3 omega = EulerRateToOmegaBody(s.theta) * s.theta_d;
        const Vec3 u = R.transpose() * (s.p_d[i] - s.r_d) - omega.cross(y) - (VS.tail<3>() + VS.head<3>().cross(y));
        const Vec3 v_SF = R_BS.transpose() * u;
        const Vec3 f_S = R_BS.transpose() * (R.transpose() * s.f[i]);
        lm->Solve(r_SF, &leg_state);
        const Vec3 qd = leg_state.J_inv * v_SF;
        const Vec3 tau = -(leg_state.J.transpose() * f_S);
        for (int j = 0; j < 3; ++j) {
          worst(F::kLegJointPosition, Excess(leg_state.q[j], lm->lower[j], lm->upper[j]));
          worst(F::kLegJointVelocity, std::max(0.0, std::abs(qd[j]) - lm->velocity[j]));
          if (s.contact[i]) worst(F::kLegJointTorque, std::max(0.0, std::abs(tau[j]) - lm->effort[j]));
          ratio(JointRatioKind::kLegVelocity, lm->joint[j], qd[j], lm->velocity[j], t);
          if (s.contact[i]) ratio(JointRatioKind::kLegTorque, lm->joint[j], tau[j], lm->effort[j], t);
        }
        worst(F::kLegJointPosition, Excess(leg_state.reach.value, lm->reach_min, lm->reach_max));
        if (!s.contact[i] && swing[i]) {
          const Vec3 tau_swing = swing[i]->CalcFromSample(s, &leg_state);
          for (int j = 0; j < 3; ++j)
            worst(F::kLegSwingTorque, std::max(0.0, std::abs(tau_swing[j]) - lm->effort[j]));
        }
      }
    }
    for (int j = 0; j < nt; ++j) {
      const JointLimits& l = m.joint(j).limits;
      worst(F::kTorsoPosition, Excess(s.q[j], l.lower, l.upper));
      worst(F::kTorsoVelocity, std::max(0.0, std::abs(s.q_d[j]) - l.velocity));
      ratio(JointRatioKind::kTorsoVelocity, j, s.q_d[j], l.velocity, t);
      worst(F::kTorsoAcceleration, std::max(0.0, std::abs(s.q_dd[j]) - l.acceleration));
    }
    const double dz = s.r.z() - terrain.Height(s.r.x(), s.r.y());
    worst(F::kBaseHeight, Excess(dz, cfg.base_height_min * h0, cfg.base_height_max * h0));
    worst(F::kBaseAttitude, std::max(std::abs(s.theta.x()) - cfg.roll_max, std::abs(s.theta.y()) - cfg.pitch_max));
    const double c = std::cos(s.theta.z()), sn = std::sin(s.theta.z());
    const Vec2 u(c * fwd.x() - sn * fwd.y(), sn * fwd.x() + c * fwd.y());
    for (auto [front, hind] : {std::pair<int, int>{kLF, kLH}, {kRF, kRH}})
      worst(F::kFootSeparation, std::max(0.0, cfg.foot_separation_min - u.dot((s.p[front] - s.p[hind]).head<2>())));

    for (int f = 0; f < kNumDenseFamilies; ++f) {
      if (!std::isfinite(v[f])) v[f] = std::numeric_limits<double>::infinity();
      DenseFamilyResult& r = out.families[f];
      sum_sq[f] += v[f] * v[f];
      if (k == 0 || v[f] > r.max) {
        r.max = v[f];
        r.worst_time = t;
        r.worst_before = side == Side::kBefore;
      }
    }
  }
  for (int f = 0; f < kNumDenseFamilies; ++f) out.families[f].rms = std::sqrt(sum_sq[f] / std::max(1, ns));
  for (int f = 0; f < kNumDenseFamilies; ++f)
    if (!out.families[f].present) out.families[f] = DenseFamilyResult{};
  return out;
}

}  // namespace vertebra
