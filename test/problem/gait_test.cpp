#include "vertebra/problem/gait.h"

#include "vertebra/splines/phase_spline.h"

#include <cmath>

#include <gtest/gtest.h>

namespace vertebra {
namespace {

const std::string kGaitsYaml = std::string(VERTEBRA_CONFIG_DIR_FOR_TESTS) + "/problems/gaits.yaml";

GaitSchedule Make(GaitType g, double T, const GaitLibrary& lib = GaitLibrary::Defaults()) {
  auto s = GaitSchedule::Generate(g, T, lib);
  EXPECT_TRUE(s.ok()) << s.status().message();
  return std::move(s).value();
}

// Samples ContactAt on a fine grid that avoids exact phase boundaries.
template <typename F>
void ForSamples(const GaitSchedule& s, F f) {
  const int n = 2000;
  for (int i = 0; i < n; ++i) f(s.total_duration() * (i + 0.5) / n);
}

TEST(Gait, NamesRoundTrip) {
  ASSERT_EQ(AllGaits().size(), 7u);
  for (GaitType g : AllGaits()) {
    auto parsed = GaitTypeFromName(GaitName(g));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, g);
  }
  auto bad = GaitTypeFromName("canter");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("'canter'"), std::string::npos);
  EXPECT_NE(bad.status().message().find("gallop"), std::string::npos);
}

TEST(Gait, EveryGaitSumsToTAndStartsAndEndsInStance) {
  for (GaitType g : AllGaits()) {
    for (double T : {1.0, 2.0, 2.7, 3.33, 6.1}) {
      SCOPED_TRACE(std::string(GaitName(g)) + " T=" + std::to_string(T));
      const GaitSchedule s = Make(g, T);
      for (int foot = 0; foot < kNumFeet; ++foot) {
        const ContactPhases& p = s.phases(foot);
        EXPECT_TRUE(p.first_in_contact);
        EXPECT_TRUE(p.InContact(p.num_phases() - 1));  // ends in stance
        EXPECT_NEAR(p.TotalDuration(), T, 1e-12);
        for (double d : p.durations) EXPECT_GT(d, 1e-6);
        EXPECT_TRUE(p.Validate("phases").ok());
        EXPECT_TRUE(s.ContactAt(foot, 0.0));
        EXPECT_TRUE(s.ContactAt(foot, T));
      }
      if (g == GaitType::kStand) {
        EXPECT_EQ(s.phases(kLF).num_phases(), 1);
      } else {
        const double lib_stance = 0.3;
        EXPECT_GE(s.phases(kLF).durations.front(), lib_stance - 1e-12);
        EXPECT_GE(s.num_cycles(), 1);
        EXPECT_NEAR(s.num_cycles() * s.cycle_duration(), T - 0.6, 1e-12);
      }
    }
  }
}

TEST(Gait, SchedulesFeedThePhaseSplines) {
  for (GaitType g : AllGaits()) {
    const GaitSchedule s = Make(g, 2.4);
    for (int foot = 0; foot < kNumFeet; ++foot) {
      auto p = PhaseSpline::FootPosition(s.phases(foot));
      auto f = PhaseSpline::ContactForce(s.phases(foot));
      ASSERT_TRUE(p.ok() && f.ok()) << GaitName(g);
      EXPECT_NEAR(p->total_duration(), 2.4, 1e-12);
      EXPECT_EQ(p->Locate(1.234).contact, s.ContactAt(foot, 1.234));
      EXPECT_EQ(f->Locate(1.234).contact, s.ContactAt(foot, 1.234));
    }
  }
}

TEST(Gait, CycleCountRule) {
  // trot nominal cycle 0.7 s; stance 0.3 + 0.3.
  EXPECT_EQ(Make(GaitType::kTrot, 2.7).num_cycles(), 3);
  EXPECT_NEAR(Make(GaitType::kTrot, 2.7).cycle_duration(), 0.7, 1e-12);
  EXPECT_EQ(Make(GaitType::kTrot, 2.8).num_cycles(), 3);       // round(2.2 / 0.7) = 3
  EXPECT_NEAR(Make(GaitType::kTrot, 2.8).cycle_duration(), 2.2 / 3, 1e-12);
  EXPECT_EQ(Make(GaitType::kTrot, 0.7).num_cycles(), 1);       // at least one cycle
  // Trot: each foot swings once per cycle -> 2 n + 1 phases.
  const GaitSchedule s = Make(GaitType::kTrot, 2.7);
  for (int foot = 0; foot < kNumFeet; ++foot) EXPECT_EQ(s.phases(foot).num_phases(), 7);
  EXPECT_NEAR(s.phases(kLF).durations[1], 0.3, 1e-12);  // unscaled swing
  EXPECT_NEAR(s.phases(kRF).durations[0], 0.3 + 0.3 + 0.05, 1e-12);
}

