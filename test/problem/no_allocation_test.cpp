// Residual evaluation is the hottest path of a solve; constraint and cost
// headers promise it does not allocate. Evaluate (values and Jacobians) of
// every constraint family, through the augmented-Lagrangian wrapper as Ceres
// calls it, and of every cost, on real problems (URDFs from config/robots),
// counting every heap allocation of this thread.
#include <gtest/gtest.h>

#include <set>
#include <typeinfo>
#include <vector>

#include "support/allocation_counter.h"
#include "vertebra/problem/augmented_lagrangian.h"
#include "vertebra/problem/planning_problem.h"

namespace vertebra {
namespace {

using test::AllocationCounter;

TEST(ProblemNoAllocation, CounterSeesAllocations) {
  long n = 0;
  {
    AllocationCounter c;
    auto* v = new std::vector<double>(10);
    Eigen::VectorXd x(40);
    x.setOnes();
    n = c.count();
    delete v;
  }
  EXPECT_GE(n, 3);
}

// Buffers for one residual block, allocated before the counting window.
struct Buffers {
  std::vector<double> residuals;
  std::vector<std::vector<double>> jacobians;
  std::vector<double*> jacobian_ptrs;
  explicit Buffers(const ceres::CostFunction& f) : residuals(f.num_residuals()) {
    for (int size : f.parameter_block_sizes()) jacobians.emplace_back(f.num_residuals() * size);
    for (auto& j : jacobians) jacobian_ptrs.push_back(j.data());
  }
};

TEST(ProblemNoAllocation, EvaluateOfEveryFamilyAndCostDoesNotAllocate) {
  struct Case {
    const char* robot;
    const char* gait;
    const char* terrain;
  };
  std::set<ConstraintFamily> families;
  int costs = 0;
  for (const Case& k : {Case{"spot_articulated", "trot", "slope"}, Case{"sparc_spined_dog", "bound", "block"},
                        Case{"spot_articulated", "gallop", "height_map"}}) {
    auto model = LoadRobot(std::string(VERTEBRA_CONFIG_DIR_FOR_TESTS) + "/robots/" + k.robot + ".yaml");
    ASSERT_TRUE(model.ok()) << model.status().message();
    ProblemConfig config;
    config.gait = k.gait;
    config.terrain = k.terrain;
    if (config.terrain == "height_map")
      config.terrain_params.file = std::string(VERTEBRA_CONFIG_DIR_FOR_TESTS) + "/terrains/mound.yaml";
    config.duration = 1.6;
    config.distance = 0.6;
    config.reference = {{0.8, Vec3(0.3, 0.0, 0.5), Vec3(0.0, 0.0, 0.0)}};
    // The joint-space families are off by default; on here so that they are evaluated too.
    config.joint_limits.leg_position = config.joint_limits.leg_velocity = true;
    config.joint_limits.leg_torque = config.joint_limits.torso_torque = true;
    config.joint_limits.leg_swing_torque = true;
    auto problem = PlanningProblem::Build(*model, config);
    ASSERT_TRUE(problem.ok()) << problem.status().message();
    ceres::Problem& cp = (*problem)->ceres_problem();
    std::vector<ceres::ResidualBlockId> ids;
    cp.GetResidualBlocks(&ids);
    for (ceres::ResidualBlockId id : ids) {
      const ceres::CostFunction* f = cp.GetCostFunctionForResidualBlock(id);
      std::vector<double*> blocks;
      cp.GetParameterBlocksForResidualBlock(id, &blocks);
      Buffers b(*f);
      const auto* al = dynamic_cast<const AugmentedLagrangianResidual*>(f);
      // The constraint's own rows (the wrapper may hand Ceres fewer slots).
      Buffers own(al ? static_cast<const ceres::CostFunction&>(al->constraint()) : *f);
      long n = 0;
      bool ok = true;
      {
        AllocationCounter c;
        ok = f->Evaluate(blocks.data(), b.residuals.data(), b.jacobian_ptrs.data()) &&
             f->Evaluate(blocks.data(), b.residuals.data(), nullptr);
        if (al) ok = ok && al->constraint().Evaluate(blocks.data(), own.residuals.data(), own.jacobian_ptrs.data());
        n = c.count();
      }
      EXPECT_TRUE(ok);
      if (al) {
        families.insert(al->constraint().family());
        EXPECT_EQ(n, 0) << k.robot << " " << k.gait << ": " << FamilyName(al->constraint().family()) << " at t = "
                        << al->constraint().time();
      } else {
        ++costs;
        EXPECT_EQ(n, 0) << k.robot << " " << k.gait << ": cost " << typeid(*f).name();
      }
    }
  }
  // Every family was evaluated.
  for (int f = 0; f < kNumConstraintFamilies; ++f)
    EXPECT_TRUE(families.count(static_cast<ConstraintFamily>(f)))
        << FamilyName(static_cast<ConstraintFamily>(f)) << " was not in any of the problems";
  EXPECT_GT(costs, 0);
}

}  // namespace
}  // namespace vertebra
