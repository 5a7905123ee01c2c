#include "vertebra/solver/dense_check.h"

#include <algorithm>
#include <cmath>

#include "vertebra/common/euler.h"
#include "vertebra/model/dynamics_residual.h"
#include "vertebra/model/tree_kinematics.h"

namespace vertebra {

DenseCheck CheckBetweenPoints(const PlanningProblem& problem, double rate_hz) {
  const Trajectory& tr = problem.trajectory();
  const RobotModel& m = problem.model();
  const RigidBodyTree& tree = problem.dynamics_tree();
  const RigidBodyTree& trbd = m.trbd_tree();
  const double mu = problem.friction_coefficient();
  DynamicsData dyn(tree);
  TreeData seg(trbd);
  DenseCheck out;
  out.rate_hz = rate_hz;
  out.normal_force_min = std::numeric_limits<double>::infinity();
  out.friction_excess_max = -std::numeric_limits<double>::infinity();
  const double T = tr.duration();
  const int n = std::max(1, static_cast<int>(std::round(T * rate_hz)));
  double sum_lin = 0.0, sum_ang = 0.0;
  TrajectorySample s;
  Eigen::VectorXd q_seg = m.nominal_torso_positions();
  for (int k = 0; k <= n; ++k) {
    const double t = std::min(T, k / rate_hz);
    tr.Sample(t, &s);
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
    const double ang = e.head<3>().norm(), lin = e.tail<3>().norm();
    out.dynamics_angular_max = std::max(out.dynamics_angular_max, ang);
    out.dynamics_linear_max = std::max(out.dynamics_linear_max, lin);
    sum_ang += ang * ang;
    sum_lin += lin * lin;

    if (s.q.size() > 0) q_seg = s.q;
    CalcTreePositions(trbd, q_seg, &seg);
    const Mat3 R = RotationFromEulerZyx(s.theta);
    for (int i = 0; i < kNumFeet; ++i) {
      const HeightDerivatives h = problem.terrain().CalcHeightDerivatives(s.p[i].x(), s.p[i].y());
      if (s.contact[i]) {
        out.stance_height_error_max = std::max(out.stance_height_error_max, std::abs(s.p[i].z() - h.h));
        Vec3 nrm;
        Terrain::CalcNormalFromDerivatives(h, &nrm, nullptr);
        const double fn = s.f[i].dot(nrm);
        const double ft = (s.f[i] - fn * nrm).norm();
        out.normal_force_min = std::min(out.normal_force_min, fn);
        out.friction_excess_max = std::max(out.friction_excess_max, ft - mu * fn);
      } else {
        out.terrain_penetration_max = std::max(out.terrain_penetration_max, h.h - s.p[i].z());
      }
      const LegInfo& leg = m.leg(i);
      const Vec3 y = R.transpose() * (s.p[i] - s.r);
      const Vec3 r_SF = seg.R_BS[leg.segment].transpose() * (y - seg.r_BS[leg.segment]);
      const Vec3 d = (r_SF - leg.rom.center).cwiseAbs() - leg.rom.half_extents;
      out.range_of_motion_max = std::max(out.range_of_motion_max, d.maxCoeff());
    }
    ++out.samples;
  }
  out.dynamics_angular_rms = std::sqrt(sum_ang / out.samples);
  out.dynamics_linear_rms = std::sqrt(sum_lin / out.samples);
  out.range_of_motion_max = std::max(0.0, out.range_of_motion_max);
  if (!std::isfinite(out.normal_force_min)) out.normal_force_min = 0.0;
  if (!std::isfinite(out.friction_excess_max)) out.friction_excess_max = 0.0;
  return out;
}

}  // namespace vertebra
