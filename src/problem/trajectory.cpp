#include "vertebra/problem/trajectory.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace vertebra {

std::vector<double> PhaseSwitchTimes(const std::array<ContactPhases, kNumFeet>& phases) {
  std::vector<double> t;
  for (const ContactPhases& ph : phases)
    for (int k = 1; k < ph.num_phases(); ++k) t.push_back(ph.StartTime(k));
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  return t;
}

std::vector<double> BaseKnotTimes(double T, double dt, const std::array<ContactPhases, kNumFeet>& phases) {
  std::vector<double> fixed = {0.0};
  for (double s : PhaseSwitchTimes(phases))
    if (s > 0.0 && s < T) fixed.push_back(s);
  fixed.push_back(CanonicalTime(T));
  std::vector<double> knots;
  for (size_t i = 0; i + 1 < fixed.size(); ++i) {
    const double a = fixed[i], b = fixed[i + 1];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a) / dt - 1e-9)));
    knots.push_back(a);
    for (int j = 1; j < n; ++j) knots.push_back(CanonicalTime(a + (b - a) * j / n));
  }
  knots.push_back(fixed.back());
  return knots;
}

Result<std::unique_ptr<Trajectory>> Trajectory::Create(const TrajectoryLayout& layout,
                                                       const std::array<ContactPhases, kNumFeet>& phases) {
  std::unique_ptr<Trajectory> t(new Trajectory());
  t->layout_ = layout;
  t->phases_ = phases;
  if (!std::isfinite(layout.duration) || !(layout.duration > 0.0))
    return InvalidArgument("trajectory layout: duration must be finite and > 0");
  if (!std::isfinite(layout.base_node_dt) || !(layout.base_node_dt > 0.0))
    return InvalidArgument("trajectory layout: base_node_dt must be finite and > 0");
  std::vector<double> knots = layout.node_times;
  if (knots.empty()) {
    knots = BaseKnotTimes(layout.duration, layout.base_node_dt, phases);
  } else {
    for (double& k : knots) k = CanonicalTime(k);
    std::ostringstream err;
    err.precision(17);
    if (knots.size() < 2 || knots.front() != 0.0 || knots.back() != CanonicalTime(layout.duration))
      err << "node_times must run from 0 to the duration " << layout.duration << " s";
    for (double s : PhaseSwitchTimes(phases))
      if (err.str().empty() && s < layout.duration && !std::binary_search(knots.begin(), knots.end(), s))
        err << "node_times must contain every phase switch; " << s << " s is missing";
    if (!err.str().empty()) return InvalidArgument("trajectory layout: " + err.str());
  }
  t->layout_.node_times = knots;
  auto pos = NodeSpline::FromNodeTimes(3, knots);
  if (!pos.ok()) return pos.status().WithContext("base position spline");
  t->base_position_ = std::move(pos).value();
  auto eul = NodeSpline::FromNodeTimes(3, knots);
  if (!eul.ok()) return eul.status().WithContext("base orientation spline");
  t->base_euler_ = std::move(eul).value();
  if (layout.num_torso_joints > 0) {
    auto torso = NodeSpline::FromNodeTimes(layout.num_torso_joints, knots);
    if (!torso.ok()) return torso.status().WithContext("torso spline");
    t->torso_ = std::move(torso).value();
  }
  for (int i = 0; i < kNumFeet; ++i) {
    auto foot = PhaseSpline::FootPosition(phases[i], layout.swing_pieces);
    if (!foot.ok()) return foot.status().WithContext(std::string("foot ") + FootName(i));
    t->feet_.push_back(std::move(foot).value());
    auto force = PhaseSpline::LinearContactForce(phases[i], knots);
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

void Trajectory::Sample(double t, TrajectorySample* s, Side side) const {
  s->t = t;
  base_position_->Evaluate(t, s->r, s->r_d, s->r_dd, side);
  base_euler_->Evaluate(t, s->theta, s->theta_d, s->theta_dd, side);
  const int nt = layout_.num_torso_joints;
  s->q.resize(nt);
  s->q_d.resize(nt);
  s->q_dd.resize(nt);
  if (torso_) torso_->Evaluate(t, s->q, s->q_d, s->q_dd, side);
  for (int i = 0; i < kNumFeet; ++i) {
    feet_[i].Evaluate(t, &s->p[i], &s->p_d[i], &s->p_dd[i], side);
    forces_[i].Evaluate(t, &s->f[i], nullptr, nullptr, side);
    s->contact[i] = phases_[i].InContact(phases_[i].PhaseAt(t, side));
  }
}

}  // namespace vertebra
