// Test helper: a problem with every option of the table (problem_options.h)
// at a value other than its default, still small enough to build and start
// solving (rigid Spot, trot 0.35 m in 1.2 s, two outer iterations). Options
// the YAML below does not name (a newly added one) get an automatic
// non-default value inside their bounds (NudgeDefaults); give a new option a
// hand-picked value here only if the automatic one does not suit it.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "vertebra/problem/problem_config.h"

namespace vertebra::test {

inline const char* kEveryOptionYaml = R"(
robot: spot_rigid
rigid: true
gait: trot
duration: 1.2
gait_cycle: {rule: fixed, box_fraction: 0.65}
initial: {position: [0.1, -0.05, 0.2], yaw: 0.05, velocity: [0.01, 0.0, 0.0]}
distance: 0.35
goal: {x: 0.3, y: 0.02, yaw: 0.04}
final_at_rest: false
friction_coefficient: 0.7
terrain: {name: slope, start: 0.5, angle: 0.05}
discretization: {base_node_dt: 0.09, dynamics_dt: 0.07, dynamics_both_sides: false, collocation_midpoints: 1,
                 continuous_forces: false, rom_dt: 0.07, contact_dt: 0.04, swing_pieces: 3, stance_force_pieces: 2}
bounds: {base_height_min: 0.55, base_height_max: 1.3, roll_max: 0.45, pitch_max: 0.55, foot_separation_min: 0.04,
         swing_clearance: 0.01, max_stance_slope: 0.55}
costs: {force_smoothness: 2.0e-3, base_smoothness: 2.5e-3, acceleration_jump: 2.0e-2, swing_smoothness: 1.5e-2}
reference:
  position_weight: 0.9
  orientation_weight: 0.4
  points: [{t: 0.6, position: [0.15, 0, 0.5]}, {t: 1.0, position: [0.25, 0.01, 0.5], euler: [0, 0, 0.03]}]
solver: {tolerance: 2.0e-4, max_outer_iterations: 2, max_inner_iterations: 5, warm_first_inner_iterations: 3, restart_after: 7, max_time: 10, threads: 1,
         sparse_library: suite_sparse, max_refinements: 1}
output: {rate: 50}
dense_check:
  rate: 500
  tolerance: {dynamics_linear: 0.6, dynamics_angular: 1.1, force: 0.6, position: 2.0e-3, angle: 2.0e-3,
              torso_velocity: 2.0e-2, torso_acceleration: 0.2}
)";

// Options that cannot travel to a server (file names): left at their default.
inline bool IsLocalOnly(const OptionInfo& o) { return o.bounds.kind == OptionBounds::Kind::kPath; }

// Whether `c`'s value of option `o` equals the default's.
inline bool AtDefault(const OptionInfo& o, const ProblemConfig& c) {
  static const ProblemConfig defaults;
  bool same = false;
  VisitOption(o, c, [&](const auto& value) {
    VisitOption(o, defaults, [&](const auto& d) {
      if constexpr (std::is_same_v<std::decay_t<decltype(value)>, std::decay_t<decltype(d)>>) same = value == d;
    });
  });
  return same;
}

// Gives every option still at its default (except names and files) a value
// inside its bounds that differs from the default.
inline void NudgeDefaults(ProblemConfig* c) {
  using K = OptionBounds::Kind;
  auto nudge = [](const OptionBounds& b, double v) {
    double lo = b.kind == K::kWithin ? -b.hi : b.kind == K::kPositive ? 0.0 : b.lo;
    double hi = std::isinf(b.hi) ? v + 1.0 : b.hi;
    double x = v == 0.0 ? 0.01 : v * 1.05;
    if (x >= hi || (b.hi_open && x >= hi)) x = v * 0.95;
    if (x <= lo && b.kind != K::kRange) x = 0.5 * (v + hi);
    return x;
  };
  for (const OptionInfo& o : ProblemOptions()) {
    if (!AtDefault(o, *c) || IsLocalOnly(o)) continue;
    VisitOption(
        o, *c, [&](auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, bool>) {
            v = !v;
          } else if constexpr (std::is_same_v<T, int>) {
            v = v + 1 <= o.bounds.hi ? v + 1 : v - 1;
          } else if constexpr (std::is_same_v<T, double>) {
            v = nudge(o.bounds, v);
          } else if constexpr (std::is_same_v<T, std::optional<double>>) {
            v = nudge(o.bounds, v.value_or(0.0) == 0.0 ? 0.5 : *v);
          } else if constexpr (std::is_same_v<T, Vec3>) {
            v += Vec3::Constant(0.01);
          } else if constexpr (std::is_same_v<T, std::string>) {
            if (o.bounds.kind == K::kOneOf) {
              const std::string all = o.bounds.choices;
              const std::string first = all.substr(0, all.find('|'));
              const std::string rest = all.substr(all.find('|') + 1);
              v = v == first ? rest.substr(0, rest.find('|')) : first;
            }
          }
        });
  }
}

// kEveryOptionYaml loaded on the defaults, then NudgeDefaults.
inline Status EveryOptionChanged(ProblemConfig* c) {
  *c = ProblemConfig{};
  VERTEBRA_RETURN_IF_ERROR(ParseProblemYaml(kEveryOptionYaml, "every_option.yaml", c));
  NudgeDefaults(c);
  return c->Validate();
}

// The paths of the options of `c` still at their default.
inline std::vector<std::string> OptionsAtDefault(const ProblemConfig& c) {
  std::vector<std::string> out;
  for (const OptionInfo& o : ProblemOptions())
    if (AtDefault(o, c)) out.push_back(o.path);
  return out;
}

}  // namespace vertebra::test
