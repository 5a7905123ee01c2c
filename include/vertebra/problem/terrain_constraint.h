// Terrain contact (Eq. 4-2):
//  - TerrainStanceConstraint: a stance foot is on the terrain,
//      c = (p_z - h(p_x, p_y)) / 0.01 m = 0, one row per stance phase.
//  - TerrainSwingConstraint: a swing foot stays above the terrain at sampled
//    times (not only at nodes),  c = (h(p_x, p_y) + clearance - p_z) / 0.01 m <= 0.
//  - TerrainSlopeConstraint: a stance foot stands where the ground is no
//    steeper than alpha_max (not on the walls of a gap or a step),
//      c = (atan |grad h(p_x, p_y)| - alpha_max) / 0.1 rad <= 0.
#pragma once

#include "vertebra/problem/constraint.h"
#include "vertebra/problem/trajectory.h"
#include "vertebra/terrain/terrain.h"

namespace vertebra {

class TerrainStanceConstraint final : public Constraint {
 public:
  static constexpr double kScale = 0.01;  // [m] per residual unit
  // `t` is any time inside the stance phase.
  TerrainStanceConstraint(const Terrain& terrain, Trajectory* trajectory, int foot, double t);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  const Terrain& terrain_;
  PhaseSample foot_;
};

class TerrainSlopeConstraint final : public Constraint {
 public:
  static constexpr double kScale = 0.1;  // [rad]
  TerrainSlopeConstraint(const Terrain& terrain, double max_slope, Trajectory* trajectory, int foot, double t);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  const Terrain& terrain_;
  double max_slope_;
  PhaseSample foot_;
};

class TerrainSwingConstraint final : public Constraint {
 public:
  static constexpr double kScale = 0.01;
  TerrainSwingConstraint(const Terrain& terrain, double clearance, Trajectory* trajectory, int foot, double t);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  const Terrain& terrain_;
  double clearance_;
  PhaseSample foot_;
};

}  // namespace vertebra
