// Gaits and contact schedules. A gait is a cycle of segments; in each segment every foot
// (LF RF LH RH, notation.md) is either in contact or swinging. Durations [s] are named
// per gait (e.g. trot: swing, four_stance), have embedded defaults and can be overridden
// from YAML (config/problems/gaits.yaml). The segment patterns themselves are fixed here:
//
//   gait    cycle (feet in the air per segment; '-' = all four down)        duration names
//   stand   (no cycle: every foot is in stance for the whole horizon)        -
//   walk    LH | - | LF | - | RH | - | RF | -                                swing, four_stance
//   trot    LF+RH | - | RF+LH | -                                            swing, four_stance
//   pace    LF+LH | - | RF+RH | -                                            swing, four_stance
//   bound   LF+RF | - | LH+RH | -                                            swing, four_stance
//   gallop  only LH down | LH+RH down | RH+LF down | LF+RF down | only RF    single_stance,
//           down | flight                                                    double_stance, flight
//   pronk   - (stance) | all four in the air (flight)                        stance, flight
//
// Schedule rule (GaitSchedule::Generate) for a horizon T [s]:
//   - stand: each foot has one stance phase of length T.
//   - otherwise: all four feet stand for `initial_stance` at the start and `final_stance`
//     at the end. The remaining time R = T - initial_stance - final_stance (must be > 0)
//     is filled with n = max(1, round(R / C)) cycles, C the nominal cycle duration, and
//     every cycle segment is scaled by R / (n C) so the cycles fit exactly.
//   - Per foot, consecutive segments with the same contact state merge into one phase.
//     Every foot starts and ends in contact; phase boundaries are rounded to the 0.1 ms
//     tick grid (common/time_grid.h) and the last one is exactly T, so each foot's
//     durations sum to T (up to rounding, < 1e-12 s) and ContactPhases::StartTime gives
//     the same double for the same switch of every foot.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "vertebra/common/status.h"
#include "vertebra/common/time_grid.h"
#include "vertebra/model/robot_model.h"
#include "vertebra/splines/contact_phases.h"

namespace vertebra {

enum class GaitType { kStand, kWalk, kTrot, kPace, kBound, kGallop, kPronk };

const char* GaitName(GaitType gait);                       // "stand", "walk", ...
Result<GaitType> GaitTypeFromName(const std::string& name);  // kNotFound lists the names
const std::vector<GaitType>& AllGaits();

// One segment of a cycle: contact[foot] for LF RF LH RH, duration [s].
struct GaitSegment {
  std::array<bool, kNumFeet> contact{};
  double duration = 0.0;
};

// The durations of every gait, plus the initial and final all-feet stance.
class GaitLibrary {
 public:
  // The embedded defaults (same values as config/problems/gaits.yaml).
  static GaitLibrary Defaults();

  // YAML (schema_version 1):
  //   initial_stance: 0.3          # [s], optional
  //   final_stance: 0.3            # [s], optional
  //   gaits:                       # optional; any subset of gaits and of their fields
  //     trot: {swing: 0.3, four_stance: 0.05}
  // Unlisted values keep the defaults. Errors name the file and field, e.g.
  // "gaits.yaml: gaits.trot.swing = -0.1, expected a finite duration > 0 [s]".
  static Result<GaitLibrary> LoadFile(const std::string& path);
  static Result<GaitLibrary> ParseYaml(const std::string& text, const std::string& source);

  // Names of a gait's durations, as in the table above.
  static std::vector<std::string> DurationNames(GaitType gait);

  // @pre name is one of DurationNames(gait).
  double duration(GaitType gait, const std::string& name) const;
  // Errors name the field; the library is unchanged on error.
  Status SetDuration(GaitType gait, const std::string& name, double seconds);
  double initial_stance() const { return initial_stance_; }
  double final_stance() const { return final_stance_; }
  Status SetInitialStance(double seconds);
  Status SetFinalStance(double seconds);

  // One nominal cycle of the gait with this library's durations (empty for stand).
  std::vector<GaitSegment> Cycle(GaitType gait) const;
  double CycleDuration(GaitType gait) const;

