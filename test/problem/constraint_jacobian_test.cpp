// Every constraint family and cost: analytic Jacobians against central
// differences at random points of real problems, error per parameter block
// relative to max(1, ||block||_F).
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>

#include <ceres/sized_cost_function.h>

#include "vertebra/problem/augmented_lagrangian.h"
#include "vertebra/problem/costs.h"
#include "vertebra/problem/leg_joint_position_constraint.h"
#include "vertebra/problem/leg_joint_torque_constraint.h"
#include "vertebra/problem/leg_joint_velocity_constraint.h"
#include "vertebra/problem/leg_swing_torque_constraint.h"
#include "vertebra/problem/planning_problem.h"

namespace vertebra {
namespace {

// Small enough for the 2 cm smoothed terrain edges (curvature ~600 1/m).
double kStep = 1e-7;

struct JacobianError {
  double worst = 0.0;
};

// Worst block error of `f` at the given parameter values.
double CheckCostFunction(const ceres::CostFunction& f, std::vector<std::vector<double>>& x) {
  const int nr = f.num_residuals();
  const auto& sizes = f.parameter_block_sizes();
  std::vector<double*> ptr;
  for (auto& b : x) ptr.push_back(b.data());
  std::vector<std::vector<double>> J(sizes.size());
  std::vector<double*> jp;
  for (std::size_t b = 0; b < sizes.size(); ++b) {
    J[b].assign(nr * sizes[b], 0.0);
    jp.push_back(J[b].data());
  }
  std::vector<double> r(nr), rp(nr), rm(nr);
  EXPECT_TRUE(f.Evaluate(ptr.data(), r.data(), jp.data()));
  double worst = 0.0;
  for (std::size_t b = 0; b < sizes.size(); ++b) {
    Eigen::MatrixXd fd(nr, sizes[b]), an(nr, sizes[b]);
    for (int c = 0; c < sizes[b]; ++c) {
      const double h = kStep * std::max(1.0, std::abs(x[b][c]));
      const double keep = x[b][c];
      x[b][c] = keep + h;
      f.Evaluate(ptr.data(), rp.data(), nullptr);
      x[b][c] = keep - h;
      f.Evaluate(ptr.data(), rm.data(), nullptr);
      x[b][c] = keep;
      for (int i = 0; i < nr; ++i) {
        fd(i, c) = (rp[i] - rm[i]) / (2 * h);
        an(i, c) = J[b][i * sizes[b] + c];
      }
    }
    worst = std::max(worst, (fd - an).norm() / std::max(1.0, fd.norm()));
  }
  return worst;
}

// For the leg joint families: whether the foot is inside the leg's workspace.
std::optional<bool> InsideWorkspace(const Constraint& con, std::vector<std::vector<double>>& x) {
  std::vector<double*> ptr;
  for (auto& b : x) ptr.push_back(b.data());
  if (auto* c = dynamic_cast<const LegJointPositionConstraint*>(&con)) return c->InsideWorkspace(ptr.data());
  if (auto* c = dynamic_cast<const LegJointVelocityConstraint*>(&con)) return c->InsideWorkspace(ptr.data());
  if (auto* c = dynamic_cast<const LegJointTorqueConstraint*>(&con)) return c->InsideWorkspace(ptr.data());
  if (auto* c = dynamic_cast<const LegSwingTorqueConstraint*>(&con)) return c->InsideWorkspace(ptr.data());
  return std::nullopt;
}

struct Case {
  const char* name;
  const char* robot;
  const char* gait;
  const char* terrain;
  bool rigid;
  bool hfe_kfe_legs = true;  // three-joint HAA-HFE-KFE legs: the leg joint families exist
  // Registered families this problem has no constraint of (with the reason in the
  // instantiation); every other family of kFamilies must be checked.
  std::vector<ConstraintFamily> absent = {};
};

const std::vector<ConstraintFamily> kTorsoFamilies = {ConstraintFamily::kTorsoPosition, ConstraintFamily::kTorsoVelocity,
                                                      ConstraintFamily::kTorsoAcceleration,
                                                      ConstraintFamily::kTorsoJointTorque};

class ConstraintJacobians : public ::testing::TestWithParam<Case> {};

TEST_P(ConstraintJacobians, MatchCentralDifferences) {
  const Case c = GetParam();
  if (const char* s = std::getenv("VERTEBRA_FD_STEP")) kStep = std::atof(s);
  auto model = LoadRobot(std::string(VERTEBRA_CONFIG_DIR_FOR_TESTS) + "/robots/" + c.robot + ".yaml");
  ASSERT_TRUE(model.ok()) << model.status().message();
  ProblemConfig config;
  config.robot = c.robot;
  config.gait = c.gait;
  config.terrain = c.terrain;
  config.rigid = c.rigid;
  config.duration = 1.6;
  config.distance = 0.8;
  // A reference path, so that the reference-tracking cost is present too.
  config.reference = {{0.5, Vec3(0.2, 0.0, 0.5), std::nullopt}, {1.2, Vec3(0.6, 0.02, 0.5), Vec3(0.0, 0.05, 0.1)}};
  config.joint_limits.leg_position = config.joint_limits.leg_velocity = true;
  config.joint_limits.leg_torque = config.joint_limits.torso_torque = true;
  config.joint_limits.leg_swing_torque = true;
  auto problem = PlanningProblem::Build(*model, config);
  ASSERT_TRUE(problem.ok()) << problem.status().message();
  std::mt19937 rng(17);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::map<ConstraintFamily, double> worst;
  std::map<ConstraintFamily, int> checked, joint_points, joint_inside;
  for (const AugmentedLagrangianResidual* al : (*problem)->constraints()) {
    const Constraint& con = al->constraint();
    // Perturb the current (initial-guess) values: forces by ~10 N, the rest by ~0.05.
    std::vector<std::vector<double>> x;
    for (std::size_t b = 0; b < con.parameters().blocks().size(); ++b) {
      const double* src = con.parameters().blocks()[b];
      std::vector<double> v(src, src + con.parameters().sizes()[b]);
      const bool force = con.family() == ConstraintFamily::kUnilateralForce ||
                         con.family() == ConstraintFamily::kFriction || con.family() == ConstraintFamily::kMaxNormalForce;
      for (double& e : v) e += (force && b == 0 ? 10.0 : 0.05) * noise(rng);
      x.push_back(v);
    }
    // Leg joint families: only where the foot is inside the leg's workspace (the
    // initial guess's swing feet often are not); outside it the IK clamps and
    // the Jacobian is the damped approximation of leg_joint_model.h.
    if (const std::optional<bool> inside = InsideWorkspace(con, x)) {
      ++joint_points[con.family()];
      if (!*inside) continue;
      ++joint_inside[con.family()];
    }
    const double e = CheckCostFunction(con, x);
    worst[con.family()] = std::max(worst[con.family()], e);
    ++checked[con.family()];
    EXPECT_LT(e, 1e-6) << c.name << ": " << FamilyName(con.family()) << " at t = " << con.time();
  }
  for (const auto& [f, e] : worst) RecordProperty(FamilyName(f), std::to_string(e));
  // Every registered family (constraint_families.h) was checked, unless the case says
  // why the problem has none.
  for (const FamilyInfo& fam : kFamilies) {
    const bool expected_absent = std::count(c.absent.begin(), c.absent.end(), fam.family) > 0;
    if (expected_absent)
      EXPECT_EQ(checked[fam.family], 0) << c.name << ": " << fam.name << " is listed as absent but was built";
    else
      EXPECT_GT(checked[fam.family], 0) << c.name << ": registered family " << fam.name << " was not checked";
  }
  // Every robot here has HAA-HFE-KFE legs: the leg joint families exist and most
  // of their points are checked.
  for (ConstraintFamily f : {ConstraintFamily::kLegJointPosition, ConstraintFamily::kLegJointVelocity,
                             ConstraintFamily::kLegJointTorque, ConstraintFamily::kLegSwingTorque}) {
    if (!c.hfe_kfe_legs) {
      EXPECT_EQ(joint_points[f], 0) << c.name;
      continue;
    }
    EXPECT_GT(joint_points[f], 0) << c.name << ": no " << FamilyName(f) << " constraints";
    EXPECT_GT(joint_inside[f], joint_points[f] / 3) << c.name << ": " << FamilyName(f) << ": only "
                                                    << joint_inside[f] << " of " << joint_points[f] << " inside";
  }

  // Costs (every residual block that is not a constraint).
  std::vector<ceres::ResidualBlockId> ids;
  (*problem)->ceres_problem().GetResidualBlocks(&ids);
  int costs = 0;
  std::map<std::string, int> cost_kinds;  // every class of costs.h must be checked
  for (ceres::ResidualBlockId id : ids) {
    const ceres::CostFunction* f = (*problem)->ceres_problem().GetCostFunctionForResidualBlock(id);
    if (dynamic_cast<const AugmentedLagrangianResidual*>(f)) continue;
    if (dynamic_cast<const ForceRateCost*>(f)) ++cost_kinds["ForceRateCost"];
    if (dynamic_cast<const BaseAccelerationCost*>(f)) ++cost_kinds["BaseAccelerationCost"];
    if (dynamic_cast<const ReferenceTrackingCost*>(f)) ++cost_kinds["ReferenceTrackingCost"];
    if (dynamic_cast<const AccelerationJumpCost*>(f)) ++cost_kinds["AccelerationJumpCost"];
    if (dynamic_cast<const SwingFootAccelerationCost*>(f)) ++cost_kinds["SwingFootAccelerationCost"];
    std::vector<double*> blocks;
    (*problem)->ceres_problem().GetParameterBlocksForResidualBlock(id, &blocks);
    std::vector<std::vector<double>> x;
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      std::vector<double> v(blocks[b], blocks[b] + f->parameter_block_sizes()[b]);
      for (double& e : v) e += 0.05 * noise(rng);
      x.push_back(v);
    }
    const double e = CheckCostFunction(*f, x);
    EXPECT_LT(e, 1e-6) << c.name << ": cost residual block " << costs;
    ++costs;
  }
  EXPECT_GT(costs, 0);
  for (const char* kind : {"ForceRateCost", "BaseAccelerationCost", "ReferenceTrackingCost", "AccelerationJumpCost",
                           "SwingFootAccelerationCost"})
    EXPECT_GT(cost_kinds[kind], 0) << c.name << ": no " << kind << " was checked";
}

INSTANTIATE_TEST_SUITE_P(
    Problems, ConstraintJacobians,
    ::testing::Values(Case{"spot_bound_flat", "spot_articulated", "bound", "flat", false},
                      Case{"spot_trot_slope", "spot_articulated", "trot", "slope", false},
                      // Rigid: no torso-joint variables, so no torso families.
                      Case{"spot_rigid_gallop_gap", "spot_articulated", "gallop", "gap", true, true, kTorsoFamilies},
                      // Its legs are not HAA-HFE-KFE: no leg joint families.
                      Case{"sparc_walk_block", "sparc_spined_dog", "walk", "block", false, false,
                           {ConstraintFamily::kLegJointPosition, ConstraintFamily::kLegJointVelocity,
                            ConstraintFamily::kLegJointTorque, ConstraintFamily::kLegSwingTorque}},
                      // ANYmal C has a rigid trunk: no torso joints.
                      Case{"anymal_pace_stairs", "anymal_c", "pace", "stairs", false, true, kTorsoFamilies},
                      Case{"prismatic_bound_flat", "../../test/data/robots/spot_prismatic", "bound", "flat", false}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

// The check catches a wrong Jacobian: an AL residual with a corrupted
// multiplier scale is fine, but a deliberately wrong entry is not.
class WrongJacobian final : public ceres::SizedCostFunction<1, 2> {
 public:
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    r[0] = p[0][0] * p[0][1];
    if (J && J[0]) {
      J[0][0] = p[0][1];
      J[0][1] = 1.01 * p[0][0];  // wrong by 1 %
    }
    return true;
  }
};

TEST(ConstraintJacobianChecker, CatchesAWrongEntry) {
  WrongJacobian f;
  std::vector<std::vector<double>> x = {{3.0, 2.0}};
  EXPECT_GT(CheckCostFunction(f, x), 1e-3);
}

}  // namespace
}  // namespace vertebra
