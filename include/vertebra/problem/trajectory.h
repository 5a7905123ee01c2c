// The decision variables of a plan (section 4-1-1): splines that own their
// parameter blocks (Ceres points into them, so a Trajectory never moves once
// a problem is built; keep it behind a unique_ptr).
//
//   base_position  r_IB(t) [m]           NodeSpline, dim 3, knots: BaseKnotTimes
//   base_euler     theta_IB(t) [rad]     NodeSpline, dim 3, same knots
//   torso          phi_t(t) [rad or m]   NodeSpline, dim n_t, same knots (absent in rigid mode)
//   feet[i]        p_i(t) [m] in I       PhaseSpline (constant in stance)
//   forces[i]      f_i(t) [N] in I       PhaseSpline, piecewise linear on the base knots
//                                        in stance, zero in swing
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "vertebra/common/status.h"
#include "vertebra/common/time_grid.h"
#include "vertebra/model/motion_sample.h"
#include "vertebra/model/robot_model.h"
#include "vertebra/splines/contact_phases.h"
#include "vertebra/splines/node_spline.h"
#include "vertebra/splines/phase_spline.h"

namespace vertebra {

struct TrajectoryLayout {
  double duration = 3.0;
  double base_node_dt = 0.1;  // longest base/torso piece of the default knots [s]
  int num_torso_joints = 0;   // 0 in rigid mode
  int swing_pieces = 2;
  int stance_force_pieces = 3;
  // Base/torso knots [s] when not the default (mesh refinement, a plan read back):
  // strictly increasing from 0 to duration, containing every phase boundary.
  std::vector<double> node_times;
};

// Default knots of the base and torso splines: 0, T and every phase boundary of every
// foot (so the contact set is constant inside each piece), with each interval between
// two consecutive ones split into ceil(length / base_node_dt) equal pieces. Canonical
// times (common/time_grid.h).
std::vector<double> BaseKnotTimes(double duration, double base_node_dt,
                                  const std::array<ContactPhases, kNumFeet>& phases);

// Every phase boundary of every foot strictly inside (0, T), sorted, without repeats.
std::vector<double> PhaseSwitchTimes(const std::array<ContactPhases, kNumFeet>& phases);

// The plan's splines; a SampledMotion (model/motion_sample.h, TrajectorySample).
class Trajectory final : public SampledMotion {
 public:
  static Result<std::unique_ptr<Trajectory>> Create(const TrajectoryLayout& layout,
                                                    const std::array<ContactPhases, kNumFeet>& phases);

  const TrajectoryLayout& layout() const { return layout_; }
  double duration() const override { return layout_.duration; }
  int num_torso_joints() const override { return layout_.num_torso_joints; }

  NodeSpline& base_position() { return *base_position_; }
  NodeSpline& base_euler() { return *base_euler_; }
  NodeSpline* torso() { return torso_ ? &*torso_ : nullptr; }
  PhaseSpline& foot(int i) { return feet_[i]; }
  PhaseSpline& force(int i) { return forces_[i]; }
  const NodeSpline& base_position() const { return *base_position_; }
  const NodeSpline& base_euler() const { return *base_euler_; }
  const NodeSpline* torso() const { return torso_ ? &*torso_ : nullptr; }
  const PhaseSpline& foot(int i) const { return feet_[i]; }
  const PhaseSpline& force(int i) const { return forces_[i]; }
  const ContactPhases& phases(int foot) const { return phases_[foot]; }

  // Number of decision variables.
  int num_parameters() const;

  // Everything at t; at a knot or phase switch `side` picks the piece and phase.
  void Sample(double t, TrajectorySample* out, Side side = Side::kAfter) const override;

 private:
  Trajectory() = default;
  TrajectoryLayout layout_;
  std::array<ContactPhases, kNumFeet> phases_;
  std::optional<NodeSpline> base_position_, base_euler_, torso_;
  std::vector<PhaseSpline> feet_, forces_;
};

}  // namespace vertebra
