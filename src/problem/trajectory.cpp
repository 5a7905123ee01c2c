#include "vertebra/problem/trajectory.h"

namespace vertebra {

std::vector<double> UniformSampleTimes(double dt, double T) {
  std::vector<double> t;
  for (int k = 0;; ++k) {
    const double tk = k * dt;
    if (tk > T - 1e-9) break;
    t.push_back(tk);
  }
  t.push_back(T);
  return t;
}

Result<std::unique_ptr<Trajectory>> Trajectory::Create(const TrajectoryLayout& layout,
                                                       const std::array<ContactPhases, kNumFeet>& phases) {
  std::unique_ptr<Trajectory> t(new Trajectory());
  t->layout_ = layout;
  t->phases_ = phases;
  auto pos = NodeSpline::Uniform(3, 0.0, layout.duration, layout.base_node_dt);
  if (!pos.ok()) return pos.status().WithContext("base position spline");
  t->base_position_ = std::move(pos).value();
  auto eul = NodeSpline::Uniform(3, 0.0, layout.duration, layout.base_node_dt);
  if (!eul.ok()) return eul.status().WithContext("base orientation spline");
  t->base_euler_ = std::move(eul).value();
  if (layout.num_torso_joints > 0) {
    auto torso = NodeSpline::Uniform(layout.num_torso_joints, 0.0, layout.duration, layout.base_node_dt);
    if (!torso.ok()) return torso.status().WithContext("torso spline");
    t->torso_ = std::move(torso).value();
  }
  for (int i = 0; i < kNumFeet; ++i) {
    auto foot = PhaseSpline::FootPosition(phases[i], layout.swing_pieces);
    if (!foot.ok()) return foot.status().WithContext(std::string("foot ") + FootName(i));
    t->feet_.push_back(std::move(foot).value());
    auto force = PhaseSpline::ContactForce(phases[i], layout.stance_force_pieces);
    if (!force.ok()) return force.status().WithContext(std::string("force ") + FootName(i));
    t->forces_.push_back(std::move(force).value());
  }
  return t;
}

int Trajectory::num_parameters() const {
  int n = 2 * (base_position_->num_nodes() * base_position_->block_size());
  if (torso_) n += torso_->num_nodes() * torso_->block_size();
  for (int i = 0; i < kNumFeet; ++i) n += feet_[i].num_parameters() + forces_[i].num_parameters();
  return n;
}

void Trajectory::Sample(double t, TrajectorySample* s) const {
  s->t = t;
  base_position_->Evaluate(t, s->r, s->r_d, s->r_dd);
  base_euler_->Evaluate(t, s->theta, s->theta_d, s->theta_dd);
  const int nt = layout_.num_torso_joints;
  s->q.resize(nt);
  s->q_d.resize(nt);
  s->q_dd.resize(nt);
  if (torso_) torso_->Evaluate(t, s->q, s->q_d, s->q_dd);
  for (int i = 0; i < kNumFeet; ++i) {
    feet_[i].Evaluate(t, &s->p[i], &s->p_d[i], &s->p_dd[i]);
    forces_[i].Evaluate(t, &s->f[i], nullptr, nullptr);
    s->contact[i] = phases_[i].InContact(phases_[i].PhaseAt(t));
  }
}

}  // namespace vertebra
