#include "vertebra/problem/torso_limit_constraint.h"

#include <cmath>

namespace vertebra {
namespace {

constexpr double kScales[3] = {0.1, 1.0, 10.0};
constexpr ConstraintFamily kOrderFamilies[3] = {ConstraintFamily::kTorsoPosition, ConstraintFamily::kTorsoVelocity,
                                           ConstraintFamily::kTorsoAcceleration};

}  // namespace

TorsoLimitConstraint::TorsoLimitConstraint(int order, double scale, Trajectory* traj, double t, Side side)
    : Constraint(kOrderFamilies[order], t, scale), order_(order), n_(traj->num_torso_joints()) {
  torso_ = NodeSample::Make(*traj->torso(), t, &params_, side);
  x_.setZero(n_);
}

std::unique_ptr<TorsoLimitConstraint> TorsoLimitConstraint::Make(const RobotModel& model, int order,
                                                                 Trajectory* traj, double t, Side side) {
  if (traj->torso() == nullptr) return nullptr;
  std::unique_ptr<TorsoLimitConstraint> c(new TorsoLimitConstraint(order, kScales[order], traj, t, side));
  for (int j = 0; j < traj->num_torso_joints(); ++j) {
    const JointLimits& l = model.joint(j).limits;
    double lo, hi;
    if (order == 0) {
      lo = l.lower;
      hi = l.upper;
    } else {
      hi = order == 1 ? l.velocity : l.acceleration;
      lo = -hi;
    }
    if (!std::isfinite(lo) || !std::isfinite(hi)) continue;
    c->joint_.push_back(j);
    c->lower_.push_back(lo);
    c->upper_.push_back(hi);
  }
  if (c->joint_.empty()) return nullptr;
  const int rows = 2 * static_cast<int>(c->joint_.size());
  c->J_.setZero(rows, c->n_);
  c->Finalize(std::vector<RowType>(rows, RowType::kInequality));
  return c;
}

bool TorsoLimitConstraint::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  double* out[3] = {nullptr, nullptr, nullptr};
  out[order_] = x_.data();
  torso_.Eval(p, out[0], out[1], out[2]);
  const double s = 1.0 / scale();
  const int m = static_cast<int>(joint_.size());
  for (int k = 0; k < m; ++k) {
    const double x = x_[joint_[k]];
    residuals[2 * k] = s * (x - upper_[k]);
    residuals[2 * k + 1] = s * (lower_[k] - x);
  }
  if (jacobians == nullptr) return true;
  ZeroJacobians(2 * m, parameter_block_sizes(), jacobians);
  J_.setZero();
  for (int k = 0; k < m; ++k) {
    J_(2 * k, joint_[k]) = s;
    J_(2 * k + 1, joint_[k]) = -s;
  }
  const double* d[3] = {nullptr, nullptr, nullptr};
  d[order_] = J_.data();
  AddNodeJacobian(torso_, 2 * m, d[0], d[1], d[2], jacobians);
  return true;
}

}  // namespace vertebra