// Feet a and b have the same contact state at every sample.
bool InPhase(const GaitSchedule& s, int a, int b) {
  bool same = true;
  ForSamples(s, [&](double t) { same = same && s.ContactAt(a, t) == s.ContactAt(b, t); });
  return same;
}

TEST(Gait, FootPairings) {
  const double T = 3.0;
  const GaitSchedule trot = Make(GaitType::kTrot, T);
  EXPECT_TRUE(InPhase(trot, kLF, kRH));
  EXPECT_TRUE(InPhase(trot, kRF, kLH));
  EXPECT_FALSE(InPhase(trot, kLF, kRF));
  const GaitSchedule pace = Make(GaitType::kPace, T);
  EXPECT_TRUE(InPhase(pace, kLF, kLH));
  EXPECT_TRUE(InPhase(pace, kRF, kRH));
  EXPECT_FALSE(InPhase(pace, kLF, kRF));
  const GaitSchedule bound = Make(GaitType::kBound, T);
  EXPECT_TRUE(InPhase(bound, kLF, kRF));
  EXPECT_TRUE(InPhase(bound, kLH, kRH));
  EXPECT_FALSE(InPhase(bound, kLF, kLH));
  const GaitSchedule pronk = Make(GaitType::kPronk, T);
  EXPECT_TRUE(InPhase(pronk, kLF, kRF));
  EXPECT_TRUE(InPhase(pronk, kLF, kLH));
  EXPECT_TRUE(InPhase(pronk, kLF, kRH));
  bool flight = false;
  ForSamples(pronk, [&](double t) { flight = flight || !pronk.ContactAt(kLF, t); });
  EXPECT_TRUE(flight);
  const GaitSchedule stand = Make(GaitType::kStand, T);
  ForSamples(stand, [&](double t) {
    for (int f = 0; f < kNumFeet; ++f) EXPECT_TRUE(stand.ContactAt(f, t));
  });
}

TEST(Gait, WalkLiftsOneFootAtATimeInLateralSequence) {
  const GaitSchedule walk = Make(GaitType::kWalk, 3.0);
  ForSamples(walk, [&](double t) {
    int up = 0;
    for (int f = 0; f < kNumFeet; ++f) up += walk.ContactAt(f, t) ? 0 : 1;
    EXPECT_LE(up, 1) << t;
  });
  // Lift-off order in the first cycle: LH, LF, RH, RF.
  std::array<double, kNumFeet> liftoff;
  for (int f = 0; f < kNumFeet; ++f) liftoff[f] = walk.phases(f).StartTime(1);
  EXPECT_LT(liftoff[kLH], liftoff[kLF]);
  EXPECT_LT(liftoff[kLF], liftoff[kRH]);
  EXPECT_LT(liftoff[kRH], liftoff[kRF]);
  for (int f = 0; f < kNumFeet; ++f)
    EXPECT_EQ(walk.phases(f).num_phases(), 2 * walk.num_cycles() + 1);
}

TEST(Gait, GallopHasFlightAndStaggeredFootfalls) {
  const GaitSchedule g = Make(GaitType::kGallop, 3.0);
  bool flight = false, single = false;
  ForSamples(g, [&](double t) {
    if (t < 0.3 || t > 2.7) return;  // inside the cycles
    int down = 0;
    for (int f = 0; f < kNumFeet; ++f) down += g.ContactAt(f, t) ? 1 : 0;
    EXPECT_LE(down, 2) << t;
    flight = flight || down == 0;
    single = single || down == 1;
  });
  EXPECT_TRUE(flight);
  EXPECT_TRUE(single);
  // Footfalls within a cycle: LH, RH, LF, RF. LH stays down from the initial stance, so
  // compare the first touchdowns (start of phase 2) of the other three.
  const double td_rh = g.phases(kRH).StartTime(2), td_lf = g.phases(kLF).StartTime(2),
               td_rf = g.phases(kRF).StartTime(2);
  EXPECT_LT(td_rh, td_lf);
  EXPECT_LT(td_lf, td_rf);
  EXPECT_FALSE(InPhase(g, kLF, kRF));
}