 private:
  GaitLibrary();
  double initial_stance_ = 0.3;
  double final_stance_ = 0.3;
  std::array<std::vector<double>, 7> durations_;  // by GaitType, ordered like DurationNames
};

// Where a foot is in its contact schedule at t = 0 of a plan that continues a motion
// (initial_state.h): in contact or swinging, and for how long already [s].
struct FootPhaseState {
  bool in_contact = true;
  double phase_time = 0.0;
};

// A phase-time misfit up to this is accepted when fitting a state to the cycle [s].
constexpr double kPhaseFitTolerance = 0.01;
// A last segment cut by the horizon shorter than this joins the segment before it [s].
constexpr double kMinTailSegment = 0.02;

// Per-foot contact phases of one gait over [0, T].
class GaitSchedule {
 public:
  // Errors: T not finite or <= 0; T <= initial_stance + final_stance for a moving gait.
  static Result<GaitSchedule> Generate(GaitType gait, double total_duration,
                                       const GaitLibrary& library = GaitLibrary::Defaults());

  // Mid-phase schedule (replanning from a state). The rule:
  //   - stand: every foot must be in contact; one stance of T.
  //   - cycle offset: the point tau of the gait's nominal cycle (segment ends rounded to
  //     the 0.1 ms grid, not scaled) where every foot has the given contact state and
  //     its phase_time fits within kPhaseFitTolerance, read either inside the repeating
  //     cycle or in the first cycle after a start stance (a foot that has not switched
  //     since that cycle began has stood at least tau); the smallest largest misfit wins
  //     (ties: the smaller sum, then the earliest tau). The schedule is the cycle from tau
  //     on, repeated; each foot's first phase is the rest of its phase at tau.
  //   - start stance: when all four feet are in contact and no four-foot segment fits,
  //     the robot is in its initial stance: it stands for
  //     max(kMinTailSegment, initial_stance - min phase_time), then the cycle from its start.
  //     (Pronk lands all four feet together, so a state in its start stance fits the
  //     cycle's stance and is read as that.)
  //   - the end: with `final_stance`, the cycle stops at the last segment end at or before
  //     T - final_stance and all feet stand to T (the current segment is always kept; T
  //     must leave room after it); without, the cycle runs to T, a last segment cut to
  //     less than kMinTailSegment joining the one before.
  // Errors name the field (initial_state.feet.<foot>.phase_time / .in_contact): a
  // phase_time not shorter than the foot's longest phase of that kind in the cycle, a
  // contact set no segment has, phase times that fit no offset, a swing foot with stand.
  static Result<GaitSchedule> GenerateFrom(GaitType gait, double total_duration, const GaitLibrary& library,
                                           const std::array<FootPhaseState, kNumFeet>& feet, bool final_stance);

  // Time foot `foot` has spent in its phase at t [s]: t - the phase start, plus the
  // phase time it already had at t = 0 if that is its first phase.
  double PhaseTimeAt(int foot, double t, Side side = Side::kAfter) const;
  // Time each foot had already spent in its first phase at t = 0 [s] (0 for Generate).
  const std::array<double, kNumFeet>& initial_phase_time() const { return initial_phase_time_; }
  // Offset into the nominal cycle at t = 0 [s] (GenerateFrom), -1 when it starts in the
  // initial stance or from Generate.
  double cycle_offset() const { return cycle_offset_; }

  GaitType gait() const { return gait_; }
  double total_duration() const { return total_; }
  int num_cycles() const { return num_cycles_; }          // 0 for stand
  double cycle_duration() const { return cycle_; }        // scaled cycle [s], 0 for stand
  const ContactPhases& phases(int foot) const { return phases_[foot]; }
  const std::array<ContactPhases, kNumFeet>& all_phases() const { return phases_; }

  // Whether `foot` is in contact at t [s] (t clamped to [0, T]; a phase boundary belongs
  // to the later phase, see ContactPhases::PhaseAt).
  bool ContactAt(int foot, double t) const;

 private:
  GaitSchedule() = default;
  GaitType gait_ = GaitType::kStand;
  double total_ = 0.0;
  int num_cycles_ = 0;
  double cycle_ = 0.0;
  std::array<ContactPhases, kNumFeet> phases_;
  std::array<double, kNumFeet> initial_phase_time_{};
  double cycle_offset_ = -1.0;
};

}  // namespace vertebra
