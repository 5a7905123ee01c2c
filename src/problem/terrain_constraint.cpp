#include "vertebra/problem/terrain_constraint.h"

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
