// The initial_state block (initial_state.h) and the mid-phase gait schedule
// (GaitSchedule::GenerateFrom).
#include "vertebra/problem/initial_state.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "vertebra/problem/gait.h"
#include "vertebra/problem/planning_problem.h"
#include "vertebra/problem/problem_config.h"
#include "vertebra/terrain/terrain_factory.h"

namespace vertebra {
namespace {

const char* kState = R"(
base:
  position: [0.1, 0.02, 0.51]
  euler: [0.01, -0.02, 0.05]
  velocity: [0.5, 0.0, 0.01]
  euler_rates: [0.0, 0.1, 0.0]
torso:
  positions: [0.01, -0.02]
feet:
  LF: {position: [0.45, 0.17, 0.06], in_contact: false, phase_time: 0.1, velocity: [1.2, 0, 0.1]}
  RF: {position: [0.38, -0.17, 0.0], in_contact: true, phase_time: 0.2}
  LH: {position: [-0.2, 0.17, 0.0], in_contact: true, phase_time: 0.2}
  RH: {position: [-0.15, -0.17, 0.07], in_contact: false, phase_time: 0.1}
)";

// `s` through ProblemConfigToYaml and ParseProblemYaml (what a DDS request carries)
// comes back with every field equal, bit for bit.
void ExpectSameAfterProblemYaml(const InitialState& s) {
  ProblemConfig c;
  c.gait = "trot";
  c.initial_state = s;
  const std::string yaml = ProblemConfigToYaml(c);
  ProblemConfig back;
  const Status st = ParseProblemYaml(yaml, "emitted.yaml", &back);
  ASSERT_TRUE(st.ok()) << st.message() << "\n" << yaml;
  ASSERT_TRUE(back.initial_state.has_value());
  const InitialState& b = *back.initial_state;
  EXPECT_EQ(b.position, s.position);
  EXPECT_EQ(b.euler, s.euler);
  EXPECT_EQ(b.velocity, s.velocity);
  EXPECT_EQ(b.euler_rates, s.euler_rates);
  EXPECT_EQ(b.torso_positions.values, s.torso_positions.values);
  EXPECT_EQ(b.torso_positions.names, s.torso_positions.names);
  EXPECT_EQ(b.torso_velocities.names, s.torso_velocities.names);
  EXPECT_EQ(b.torso_velocities.values, s.torso_velocities.values);
  for (int i = 0; i < kNumFeet; ++i) {
    EXPECT_EQ(b.feet[i].position, s.feet[i].position);
    EXPECT_EQ(b.feet[i].in_contact, s.feet[i].in_contact);
    EXPECT_EQ(b.feet[i].phase_time, s.feet[i].phase_time);
    EXPECT_EQ(b.feet[i].has_velocity, s.feet[i].has_velocity);
    if (s.feet[i].has_velocity) {
      EXPECT_EQ(b.feet[i].velocity, s.feet[i].velocity);
    }
  }
}

TEST(InitialState, ParsesEmitsAndReadsBackTheSameState) {
  InitialState s;
  Status st = ParseInitialStateText(kState, "state.yaml", &s);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(s.position, Vec3(0.1, 0.02, 0.51));
  EXPECT_FALSE(s.feet[0].in_contact);
  EXPECT_TRUE(s.feet[0].has_velocity);
  EXPECT_EQ(s.feet[0].velocity, Vec3(1.2, 0, 0.1));
  EXPECT_FALSE(s.feet[3].has_velocity);
  ASSERT_EQ(s.torso_positions.values.size(), 2u);

  // Through a problem file and ProblemConfigToYaml (what travels over DDS).
  ExpectSameAfterProblemYaml(s);
  // JSON text (vertebra-solve --initial-state state.json) is read by the same parser.
  InitialState j;
  st = ParseInitialStateText(InitialStateToJson(s).dump(), "state.json", &j);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(j.feet[0].velocity, s.feet[0].velocity);
}

// What a replanning client sends: a state of arbitrary doubles goes through
// ProblemConfigToYaml (one JSON line) and ParseProblemYaml unchanged to the last bit,
// and a state with a NaN still reaches the loader, which names the field.
TEST(InitialState, EmittedStateReadsBackBitForBit) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    InitialState s;
    s.position = Vec3(u(rng), u(rng), 0.5 + 0.1 * u(rng));
    s.euler = 0.3 * Vec3(u(rng), u(rng), u(rng));
    s.velocity = Vec3(u(rng), 1e-300 * u(rng), u(rng) / 3.0);
    s.euler_rates = Vec3(u(rng), u(rng), 0.1 + 0.2);
    s.torso_positions.values = {0.1 * u(rng), 0.1 * u(rng)};
    s.torso_velocities.values = {u(rng), u(rng)};
    for (int i = 0; i < kNumFeet; ++i) {
      s.feet[i].position = Vec3(u(rng), u(rng), 0.01 * u(rng));
      s.feet[i].in_contact = (trial + i) % 2 == 0;
      s.feet[i].phase_time = 0.1 * (1.0 + u(rng));
      s.feet[i].has_velocity = !s.feet[i].in_contact;
      s.feet[i].velocity = Vec3(u(rng), u(rng), u(rng));
    }
    ASSERT_TRUE(s.Validate().ok()) << s.Validate().message();
    ExpectSameAfterProblemYaml(s);
  }
  ProblemConfig c;
  InitialState s;
  s.velocity.y() = std::nan("");
  c.initial_state = s;
  ProblemConfig back;
  const Status st = ParseProblemYaml(ProblemConfigToYaml(c), "emitted.yaml", &back);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("base.velocity"), std::string::npos) << st.message();
  // A joint name that is not UTF-8 cannot travel as JSON: the emitter takes it, and
  // it reads back as given (the server then names it as an unknown joint).
  InitialState named;
  named.torso_positions.names = {"spine\xff"};
  named.torso_positions.values = {0.1};
  ASSERT_TRUE(named.Validate().ok());
  ExpectSameAfterProblemYaml(named);
}

