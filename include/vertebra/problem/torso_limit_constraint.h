// Torso joint limits at one time (Eq. 4-2): for derivative order 0, 1 or 2,
//   c = (x - upper) / s <= 0  and  (lower - x) / s <= 0
// per joint with finite limits (velocity and acceleration limits are
// symmetric: lower = -upper). Scale s = 0.1 rad (or m), 1 rad/s, 10 rad/s^2.
#pragma once

#include <vector>

#include "vertebra/model/robot_model.h"
#include "vertebra/problem/constraint.h"
#include "vertebra/problem/trajectory.h"

namespace vertebra {

class TorsoLimitConstraint final : public Constraint {
 public:
  // Returns null when no torso joint has a finite limit of this order.
  static std::unique_ptr<TorsoLimitConstraint> Make(const RobotModel& model, int order, Trajectory* trajectory,
                                                    double t, Side side = Side::kAfter);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  TorsoLimitConstraint(int order, double scale, Trajectory* trajectory, double t, Side side);
  int order_;
  int n_;
  std::vector<int> joint_;            // per row pair: torso joint index
  std::vector<double> lower_, upper_;
  NodeSample torso_;
  mutable Eigen::VectorXd x_;
  mutable Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> J_;
};

}  // namespace vertebra
