#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "vertebra/terrain/analytic_terrains.h"
#include "vertebra/terrain/height_map.h"
#include "vertebra/terrain/smooth_step.h"
#include "vertebra/terrain/terrain_factory.h"

namespace vertebra {
namespace {

const std::string kMound = std::string(VERTEBRA_CONFIG_DIR_FOR_TESTS) + "/terrains/mound.yaml";

std::unique_ptr<Terrain> Make(const std::string& name, TerrainParams p = {}) {
  auto t = MakeTerrain(name, p);
  EXPECT_TRUE(t.ok()) << t.status().message();
  return t.ok() ? std::move(t).value() : nullptr;
}

// Gradient, Hessian, normal and normal Jacobian against central differences at (x, y).
void CheckDerivatives(const Terrain& t, double x, double y) {
  SCOPED_TRACE(t.name() + " at (" + std::to_string(x) + ", " + std::to_string(y) + ")");
  const double h = 1e-6;
  const HeightDerivatives d = t.CalcHeightDerivatives(x, y);
  const HeightDerivatives dxp = t.CalcHeightDerivatives(x + h, y), dxm = t.CalcHeightDerivatives(x - h, y);
  const HeightDerivatives dyp = t.CalcHeightDerivatives(x, y + h), dym = t.CalcHeightDerivatives(x, y - h);
  const Vec2 grad_fd((dxp.h - dxm.h) / (2 * h), (dyp.h - dym.h) / (2 * h));
  EXPECT_LT((grad_fd - d.grad).norm(), 1e-6 * (1.0 + d.grad.norm()));
  Mat2 hess_fd;
  hess_fd.col(0) = (dxp.grad - dxm.grad) / (2 * h);
  hess_fd.col(1) = (dyp.grad - dym.grad) / (2 * h);
  EXPECT_LT((hess_fd - d.hess).norm(), 1e-4 * (1.0 + d.hess.norm()));
  EXPECT_LT((d.hess - d.hess.transpose()).norm(), 1e-12 * (1.0 + d.hess.norm()));

  Vec3 n;
  Mat32 J;
  t.CalcNormal(x, y, &n, &J);
  EXPECT_NEAR(n.norm(), 1.0, 1e-14);
  EXPECT_GT(n.z(), 0.0);
  EXPECT_NEAR(n.dot(Vec3(1.0, 0.0, d.grad.x())), 0.0, 1e-12);  // surface tangents
  EXPECT_NEAR(n.dot(Vec3(0.0, 1.0, d.grad.y())), 0.0, 1e-12);
  EXPECT_LT((n - t.Normal(x, y)).norm(), 1e-15);
  EXPECT_LT((J - t.NormalJacobian(x, y)).norm(), 1e-15);
  Mat32 J_fd;
  J_fd.col(0) = (t.Normal(x + h, y) - t.Normal(x - h, y)) / (2 * h);
  J_fd.col(1) = (t.Normal(x, y + h) - t.Normal(x, y - h)) / (2 * h);
  EXPECT_LT((J_fd - J).norm(), 1e-4 * (1.0 + J.norm()));
}

TEST(Terrain, DerivativesMatchFiniteDifferencesForEveryTerrain) {
  const std::vector<double> xs = {-0.3, 0.5, 0.995, 1.0, 1.004, 1.2, 1.2905, 1.3095, 1.6, 1.9, 2.004, 2.4905, 2.5, 3.1};
  const std::vector<double> ys = {0.0, 0.095, 0.1, -0.105, 0.3, -0.4};
  TerrainParams map_params;
  map_params.file = kMound;
  for (const std::string& name : TerrainNames()) {
    std::unique_ptr<Terrain> t = Make(name, name == "height_map" ? map_params : TerrainParams{});
    ASSERT_TRUE(t);
    EXPECT_EQ(t->name(), name);
    for (double x : xs)
      for (double y : ys) {
        // h'' of a smoothed edge is continuous but has a kink at both ends of the smoothing
        // zone (e.g. x = 1.29 and 1.31 for the gap); the probes avoid those points, where a
        // central difference of the gradient has an O(h) error. Height maps are C1 only:
        // keep their second-derivative probes off the grid lines.
        if (name == "height_map") CheckDerivatives(*t, x + 0.0123, y + 0.0371);
        else CheckDerivatives(*t, x, y);
      }
  }
}

TEST(Terrain, DefaultGeometry) {
  EXPECT_EQ(Make("flat", {{{"height", 0.3}}, "", nullptr})->Height(5.0, -2.0), 0.3);
  const auto block = Make("block");
  EXPECT_EQ(block->Height(0.5, 0.0), 0.0);
  EXPECT_NEAR(block->Height(1.5, 0.0), 0.25, 1e-15);
  EXPECT_NEAR(block->Height(1.0, 0.0), 0.125, 1e-15);  // half way up the smoothed edge
  EXPECT_EQ(block->Height(1.011, 0.0), 0.25);            // edge smoothed over 2 cm only
  EXPECT_EQ(block->Height(3.0, 0.0), 0.0);
  const auto stairs = Make("stairs");
  EXPECT_NEAR(stairs->Height(1.15, 0.0), 0.15, 1e-15);
  EXPECT_NEAR(stairs->Height(1.45, 0.0), 0.30, 1e-15);
  EXPECT_NEAR(stairs->Height(5.0, 0.0), 0.45, 1e-15);
  const auto gap = Make("gap");
  EXPECT_NEAR(gap->Height(1.15, 0.0), -0.5, 1e-15);
  EXPECT_EQ(gap->Height(1.4, 0.0), 0.0);
  const auto slope = Make("slope");
  EXPECT_NEAR(slope->Height(1.5, 0.0), 0.5 * std::tan(0.3), 1e-12);
  EXPECT_NEAR(slope->Gradient(1.5, 0.0).x(), std::tan(0.3), 1e-12);
  EXPECT_NEAR(slope->Height(4.0, 0.0), std::tan(0.3), 1e-12);
  const auto chimney = Make("chimney");
  EXPECT_EQ(chimney->Height(1.5, 0.0), 0.0);
  EXPECT_NEAR(chimney->Height(1.5, 0.3), 0.2 * std::tan(0.7), 1e-12);
  EXPECT_NEAR(chimney->Height(1.5, -0.3), 0.2 * std::tan(0.7), 1e-12);
  EXPECT_EQ(chimney->Height(0.5, 0.3), 0.0);
  const Vec3 n = chimney->Normal(1.5, 0.3);  // wall on the left leans towards -y
  EXPECT_NEAR(n.y(), -std::sin(0.7), 1e-12);
}

TEST(Terrain, SmoothStepIsC2) {
  const double w = 0.02, eps = 1e-9;
  for (double z : {-0.01, 0.01}) {
    const SmoothValue a = SmoothStep(z - eps, w), b = SmoothStep(z + eps, w);
    EXPECT_NEAR(a.v, b.v, 1e-12);
    EXPECT_NEAR(a.d, b.d, 1e-6);
    EXPECT_NEAR(a.dd, b.dd, 1e-5 / (w * w));  // continuous: jump ~ S''' * 2 eps
    const SmoothValue r = SmoothRamp(z - eps, w), s = SmoothRamp(z + eps, w);
    EXPECT_NEAR(r.v, s.v, 1e-8);
    EXPECT_NEAR(r.d, s.d, 1e-8);
    EXPECT_NEAR(r.dd, s.dd, 1e-5);
  }
  EXPECT_NEAR(SmoothRamp(0.01, w).v, 0.01, 1e-15);
}

TEST(Terrain, FrictionIsOptional) {
  EXPECT_FALSE(Make("flat")->friction_coefficient().has_value());
  const auto t = Make("gap", {{{"friction_coefficient", 0.6}}, "", nullptr});
  ASSERT_TRUE(t->friction_coefficient().has_value());
  EXPECT_EQ(*t->friction_coefficient(), 0.6);
  TerrainParams p;
  p.file = kMound;
  EXPECT_EQ(*Make("height_map", p)->friction_coefficient(), 0.7);  // from the file
  p.values["friction_coefficient"] = 0.4;
  EXPECT_EQ(*Make("height_map", p)->friction_coefficient(), 0.4);  // caller overrides
}

TEST(HeightMap, LoadsTheExampleFile) {
  auto t = HeightMapTerrain::LoadFile(kMound);
  ASSERT_TRUE(t.ok()) << t.status().message();
  EXPECT_EQ((*t)->cols(), 31);
  EXPECT_EQ((*t)->rows(), 13);
  EXPECT_NEAR((*t)->Height(1.2, 0.0), 0.12, 1e-12);  // a sample: interpolates exactly
  EXPECT_EQ((*t)->Height(-5.0, 0.0), 0.0);           // clamped outside
}

TEST(HeightMap, ReproducesAPlaneAndIsC1) {
  std::vector<double> h;
  const int rows = 4, cols = 5;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) h.push_back(0.1 + 0.2 * (0.5 * i) - 0.3 * (0.5 * j));
  auto plane = HeightMapTerrain::Create(0.0, 0.0, 0.5, rows, cols, h);
  ASSERT_TRUE(plane.ok()) << plane.status().message();
  for (double x : {0.1, 0.77, 1.5, 1.93})
    for (double y : {0.2, 0.5, 1.31}) {
      EXPECT_NEAR((*plane)->Height(x, y), 0.1 + 0.2 * x - 0.3 * y, 1e-12);
      EXPECT_LT(((*plane)->Gradient(x, y) - Vec2(0.2, -0.3)).norm(), 1e-12);
    }
  // A bumpy map: gradient continuous across the grid lines x = 0.5 and y = 1.0.
  for (int k = 0; k < rows * cols; ++k) h[k] = std::sin(1.7 * k) * 0.1;
  auto bumpy = HeightMapTerrain::Create(0.0, 0.0, 0.5, rows, cols, h);
  ASSERT_TRUE(bumpy.ok());
  const double eps = 1e-9;
  EXPECT_LT(((*bumpy)->Gradient(0.5 - eps, 0.3) - (*bumpy)->Gradient(0.5 + eps, 0.3)).norm(), 1e-6);
  EXPECT_LT(((*bumpy)->Gradient(0.8, 1.0 - eps) - (*bumpy)->Gradient(0.8, 1.0 + eps)).norm(), 1e-6);
  EXPECT_NEAR((*bumpy)->Height(1.0, 1.0), h[2 * cols + 2], 1e-14);
  CheckDerivatives(**bumpy, 0.61, 0.87);
}

TEST(HeightMap, BadInputNamesTheField) {
  auto wrong_row = HeightMapTerrain::ParseYaml(
      "origin: [0, 0]\nresolution: 0.1\nheights:\n  - [0, 0, 0]\n  - [0, 0]\n", "map.yaml");
  ASSERT_FALSE(wrong_row.ok());
  EXPECT_NE(wrong_row.status().message().find("map.yaml: heights[1]"), std::string::npos)
      << wrong_row.status().message();
  auto nan = HeightMapTerrain::ParseYaml(
      "origin: [0, 0]\nresolution: 0.1\nheights:\n  - [0, .nan]\n  - [0, 0]\n", "map.yaml");
  ASSERT_FALSE(nan.ok());
  EXPECT_NE(nan.status().message().find("heights[0][1]"), std::string::npos) << nan.status().message();
  auto res = HeightMapTerrain::ParseYaml("origin: [0, 0]\nresolution: -1\nheights: [[0, 0], [0, 0]]\n", "m");
  ASSERT_FALSE(res.ok());
  EXPECT_NE(res.status().message().find("resolution"), std::string::npos);
  auto small = HeightMapTerrain::ParseYaml("origin: [0, 0]\nresolution: 1\nheights: [[0, 0]]\n", "m");
  ASSERT_FALSE(small.ok());
  EXPECT_NE(small.status().message().find("heights"), std::string::npos);
  auto unknown = HeightMapTerrain::ParseYaml("origin: [0, 0]\nresolutoin: 1\nheights: [[0, 0]]\n", "m");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.status().message().find("resolutoin"), std::string::npos);
  auto garbage = HeightMapTerrain::ParseYaml("origin: [0, 0\n", "m");
  EXPECT_FALSE(garbage.ok());

