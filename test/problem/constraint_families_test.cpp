// The constraint-family registry (constraint_families.h): the docs table is the
// generated one, names are unique, and every family a problem builds is in it.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "vertebra/problem/constraint_families.h"

namespace vertebra {
namespace {

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// include/vertebra/io/schemas.md lists exactly the registered families and dense
// metrics. VERTEBRA_UPDATE_DOCS=1 rewrites it.
TEST(ConstraintFamilies, SchemasTableIsTheGeneratedOne) {
  const std::string path = std::string(VERTEBRA_CONFIG_DIR_FOR_TESTS) + "/../include/vertebra/io/schemas.md";
  const std::string begin = "<!-- families table: generated from include/vertebra/problem/constraint_families.h -->\n";
  const std::string end = "<!-- end of families table -->";
  std::string text = ReadText(path);
  const size_t a = text.find(begin), b = text.find(end);
  ASSERT_NE(a, std::string::npos) << path << " lacks the line " << begin;
  ASSERT_NE(b, std::string::npos) << path << " lacks the line " << end;
  const std::string have = text.substr(a + begin.size(), b - a - begin.size());
  const std::string want = FamiliesMarkdownTable();
  if (have != want && std::getenv("VERTEBRA_UPDATE_DOCS")) {
    text.replace(a + begin.size(), b - a - begin.size(), want);
    std::ofstream(path, std::ios::binary) << text;
    GTEST_SKIP() << "rewrote " << path;
  }
  EXPECT_EQ(have, want) << "the families table in " << path
                        << " is out of date; run this test with VERTEBRA_UPDATE_DOCS=1, or paste:\n"
                        << want;
  for (const FamilyInfo& f : kFamilies) EXPECT_NE(have.find("| `" + std::string(f.name) + "` |"), std::string::npos);
  for (const DenseFamilyInfo& d : kDenseFamilies)
    EXPECT_NE(have.find("| `" + std::string(d.name) + "` |"), std::string::npos);
}

TEST(ConstraintFamilies, NamesAreUniqueAndEveryDenseMetricChecksAFamily) {
  std::set<std::string> names, dense_names, dense_used;
  for (const FamilyInfo& f : kFamilies) {
    EXPECT_TRUE(names.insert(f.name).second) << f.name;
    EXPECT_NE(std::string(f.unit), "");
    EXPECT_NE(std::string(f.violation), "");
    EXPECT_NE(f.dense[0], kNoDense) << f.name << " has no dense metric";
    for (DenseFamily d : f.dense) {
      if (d != kNoDense) {
        EXPECT_TRUE(dense_used.insert(DenseFamilyName(d)).second) << DenseFamilyName(d);
      }
    }
  }
  for (const DenseFamilyInfo& d : kDenseFamilies) {
    EXPECT_TRUE(dense_names.insert(d.name).second) << d.name;
    EXPECT_TRUE(dense_used.count(d.name)) << "dense metric " << d.name << " re-checks no family";
    EXPECT_GT(d.tolerance(ProblemConfig{}), 0.0) << d.name;
  }
  // Every family is on by default, the joint_limits ones through their switches
  // (a problem file can turn each off), except leg_swing_torque (joint_limit_config.h:
  // on, three shipped problems do not plan); the registry agrees with the switches.
  const JointLimitConfig jl;
  EXPECT_TRUE(jl.leg_position && jl.leg_velocity && jl.leg_torque && jl.torso_torque);
  EXPECT_FALSE(jl.leg_swing_torque);
  for (const FamilyInfo& f : kFamilies)
    EXPECT_EQ(f.on_by_default, f.family != ConstraintFamily::kLegSwingTorque) << f.name;
}

}  // namespace
}  // namespace vertebra