TEST(InitialState, MalformedFieldsAreNamed) {
  struct Case {
    std::string from, to, field;
  };
  const std::vector<Case> cases = {
      {"position: [0.1, 0.02, 0.51]", "position: [.nan, 0.02, 0.51]", "initial_state.base.position"},
      {"euler: [0.01, -0.02, 0.05]", "euler: [0.01, 2.0, 0.05]", "initial_state.base.euler"},
      {"velocity: [0.5, 0.0, 0.01]", "velocity: [0.5, 0.0]", "initial_state.base.velocity"},
      {"euler_rates: [0.0, 0.1, 0.0]", "euler_rates: [0.0, .inf, 0.0]", "initial_state.base.euler_rates"},
      {"positions: [0.01, -0.02]", "positions: [0.01, x]", "initial_state.torso.positions[1]"},
      {"in_contact: true, phase_time: 0.2}\n  LH", "in_contact: maybe, phase_time: 0.2}\n  LH",
       "initial_state.feet.RF.in_contact"},
      {"phase_time: 0.1, velocity", "phase_time: -0.1, velocity", "initial_state.feet.LF.phase_time"},
      {"  RH: {position: [-0.15, -0.17, 0.07], in_contact: false, phase_time: 0.1}\n", "",
       "initial_state.feet.RH"},
      {"euler_rates:", "angular_velocity:", "initial_state.base.angular_velocity"},
  };
  for (const Case& c : cases) {
    std::string text = kState;
    const size_t at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    text.replace(at, c.from.size(), c.to);
    InitialState s;
    Status st = ParseInitialStateText(text, "state.yaml", &s);
    ASSERT_FALSE(st.ok()) << c.field;
    EXPECT_NE(st.message().find(c.field), std::string::npos) << st.message();
  }
}

std::array<FootPhaseState, kNumFeet> Feet(std::array<bool, 4> contact, std::array<double, 4> time) {
  std::array<FootPhaseState, kNumFeet> f;
  for (int i = 0; i < kNumFeet; ++i) f[i] = {contact[i], time[i]};
  return f;
}

// A schedule generated from the state of another schedule at time t continues it: the
// same phase switches, shifted by t. (Not pronk: its four feet land together, so a
// state in its start stance reads as the cycle's stance, gait.h.)
TEST(GaitFromState, ContinuesTheScheduleItWasTakenFrom) {
  const GaitLibrary lib = GaitLibrary::Defaults();
  for (GaitType g : {GaitType::kWalk, GaitType::kTrot, GaitType::kBound, GaitType::kGallop}) {
    auto first = GaitSchedule::GenerateFrom(g, 3.0, lib, Feet({true, true, true, true}, {0, 0, 0, 0}), false);
    ASSERT_TRUE(first.ok()) << first.status().message();
    for (double t : {0.05, 0.3, 0.35, 0.62, 0.9, 1.25}) {
      std::array<FootPhaseState, kNumFeet> feet;
      for (int i = 0; i < kNumFeet; ++i)
        feet[i] = {first->ContactAt(i, t), CanonicalTime(first->PhaseTimeAt(i, t))};
      auto next = GaitSchedule::GenerateFrom(g, 1.5, lib, feet, false);
      ASSERT_TRUE(next.ok()) << GaitName(g) << " t " << t << ": " << next.status().message();
      for (int i = 0; i < kNumFeet; ++i) {
        EXPECT_EQ(next->phases(i).first_in_contact, feet[i].in_contact);
        // Every switch of `next` before its last phase is a switch of `first` at +t.
        const ContactPhases& a = first->phases(i);
        const ContactPhases& b = next->phases(i);
        for (int k = 1; k + 1 < b.num_phases(); ++k) {
          const double tb = CanonicalTime(b.StartTime(k) + t);
          bool found = false;
          for (int q = 1; q < a.num_phases(); ++q) found = found || std::abs(a.StartTime(q) - tb) < 1e-9;
          EXPECT_TRUE(found) << GaitName(g) << " t " << t << " foot " << i << " switch " << b.StartTime(k);
        }
        EXPECT_NEAR(next->PhaseTimeAt(i, 0.0), feet[i].phase_time, 1e-9);
      }
    }
  }
}

