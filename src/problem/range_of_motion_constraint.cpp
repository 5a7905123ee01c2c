#include "vertebra/problem/range_of_motion_constraint.h"

namespace vertebra {

using Row63 = Eigen::Matrix<double, 6, 3, Eigen::RowMajor>;

RangeOfMotionConstraint::RangeOfMotionConstraint(const RobotModel& model, int foot, Trajectory* traj, double t)
    : Constraint(ConstraintFamily::kRangeOfMotion, t, kScale),
      box_(model.leg(foot).rom),
      kin_(model, foot, traj, t, &params_) {
  Finalize(std::vector<RowType>(6, RowType::kInequality));
}

bool RangeOfMotionConstraint::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  kin_.Evaluate(p, jacobians != nullptr);
  const Vec3 d = kin_.r_SF_S() - box_.center;
  const double s = 1.0 / kScale;
  for (int i = 0; i < 3; ++i) {
    residuals[i] = s * (d[i] - box_.half_extents[i]);
    residuals[3 + i] = s * (-d[i] - box_.half_extents[i]);
  }
  if (jacobians == nullptr) return true;
  ZeroJacobians(6, parameter_block_sizes(), jacobians);
  // dc = s [I; -I] d r_SF.
  Row63 D;
  D.topRows<3>() = s * Mat3::Identity();
  D.bottomRows<3>() = -s * Mat3::Identity();
  kin_.AddJacobian(6, D.data(), nullptr, nullptr, jacobians);
  return true;
}

}  // namespace vertebra