TEST(Gait, ConfigFileMatchesEmbeddedDefaults) {
  auto lib = GaitLibrary::LoadFile(kGaitsYaml);
  ASSERT_TRUE(lib.ok()) << lib.status().message();
  const GaitLibrary def = GaitLibrary::Defaults();
  EXPECT_EQ(lib->initial_stance(), def.initial_stance());
  EXPECT_EQ(lib->final_stance(), def.final_stance());
  for (GaitType g : AllGaits())
    for (const std::string& n : GaitLibrary::DurationNames(g))
      EXPECT_EQ(lib->duration(g, n), def.duration(g, n)) << GaitName(g) << "." << n;
}

TEST(Gait, YamlOverridesDurations) {
  auto lib = GaitLibrary::ParseYaml("initial_stance: 0.2\ngaits:\n  trot: {swing: 0.25}\n", "t.yaml");
  ASSERT_TRUE(lib.ok()) << lib.status().message();
  EXPECT_EQ(lib->initial_stance(), 0.2);
  EXPECT_EQ(lib->final_stance(), 0.3);
  EXPECT_EQ(lib->duration(GaitType::kTrot, "swing"), 0.25);
  EXPECT_EQ(lib->duration(GaitType::kTrot, "four_stance"), 0.05);
  EXPECT_NEAR(lib->CycleDuration(GaitType::kTrot), 0.6, 1e-15);
  const GaitSchedule s = Make(GaitType::kTrot, 2.3, *lib);  // 1.8 s = 3 cycles of 0.6
  EXPECT_EQ(s.num_cycles(), 3);
  EXPECT_NEAR(s.phases(kLF).durations[0], 0.2, 1e-12);
}

void ExpectError(const std::string& yaml, const std::string& fragment) {
  auto lib = GaitLibrary::ParseYaml(yaml, "g.yaml");
  ASSERT_FALSE(lib.ok()) << yaml;
  EXPECT_EQ(lib.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(lib.status().message().find(fragment), std::string::npos) << lib.status().message();
  EXPECT_EQ(lib.status().message().rfind("g.yaml", 0), 0u) << lib.status().message();
}

TEST(Gait, BadYamlNamesTheField) {
  ExpectError("gaits:\n  canter: {swing: 0.3}\n", "gaits.canter");
  ExpectError("gaits:\n  trot: {swing: -0.3}\n", "gaits.trot.swing = -0.3");
  ExpectError("gaits:\n  trot: {four_stance: 0}\n", "gaits.trot.four_stance = 0");
  ExpectError("gaits:\n  pronk: {flight: .nan}\n", "gaits.pronk.flight = nan");
  ExpectError("gaits:\n  walk: {swing: fast}\n", "gaits.walk.swing");
  ExpectError("gaits:\n  gallop: {swing: 0.2}\n", "gaits.gallop.swing: unknown field");
  ExpectError("initial_stance: -1\n", "initial_stance = -1");
  ExpectError("final_stanse: 1\n", "final_stanse");
  ExpectError("schema_version: 2\n", "schema_version");
  ExpectError("gaits: [1, 2\n", "not valid YAML");
  auto missing = GaitLibrary::LoadFile("/nonexistent/gaits.yaml");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
}

TEST(Gait, BadScheduleInput) {
  for (double T : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    auto s = GaitSchedule::Generate(GaitType::kTrot, T);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.status().message().find("total duration T"), std::string::npos);
  }
  auto short_T = GaitSchedule::Generate(GaitType::kTrot, 0.5);  // < 0.3 + 0.3
  ASSERT_FALSE(short_T.ok());
  EXPECT_NE(short_T.status().message().find("too short"), std::string::npos);
  EXPECT_TRUE(GaitSchedule::Generate(GaitType::kStand, 0.5).ok());  // stand has no cycle
  GaitLibrary lib = GaitLibrary::Defaults();
  const Status bad = lib.SetDuration(GaitType::kTrot, "swing", std::nan(""));
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("gaits.trot.swing"), std::string::npos);
  EXPECT_EQ(lib.duration(GaitType::kTrot, "swing"), 0.3);  // unchanged
  EXPECT_FALSE(lib.SetDuration(GaitType::kTrot, "flight", 0.1).ok());
}

}  // namespace
}  // namespace vertebra