TEST(GaitFromState, RestStateStartsWithTheInitialStanceAndFinalStanceIsKept) {
  const GaitLibrary lib = GaitLibrary::Defaults();
  auto s = GaitSchedule::GenerateFrom(GaitType::kTrot, 2.0, lib, Feet({true, true, true, true}, {0, 0, 0, 0}), true);
  ASSERT_TRUE(s.ok()) << s.status().message();
  auto g = GaitSchedule::Generate(GaitType::kTrot, 2.0, lib);
  ASSERT_TRUE(g.ok());
  for (int i = 0; i < kNumFeet; ++i) EXPECT_EQ(s->phases(i).durations, g->phases(i).durations) << i;
}

TEST(GaitFromState, BadPhaseStatesNameTheField) {
  const GaitLibrary lib = GaitLibrary::Defaults();
  // A swing longer than the trot's 0.3 s swing.
  auto beyond = GaitSchedule::GenerateFrom(GaitType::kTrot, 1.0, lib,
                                           Feet({false, true, true, false}, {0.35, 0.4, 0.4, 0.35}), false);
  ASSERT_FALSE(beyond.ok());
  EXPECT_NE(beyond.status().message().find("initial_state.feet.LF.phase_time"), std::string::npos)
      << beyond.status().message();
  // LF and RF in the air: no trot segment.
  auto pattern = GaitSchedule::GenerateFrom(GaitType::kTrot, 1.0, lib,
                                            Feet({false, false, true, true}, {0.1, 0.1, 0.1, 0.1}), false);
  ASSERT_FALSE(pattern.ok());
  EXPECT_NE(pattern.status().message().find("initial_state.feet"), std::string::npos);
  // The diagonal pair out of step by 0.1 s.
  auto misfit = GaitSchedule::GenerateFrom(GaitType::kTrot, 1.0, lib,
                                           Feet({false, true, true, false}, {0.05, 0.3, 0.3, 0.15}), false);
  ASSERT_FALSE(misfit.ok());
  EXPECT_NE(misfit.status().message().find("phase_time"), std::string::npos) << misfit.status().message();
  // Swinging with the stand gait.
  auto stand = GaitSchedule::GenerateFrom(GaitType::kStand, 1.0, lib,
                                          Feet({false, true, true, true}, {0.1, 0, 0, 0}), false);
  ASSERT_FALSE(stand.ok());
  EXPECT_NE(stand.status().message().find("initial_state.feet.LF.in_contact"), std::string::npos);
}

TEST(InitialState, RobotChecksNameTheField) {
  auto model = LoadRobot("spot_articulated");
  ASSERT_TRUE(model.ok()) << model.status().message();
  auto terrain = MakeTerrain("flat", {});
  ASSERT_TRUE(terrain.ok());
  const InitialState rest = RestInitialState(**model, **terrain, 0.0, 0.0, 0.0);
  ASSERT_TRUE(CheckAgainstRobot(rest, **model, **terrain, false).ok());
  InitialState s = rest;
  s.feet[1].position.z() = 0.03;  // a stance foot 3 cm above flat ground
  Status st = CheckAgainstRobot(s, **model, **terrain, false);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("initial_state.feet.RF.position"), std::string::npos) << st.message();
  s = rest;
  s.feet[2].position.x() -= 0.5;  // out of reach
  st = CheckAgainstRobot(s, **model, **terrain, false);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("initial_state.feet.LH.position"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("range of motion"), std::string::npos);
  s = rest;
  s.torso_positions.values = {0.0, 0.0, 0.0};  // spot_articulated has two torso joints
  st = CheckAgainstRobot(s, **model, **terrain, false);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("initial_state.torso.positions"), std::string::npos) << st.message();
  s = rest;
  s.torso_positions.names = {"no_such_joint"};
  s.torso_positions.values = {0.0};
  st = CheckAgainstRobot(s, **model, **terrain, false);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("initial_state.torso.positions.no_such_joint"), std::string::npos) << st.message();
}

}  // namespace
}  // namespace vertebra
