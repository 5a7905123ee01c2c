// Evaluation functions are called inside Ceres residuals and must not allocate.
#include <vector>

#include <gtest/gtest.h>

#include "support/allocation_counter.h"
#include "vertebra/splines/node_spline.h"
#include "vertebra/splines/phase_spline.h"

namespace vertebra {
namespace {

TEST(AllocationCounter, CountsAllocations) {
  const long before = test::Allocations();
  auto* v = new std::vector<double>(100);
  EXPECT_GE(test::Allocations() - before, 2);  // the vector and its buffer
  delete v;
}

TEST(SplinesNoAllocation, EvaluateAndLocateDoNotAllocate) {
  auto node = NodeSpline::Uniform(3, 0.0, 2.0, 0.1);
  auto foot = PhaseSpline::FootPosition(ContactPhases{true, {0.4, 0.3, 0.5, 0.3, 0.5}});
  auto force = PhaseSpline::ContactForce(ContactPhases{true, {0.4, 0.3, 0.5, 0.3, 0.5}});
  ASSERT_TRUE(node.ok() && foot.ok() && force.ok());
  node->SetLinear(Vec3(0, 0, 0.5), Vec3(1, 0, 0.5));
  foot->SetConstant(Vec3(0.3, 0.2, 0.0));
  force->SetConstant(Vec3(0.0, 0.0, 100.0));
  Eigen::Vector3d x, xd, xdd;
  double raw[3];
  Eigen::Map<Eigen::Vector3d> mapped(raw);
  double sum = 0.0;
  const long before = test::Allocations();
  for (int i = 0; i <= 100; ++i) {
    const double t = 0.02 * i;
    node->Evaluate(t, x, xd, xdd);
    node->EvaluateValue(t, mapped);
    const NodeSplineLocation loc = node->Locate(t);
    NodeSpline::EvaluateFromBlocks(loc, 3, node->node_block(loc.piece),
                                   node->node_block(loc.piece + 1), mapped, xd, xdd);
    foot->Evaluate(t, &x, &xd, &xdd);
    force->Evaluate(t, &x, nullptr, nullptr);
    const PhaseSplineSample s = force->Locate(t);
    sum += x.sum() + mapped.sum() + s.num_terms;
  }
  EXPECT_EQ(test::Allocations() - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace vertebra
