// Terrain queries are called inside Ceres residuals and must not allocate.
#include <vector>

#include <gtest/gtest.h>

#include "support/allocation_counter.h"
#include "vertebra/terrain/terrain_factory.h"

namespace vertebra {
namespace {

TEST(AllocationCounter, CountsAllocations) {
  const long before = test::Allocations();
  auto* v = new std::vector<double>(100);
  EXPECT_GE(test::Allocations() - before, 2);  // the vector and its buffer
  delete v;
}

TEST(TerrainNoAllocation, QueriesDoNotAllocate) {
  TerrainParams map;
  map.file = std::string(VERTEBRA_CONFIG_DIR_FOR_TESTS) + "/terrains/mound.yaml";
  for (const std::string& name : TerrainNames()) {
    auto t = MakeTerrain(name, name == "height_map" ? map : TerrainParams{});
    ASSERT_TRUE(t.ok()) << t.status().message();
    const Terrain& terrain = **t;
    double sum = 0.0;
    const long before = test::Allocations();
    for (int i = 0; i < 100; ++i) {
      const double x = -0.5 + 0.035 * i, y = -0.3 + 0.006 * i;
      const HeightDerivatives d = terrain.CalcHeightDerivatives(x, y);
      Vec3 n;
      Mat32 J;
      terrain.CalcNormal(x, y, &n, &J);
      sum += d.h + n.sum() + J.sum() + terrain.Height(x, y) + terrain.Gradient(x, y).sum();
    }
    EXPECT_EQ(test::Allocations() - before, 0) << name;
    EXPECT_TRUE(std::isfinite(sum));
  }
}

}  // namespace
}  // namespace vertebra
