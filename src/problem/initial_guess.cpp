#include "vertebra/problem/initial_guess.h"

#include <algorithm>
#include <cmath>

#include "vertebra/model/dynamics_residual.h"
#include "vertebra/model/kinematics.h"
#include "vertebra/problem/planning_problem.h"

namespace vertebra {
namespace {

constexpr double kInside = 1e-6;  // [s] sample offset into a phase

}  // namespace

Vec3 GuessBasePosition(const InitialGuessInputs& in, double t, Vec3* velocity) {
  const ProblemConfig& config = *in.config;
  const GaitSchedule* schedule = in.schedule;
  const Terrain* terrain = in.terrain;
  const RobotModel* model = in.model;
  const Vec3& start = in.start;
  const Vec3& goal = in.goal;
  const double T = config.duration;
  double ta = T / 2, tb = T / 2;
  if (schedule->gait() != GaitType::kStand) {
    ta = std::min(T / 2, schedule->phases(0).durations.front());
    tb = std::min(T / 2, schedule->phases(0).durations.back());
  }
  const double D = 1.0;  // progress from 0 to 1
  const double vc = D / (T - ta / 2 - tb / 2);
  double s, sd;
  if (t < ta) {
    s = vc * t * t / (2 * ta);
    sd = vc * t / ta;
  } else if (t > T - tb) {
    s = D - vc * (T - t) * (T - t) / (2 * tb);
    sd = vc * (T - t) / tb;
  } else {
    s = vc * (t - ta / 2);
    sd = vc;
  }
  Vec3 r = start + s * (goal - start);
  r.z() = terrain->Height(r.x(), r.y()) + model->nominal_base_height();
  if (velocity) {
    *velocity = sd * (goal - start);
    const Vec2 g = terrain->Gradient(r.x(), r.y());
    velocity->z() = g.dot(velocity->head<2>());
  }
  return r;
}

void SetInitialGuess(const InitialGuessInputs& in, Trajectory* trajectory) {
  Trajectory& tr = *trajectory;
  const RobotModel& m = *in.model;
  const ProblemConfig& config = *in.config;
  const GaitSchedule* schedule = in.schedule;
  const Terrain* terrain = in.terrain;
  const Vec3& start = in.start;
  const Vec3& goal = in.goal;
  const double heading = in.heading;
  const Eigen::Vector2d& forward_B = in.forward_B;
  const double T = config.duration;
  NodeSpline& pos = tr.base_position();
  NodeSpline& eul = tr.base_euler();
  for (int k = 0; k < pos.num_nodes(); ++k) {
    const double t = pos.node_time(k);
    Vec3 v;
    const Vec3 r = GuessBasePosition(in, t, &v);
    if (k == 0) v = config.initial_velocity;
    if (k == pos.num_nodes() - 1 && config.final_at_rest) v.setZero();
    pos.SetNode(k, k == 0 ? start : (k == pos.num_nodes() - 1 ? goal : r), v);
    const double yaw = (k == eul.num_nodes() - 1 && config.goal_yaw) ? *config.goal_yaw : heading;
    eul.SetNode(k, Vec3(0.0, 0.0, yaw), Vec3::Zero());
  }
  if (NodeSpline* torso = tr.torso()) {
    const Eigen::VectorXd q0 = m.nominal_torso_positions();
    for (int k = 0; k < torso->num_nodes(); ++k) torso->SetNode(k, q0, Eigen::VectorXd::Zero(q0.size()));
  }
  // Footholds under the guessed base.
  KinematicsData kin(m);
  CalcForwardKinematics(m, Vec3::Zero(), Vec3::Zero(), m.nominal_joint_positions(), &kin);
  const Mat3 Rz = Eigen::AngleAxisd(heading, Vec3::UnitZ()).toRotationMatrix();
  const double lift = kSwingLiftFraction * m.nominal_base_height();
  for (int i = 0; i < kNumFeet; ++i) {
    const Vec3 r_BF = FootPositionInBase(m, kin, i);
    const ContactPhases& ph = tr.phases(i);
    auto foothold = [&](int phase) {
      // The first stance is where the robot stands at t = 0.
      const double tm = phase == 0 ? 0.0 : ph.StartTime(phase) + 0.5 * ph.durations[phase];
      const Vec3 base = GuessBasePosition(in, tm, nullptr);
      Vec3 p = base + Rz * r_BF;
      // Avoid walls and pits: the nearest point along the heading where the
      // ground is flat enough and within reach of the nominal foot height.
      const Vec3 along = Rz * Vec3(forward_B.x(), forward_B.y(), 0.0);
      const double ground = base.z() - m.nominal_base_height();
      auto acceptable = [&](const Vec3& q) {
        const HeightDerivatives h = terrain->CalcHeightDerivatives(q.x(), q.y());
        return std::atan(h.grad.norm()) < 0.5 * config.max_stance_slope &&
               std::abs(h.h - ground) < m.leg(i).rom.half_extents.z();
      };
      for (int step = 0; step <= kFootholdSearchSteps; ++step) {
        const double d = kFootholdSearchStep * ((step + 1) / 2) * (step % 2 == 0 ? 1.0 : -1.0);
        if (acceptable(p + d * along)) {
          p += d * along;
          break;
        }
      }
      p.z() = terrain->Height(p.x(), p.y());
      return p;
    };
    tr.foot(i).SetFromFunction([&](double t, Vec3* value, Vec3* rate) {
      const int k = ph.PhaseAt(t);
      if (ph.InContact(k)) {
        *value = foothold(k);
        rate->setZero();
        return;
      }
      const double t0 = ph.StartTime(k), t1 = t0 + ph.durations[k];
      const Vec3 a = k > 0 ? foothold(k - 1) : (k + 1 < ph.num_phases() ? foothold(k + 1) : Vec3::Zero());
      const Vec3 b = k + 1 < ph.num_phases() ? foothold(k + 1) : a;
      const double s = std::clamp((t - t0) / (t1 - t0), 0.0, 1.0);
      *value = a + s * (b - a);
      value->z() += lift * 4 * s * (1 - s);
      *rate = (b - a) / (t1 - t0);
      rate->z() += lift * 4 * (1 - 2 * s) / (t1 - t0);
    });
    const double weight = m.total_mass() * kGravity;
    tr.force(i).SetFromFunction([&](double t, Vec3* value, Vec3* rate) {
      int n = 0;
      for (int j = 0; j < kNumFeet; ++j) n += schedule->ContactAt(j, std::min(t + kInside, T)) ? 1 : 0;
      *value = Vec3(0, 0, n > 0 ? weight / n : 0.0);
      rate->setZero();
    });
    if (config.continuous_forces)
      for (int b = 0; b < tr.force(i).num_blocks(); ++b)
        if (IsZeroForceNode(tr.force(i), b)) Eigen::Map<Vec3>(tr.force(i).block(b)).setZero();
  }
}

}  // namespace vertebra
