#include "vertebra/problem/terrain_constraint.h"

#include <cmath>

namespace vertebra {

TerrainStanceConstraint::TerrainStanceConstraint(const Terrain& terrain, Trajectory* traj, int foot, double t)
    : Constraint(ConstraintFamily::kTerrainStance, t, kScale), terrain_(terrain) {
  foot_ = PhaseSample::Make(traj->foot(foot), t, &params_);
  Finalize({RowType::kEquality});
}

bool TerrainStanceConstraint::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  Vec3 pf;
  foot_.Eval(p, &pf, nullptr, nullptr);
  const HeightDerivatives h = terrain_.CalcHeightDerivatives(pf.x(), pf.y());
  residuals[0] = (pf.z() - h.h) / kScale;
  if (jacobians) {
    ZeroJacobians(1, parameter_block_sizes(), jacobians);
    const double J[3] = {-h.grad.x() / kScale, -h.grad.y() / kScale, 1.0 / kScale};
    AddPhaseJacobian(foot_, 1, J, nullptr, nullptr, jacobians);
  }
  return true;
}

TerrainSlopeConstraint::TerrainSlopeConstraint(const Terrain& terrain, double max_slope, Trajectory* traj,
                                               int foot, double t)
    : Constraint(ConstraintFamily::kTerrainSlope, t, kScale), terrain_(terrain), max_slope_(max_slope) {
  foot_ = PhaseSample::Make(traj->foot(foot), t, &params_);
  Finalize({RowType::kInequality});
}

bool TerrainSlopeConstraint::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  Vec3 pf;
  foot_.Eval(p, &pf, nullptr, nullptr);
  const HeightDerivatives h = terrain_.CalcHeightDerivatives(pf.x(), pf.y());
  // |grad h| smoothed at zero so the Jacobian stays finite on flat ground.
  const double g = std::sqrt(h.grad.squaredNorm() + 1e-12);
  residuals[0] = (std::atan(g) - max_slope_) / kScale;
  if (jacobians) {
    ZeroJacobians(1, parameter_block_sizes(), jacobians);
    // d atan(g) / d(x, y) = grad^T hess / (g (1 + g^2)).
    const Eigen::RowVector2d d = h.grad.transpose() * h.hess / (g * (1.0 + g * g) * kScale);
    const double J[3] = {d.x(), d.y(), 0.0};
    AddPhaseJacobian(foot_, 1, J, nullptr, nullptr, jacobians);
  }
  return true;
}

TerrainSwingConstraint::TerrainSwingConstraint(const Terrain& terrain, double clearance, Trajectory* traj,
                                               int foot, double t)
    : Constraint(ConstraintFamily::kTerrainSwing, t, kScale), terrain_(terrain), clearance_(clearance) {
  foot_ = PhaseSample::Make(traj->foot(foot), t, &params_);
  Finalize({RowType::kInequality});
}

bool TerrainSwingConstraint::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  Vec3 pf;
  foot_.Eval(p, &pf, nullptr, nullptr);
  const HeightDerivatives h = terrain_.CalcHeightDerivatives(pf.x(), pf.y());
  residuals[0] = (h.h + clearance_ - pf.z()) / kScale;
  if (jacobians) {
    ZeroJacobians(1, parameter_block_sizes(), jacobians);
    const double J[3] = {h.grad.x() / kScale, h.grad.y() / kScale, -1.0 / kScale};
    AddPhaseJacobian(foot_, 1, J, nullptr, nullptr, jacobians);
  }
  return true;
}

}  // namespace vertebra
