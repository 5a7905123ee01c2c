// Optional costs (residuals, weight applied inside):
//  - ForceRateCost: w * (f_b - f_a) / (dt m g) [1/s], the slope of one linear force
//    piece between nodes a and b.
//  - BaseAccelerationCost: w * (rdd / g, thetadd * h_nom / g) at one time.
//  - ReferenceTrackingCost: (w_p (r - r_ref), w_theta (theta - theta_ref)) at
//    one time: the "smoother" use, a rough path from another planner made
//    dynamically consistent.
#pragma once

#include <optional>

#include "vertebra/problem/spline_access.h"
#include "vertebra/problem/trajectory.h"

#include <ceres/cost_function.h>
#include <ceres/sized_cost_function.h>

namespace vertebra {

class ForceRateCost final : public ceres::SizedCostFunction<3, 3, 3> {
 public:
  // Two consecutive linear force nodes [f (3)] of one stance, dt [s] apart.
  ForceRateCost(double weight, double robot_weight, double dt) : k_(weight / (robot_weight * dt)) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  double k_;
};

class BaseAccelerationCost final : public ceres::CostFunction {
 public:
  BaseAccelerationCost(double weight, double nominal_height, Trajectory* trajectory, double t);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  const ParameterList& parameters() const { return params_; }

 private:
  double k_lin_, k_ang_;
  ParameterList params_;
  NodeSample pos_, eul_;
};

class ReferenceTrackingCost final : public ceres::CostFunction {
 public:
  ReferenceTrackingCost(double position_weight, double orientation_weight, const Vec3& r_ref,
                        const std::optional<Vec3>& theta_ref, Trajectory* trajectory, double t);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  const ParameterList& parameters() const { return params_; }

 private:
  double w_p_, w_th_;
  Vec3 r_ref_;
  std::optional<Vec3> theta_ref_;
  ParameterList params_;
  NodeSample pos_, eul_;
};

}  // namespace vertebra

namespace vertebra {

// w * (xdd(t+) - xdd(t-)) at an interior node of a NodeSpline: the jump of
// the second derivative that cubic Hermite pieces allow at their nodes.
// `scale` converts the unit of xdd to a dimensionless one.
class AccelerationJumpCost final : public ceres::CostFunction {
 public:
  AccelerationJumpCost(double weight, double scale, NodeSpline* spline, int node);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  const ParameterList& parameters() const { return params_; }

 private:
  double k_;
  ParameterList params_;
  NodeSample left_, right_;
};

}  // namespace vertebra

namespace vertebra {

// w * pdd / g for a swing foot at one time: keeps swing paths smooth between
// the times their constraints are checked.
class SwingFootAccelerationCost final : public ceres::CostFunction {
 public:
  SwingFootAccelerationCost(double weight, Trajectory* trajectory, int foot, double t);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  const ParameterList& parameters() const { return params_; }

 private:
  double k_;
  ParameterList params_;
  PhaseSample foot_;
};

}  // namespace vertebra
