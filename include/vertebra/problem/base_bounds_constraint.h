// Bounds that keep a feasible plan sensible (issue: "feasible never means absurd"):
//  - BaseHeightConstraint: h_min <= z - h(x, y) <= h_max for the base origin,
//    c = (h_min - dz, dz - h_max) / 0.01 m <= 0.
//  - BaseAttitudeConstraint: |roll| <= roll_max, |pitch| <= pitch_max,
//    c = (roll - rmax, -roll - rmax, pitch - pmax, -pitch - pmax) / 0.1 rad <= 0.
#pragma once

#include "vertebra/problem/constraint.h"
#include "vertebra/problem/trajectory.h"
#include "vertebra/terrain/terrain.h"

namespace vertebra {

class BaseHeightConstraint final : public Constraint {
 public:
  static constexpr double kScale = 0.01;
  BaseHeightConstraint(const Terrain& terrain, double h_min, double h_max, Trajectory* trajectory, double t);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  const Terrain& terrain_;
  double h_min_, h_max_;
  NodeSample pos_;
};

class BaseAttitudeConstraint final : public Constraint {
 public:
  static constexpr double kScale = 0.1;
  BaseAttitudeConstraint(double roll_max, double pitch_max, Trajectory* trajectory, double t);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  double roll_max_, pitch_max_;
  NodeSample eul_;
};

}  // namespace vertebra