  // Unreadable and malformed files through the factory.
  TerrainParams p;
  p.file = "/nonexistent/dir/map.yaml";
  auto missing = MakeTerrain("height_map", p);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
  EXPECT_NE(missing.status().message().find("/nonexistent/dir/map.yaml"), std::string::npos);
  const std::string bad = testing::TempDir() + "/vertebra_bad_map.yaml";
  std::ofstream(bad) << "origin: [0, 0]\nresolution: 0.1\nheights: [[0, 0, 1], [0, x, 0]]\n";
  p.file = bad;
  auto malformed = MakeTerrain("height_map", p);
  ASSERT_FALSE(malformed.ok());
  EXPECT_NE(malformed.status().message().find("heights[1][1]"), std::string::npos)
      << malformed.status().message();
  EXPECT_FALSE(MakeTerrain("height_map").ok());  // no file given
}

TEST(TerrainFactory, BadInputNamesTheField) {
  auto unknown = MakeTerrain("lava");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.status().message().find("'lava'"), std::string::npos);
  EXPECT_NE(unknown.status().message().find("stairs"), std::string::npos);  // lists the choices

  auto nan = MakeTerrain("gap", {{{"width", std::nan("")}}, "", nullptr});
  ASSERT_FALSE(nan.ok());
  EXPECT_NE(nan.status().message().find("'width'"), std::string::npos) << nan.status().message();

  auto field = MakeTerrain("block", {{{"heigth", 0.2}}, "", nullptr});
  ASSERT_FALSE(field.ok());
  EXPECT_NE(field.status().message().find("'heigth'"), std::string::npos);

  auto negative = MakeTerrain("gap", {{{"depth", -0.1}}, "", nullptr});
  ASSERT_FALSE(negative.ok());
  EXPECT_NE(negative.status().message().find("'depth'"), std::string::npos);

  auto steps = MakeTerrain("stairs", {{{"num_steps", 2.5}}, "", nullptr});
  ASSERT_FALSE(steps.ok());
  EXPECT_NE(steps.status().message().find("'num_steps'"), std::string::npos);

  auto narrow = MakeTerrain("gap", {{{"width", 0.01}}, "", nullptr});
  ASSERT_FALSE(narrow.ok());
  EXPECT_NE(narrow.status().message().find("'width'"), std::string::npos);

  auto steep = MakeTerrain("slope", {{{"angle", 2.0}}, "", nullptr});
  ASSERT_FALSE(steep.ok());
  EXPECT_NE(steep.status().message().find("'angle'"), std::string::npos);

  auto mu = MakeTerrain("flat", {{{"friction_coefficient", 0.0}}, "", nullptr});
  ASSERT_FALSE(mu.ok());
  EXPECT_NE(mu.status().message().find("friction_coefficient"), std::string::npos);

  auto file = MakeTerrain("flat", {{}, kMound, nullptr});
  EXPECT_FALSE(file.ok());

  auto custom = MakeTerrain("stairs", {{{"num_steps", 5}, {"step_height", 0.1}}, "", nullptr});
  ASSERT_TRUE(custom.ok());
  EXPECT_NEAR((*custom)->Height(10.0, 0.0), 0.5, 1e-12);
}

}  // namespace
}  // namespace vertebra
