// Every shipped problem file (config/problems/*.yaml) loads, validates and
// builds a planning problem for its robot (no solve: that is the job of
// test/solver/solve_integration_test.cpp and test/cli/solve_cli.sh).
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "vertebra/problem/gait.h"
#include "vertebra/problem/planning_problem.h"
#include "vertebra/problem/problem_config.h"
#include "vertebra/terrain/terrain_factory.h"

namespace vertebra {
namespace {

std::vector<std::string> ProblemFiles() {
  std::vector<std::string> files;
  const std::filesystem::path dir = std::filesystem::path(VERTEBRA_CONFIG_DIR_FOR_TESTS) / "problems";
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() == ".yaml" && name != "gaits.yaml") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(ProblemFiles, EveryGaitAndTerrainHasAFile) {
  const std::filesystem::path dir = std::filesystem::path(VERTEBRA_CONFIG_DIR_FOR_TESTS) / "problems";
  // The names the planner accepts, not a copy of them: a new gait or terrain needs a file.
  ASSERT_GE(AllGaits().size(), 7u);
  for (GaitType g : AllGaits())
    EXPECT_TRUE(std::filesystem::exists(dir / (std::string(GaitName(g)) + ".yaml"))) << GaitName(g);
  ASSERT_GE(TerrainNames().size(), 7u);
  for (const std::string& t : TerrainNames())
    EXPECT_TRUE(std::filesystem::exists(dir / ("terrain_" + t + ".yaml"))) << t;
  EXPECT_TRUE(std::filesystem::exists(dir / "README.md"));
}

TEST(ProblemFiles, EveryFileLoadsAndBuilds) {
  const std::vector<std::string> files = ProblemFiles();
  ASSERT_GE(files.size(), 14u);
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    ProblemConfig c;
    const Status s = LoadProblemFile(f, &c);
    ASSERT_TRUE(s.ok()) << s.message();
    auto model = LoadRobot(c.robot);
    ASSERT_TRUE(model.ok()) << model.status().message();
    auto p = PlanningProblem::Build(*model, c);
    ASSERT_TRUE(p.ok()) << p.status().message();
    EXPECT_GT((*p)->num_parameters(), 0);
    // Terrain files name their terrain; gait files run on flat ground.
    const std::string stem = std::filesystem::path(f).stem().string();
    if (stem.rfind("terrain_", 0) == 0) {
      EXPECT_EQ(c.terrain, stem.substr(8));
    } else {
      EXPECT_EQ(c.gait, stem);
      EXPECT_EQ(c.terrain, "flat");
    }
  }
}

}  // namespace
}  // namespace vertebra
