#include "vertebra/problem/gait_cycle.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace vertebra {

double LongestStance(const std::vector<GaitSegment>& cycle) {
  double stance = 0.0;
  for (int f = 0; f < kNumFeet; ++f) {
    double run = 0.0;
    for (int k = 0; k < 2 * static_cast<int>(cycle.size()); ++k) {
      const GaitSegment& seg = cycle[k % cycle.size()];
      run = seg.contact[f] ? run + seg.duration : 0.0;
      stance = std::max(stance, run);
    }
  }
  return stance;
}

double SpeedAdaptiveCycleScale(double stance, double box_length, double speed, double box_fraction) {
  const double f = box_fraction;
  if (speed * stance > f * box_length && stance > 0.0)
    return std::max(kMinCycleScale, f * box_length / (speed * stance));
  return 1.0;
}

double ApplyCycleRule(const ProblemConfig& config, const RobotModel& model, GaitType gait, GaitLibrary* library) {
  if (gait == GaitType::kStand || config.cycle_rule != "speed_adaptive") return 1.0;
  const double stance = LongestStance(library->Cycle(gait));
  double box = std::numeric_limits<double>::infinity();
  for (int f = 0; f < kNumFeet; ++f) box = std::min(box, 2.0 * model.leg(f).rom.half_extents.x());
  const Eigen::Vector2d goal_xy = config.goal_xy ? *config.goal_xy
                                                 : Eigen::Vector2d(config.initial_position.head<2>() +
                                                                   config.distance * Eigen::Vector2d::UnitX());
  const double dist = config.goal_xy ? (goal_xy - config.initial_position.head<2>()).norm() : std::abs(config.distance);
  const double moving = config.duration - 0.5 * (library->initial_stance() + library->final_stance());
  const double v = moving > 0.0 ? dist / moving : 0.0;
  const double scale = SpeedAdaptiveCycleScale(stance, box, v, config.cycle_box_fraction);
  if (scale == 1.0) return 1.0;
  for (const std::string& name : GaitLibrary::DurationNames(gait))
    (void)library->SetDuration(gait, name, library->duration(gait, name) * scale);
  return scale;
}

double FroudeSpeedLimit(double h0) { return std::sqrt(kMaxFroude * 9.81 * h0); }

Status CheckFroudeBound(double distance_xy, double duration, double h0) {
  const double speed = distance_xy / duration;
  const double v_max = FroudeSpeedLimit(h0);
  if (speed > v_max) {
    std::ostringstream os;
    os << "infeasible: the average speed " << speed << " m/s (distance / duration) exceeds " << v_max
       << " m/s, the Froude-number bound sqrt(10 g h) for a nominal base height of " << h0 << " m";
    return FailedPrecondition(os.str());
  }
  return Status::Ok();
}

}  // namespace vertebra
