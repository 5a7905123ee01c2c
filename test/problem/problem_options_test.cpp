// The option table (problem_options.h) drives the loader, validation, the
// YAML emitter, the plan.json echo and the docs: checks that each of them
// covers every option, and that the docs table is the generated one.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "support/every_option.h"
#include "vertebra/job/plan_job.h"

namespace vertebra {
namespace {

using test::EveryOptionChanged;

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(ProblemOptions, TableIsWellFormed) {
  std::set<std::string> paths;
  for (const OptionInfo& o : ProblemOptions()) {
    EXPECT_TRUE(paths.insert(o.path).second) << "path given twice: " << o.path;
    EXPECT_GT(std::string(o.doc).size(), 5u) << o.path << " has no doc line";
    // Every path must be a mapping path, never below a leaf of another option.
    for (const std::string& other : paths)
      EXPECT_NE(std::string(o.path).rfind(other + ".", 0), 0u) << o.path << " lies below option " << other;
  }
  for (const std::string& k : StructuredProblemKeys()) EXPECT_EQ(paths.count(k), 0u) << k;
  // A default-constructed config passes its own bounds.
  EXPECT_TRUE(ProblemConfig{}.Validate().ok()) << ProblemConfig{}.Validate().message();
}

// config/problems/README.md lists exactly the table's options, with their
// types, units, defaults and bounds. VERTEBRA_UPDATE_DOCS=1 rewrites it.
TEST(ProblemOptions, ReadmeTableIsTheGeneratedOne) {
  const std::string path = std::string(VERTEBRA_CONFIG_DIR_FOR_TESTS) + "/problems/README.md";
  const std::string begin = "<!-- options table: generated from include/vertebra/problem/problem_options.h -->\n";
  const std::string end = "<!-- end of options table -->";
  std::string text = ReadText(path);
  const size_t a = text.find(begin), b = text.find(end);
  ASSERT_NE(a, std::string::npos) << path << " lacks the line " << begin;
  ASSERT_NE(b, std::string::npos) << path << " lacks the line " << end;
  const std::string have = text.substr(a + begin.size(), b - a - begin.size());
  const std::string want = OptionsMarkdownTable();
  if (have != want && std::getenv("VERTEBRA_UPDATE_DOCS")) {
    text.replace(a + begin.size(), b - a - begin.size(), want);
    std::ofstream(path, std::ios::binary) << text;
    GTEST_SKIP() << "rewrote " << path;
  }
  EXPECT_EQ(have, want) << "the options table in " << path
                        << " is out of date; run this test with VERTEBRA_UPDATE_DOCS=1, or paste:\n"
                        << want;
  for (const OptionInfo& o : ProblemOptions()) EXPECT_TRUE(Contains(have, "| `" + std::string(o.path) + "` |"));
}

TEST(ProblemOptions, EveryOptionHasANonDefaultTestValue) {
  ProblemConfig c;
  Status s = EveryOptionChanged(&c);
  ASSERT_TRUE(s.ok()) << s.message();
  for (const std::string& p : test::OptionsAtDefault(c)) {
    const bool local_only = p == "gaits_file";
    EXPECT_TRUE(local_only) << "option " << p << " is still at its default in test/support/every_option.h";
  }
}

// config -> YAML -> config keeps every option and structured key, bit for bit
// (compared through the plan.json echo, which writes every option).
TEST(ProblemOptions, YamlEmitterRoundTripsEveryOption) {
  ProblemConfig c;
  ASSERT_TRUE(EveryOptionChanged(&c).ok());
  c.initial_position.x() = 0.1 + 0.2;  // not a short decimal: 0.30000000000000004
  auto grid = std::make_shared<HeightMapGrid>();
  grid->origin_x = -1.0 / 3.0, grid->origin_y = 2.0, grid->resolution = 0.05, grid->rows = 2, grid->cols = 3;
  grid->heights = {0.0, 1e-17, -0.25, 1.0 / 7.0, 3.0, 5e-300};
  ProblemConfig h = c;
  h.terrain = "height_map";
  h.terrain_params = {};
  h.terrain_params.values["friction_coefficient"] = 0.9;
  h.terrain_params.grid = grid;
  for (const ProblemConfig& in : {c, h, ProblemConfig{}}) {
    const std::string yaml = ProblemConfigToYaml(in);
    ProblemConfig out;
    Status s = ParseProblemYaml(yaml, "emitted", &out);
    ASSERT_TRUE(s.ok()) << s.message() << "\n" << yaml;
    EXPECT_EQ(ProblemConfigToJson(out).dump(), ProblemConfigToJson(in).dump()) << yaml;
  }
  // Every option appears in the emitted text and in the echo.
  const std::string yaml = ProblemConfigToYaml(c);
  const nlohmann::json echo = ProblemConfigToJson(c);
  for (const OptionInfo& o : ProblemOptions()) {
    if (test::IsLocalOnly(o)) continue;
    std::string pointer = "/" + std::string(o.path);
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    EXPECT_TRUE(echo.contains(nlohmann::json::json_pointer(pointer))) << o.path;
    const std::string leaf = std::string(o.path).substr(std::string(o.path).rfind('.') + 1);
    EXPECT_TRUE(Contains(yaml, leaf + ":")) << o.path << "\n" << yaml;
  }
}

// Every bounded option: a value outside its bounds is refused, naming the field.
TEST(ProblemOptions, ValidationRefusesOutOfBoundsValuesNamingTheField) {
  using K = OptionBounds::Kind;
  int checked = 0;
  for (const OptionInfo& o : ProblemOptions()) {
    const OptionBounds& b = o.bounds;
    std::vector<double> bad;
    switch (b.kind) {
      case K::kPositive: bad = {0.0, -1.0, std::nan("")}; if (!std::isinf(b.hi)) bad.push_back(b.hi * 2); break;
      case K::kAtLeast: bad = {b.lo / 2, -1.0, std::nan("")}; break;
      case K::kWithin: bad = {b.hi * 2, -b.hi * 2, INFINITY}; break;
      case K::kRange: bad = {b.lo - 1, b.hi + 1}; break;
      default: break;
    }
    std::vector<std::string> bad_strings;
    if (b.kind == K::kName) bad_strings = {"", std::string(limits::kMaxNameLength + 1, 'a')};
    if (b.kind == K::kOneOf) bad_strings = {"nonsense"};
    for (double v : bad) {
      ProblemConfig c;
      bool set = true;
      VisitOption(
          o, c, [&](auto& field) {
            using T = std::decay_t<decltype(field)>;
            if constexpr (std::is_same_v<T, double> || std::is_same_v<T, std::optional<double>>) field = v;
            else if constexpr (std::is_same_v<T, int>) field = static_cast<int>(v);
            else if constexpr (std::is_same_v<T, Vec3>) field = Vec3(0.0, v, 0.0);
            else set = false;
          });
      if (!set || (IsIntegerOption(o) && !std::isfinite(v))) continue;
      const Status s = c.Validate();
      EXPECT_FALSE(s.ok()) << o.path << " = " << v;
      EXPECT_TRUE(Contains(s.message(), "field '" + std::string(o.path) + "': ")) << s.message();
      ++checked;
    }
    for (const std::string& v : bad_strings) {
      ProblemConfig c;
      VisitOption(o, c, [&](auto& field) {
        if constexpr (std::is_same_v<std::decay_t<decltype(field)>, std::string>) field = v;
      });
      const Status s = c.Validate();
      EXPECT_FALSE(s.ok()) << o.path << " = '" << v << "'";
      EXPECT_TRUE(Contains(s.message(), "field '" + std::string(o.path) + "': ")) << s.message();
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(ProblemOptions, LoaderMessagesNameTheField) {
  const std::pair<const char*, const char*> cases[] = {
      {"discretization: {dynamics_dt: 0.0001}", "problem.yaml: field 'discretization.dynamics_dt': must be at least 0.001 s"},
      {"discretization: {swing_pieces: 1.5}", "field 'discretization.swing_pieces': expected an integer"},
      {"solver: {sparse_library: mkl}", "field 'solver.sparse_library': must be 'eigen' or 'suite_sparse', got 'mkl'"},
      {"solver: {max_tme: 3}", "field 'solver.max_tme': unknown key (expected one of: tolerance,"},
      {"solver: 3", "field 'solver': expected a mapping"},
      {"speed: 3", "field 'speed': unknown key (expected one of: schema_version, description, robot,"},
      {"dense_check: {tolerance: {forse: 1}}", "field 'dense_check.tolerance.forse': unknown key"},
      {"bounds: {roll_max: 1.5}", "field 'bounds.roll_max': must be below 1.5 rad, got 1.5"},
      {"final_at_rest: maybe", "field 'final_at_rest': expected true or false"},
      {"initial: {velocity: [1, 2]}", "field 'initial.velocity': expected 3 numbers, got 2"},
      {"goal: {x: 2000}", "field 'goal.x': must be within [-1000, 1000] m"},
      {"discretization: {rom_dt: 5}", "field 'discretization.rom_dt': must not exceed the duration (3 s), got 5"},
      {"terrain: {name: height_map, grid: {origin: [0], resolution: 1, heights: [[0]]}}", "field 'terrain.grid.origin'"},
  };
  for (const auto& [text, message] : cases) {
    ProblemConfig c;
    const Status s = ParseProblemYaml(text, "problem.yaml", &c);
    EXPECT_FALSE(s.ok()) << text;
    EXPECT_TRUE(Contains(s.message(), message)) << text << "\n  got: " << s.message() << "\n  expected: " << message;
  }
}

}  // namespace
}  // namespace vertebra
