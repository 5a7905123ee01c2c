#include "vertebra/problem/gait.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "vertebra/common/read_file.h"
#include "../common/yaml_reader.h"
#include "vertebra/common/limits.h"

namespace vertebra {
namespace {

constexpr int kNumGaits = 7;

// A cycle pattern: each segment names one of the gait's durations and its contact state.
struct PatternSegment {
  int duration_index;
  std::array<bool, kNumFeet> contact;  // LF RF LH RH
};
struct GaitPattern {
  const char* name;
  std::vector<std::string> duration_names;
  std::vector<double> defaults;  // [s]
  std::vector<PatternSegment> segments;
};

constexpr std::array<bool, kNumFeet> kAll{{true, true, true, true}};

const std::array<GaitPattern, kNumGaits>& Patterns() {
  static const std::array<GaitPattern, kNumGaits> patterns = {{
      {"stand", {}, {}, {}},
      {"walk", {"swing", "four_stance"}, {0.3, 0.1},  // lateral sequence LH, LF, RH, RF
       {{0, {{true, true, false, true}}}, {1, kAll},
        {0, {{false, true, true, true}}}, {1, kAll},
        {0, {{true, true, true, false}}}, {1, kAll},
        {0, {{true, false, true, true}}}, {1, kAll}}},
      {"trot", {"swing", "four_stance"}, {0.3, 0.05},
       {{0, {{false, true, true, false}}}, {1, kAll}, {0, {{true, false, false, true}}}, {1, kAll}}},
      {"pace", {"swing", "four_stance"}, {0.3, 0.05},
       {{0, {{false, true, false, true}}}, {1, kAll}, {0, {{true, false, true, false}}}, {1, kAll}}},
      {"bound", {"swing", "four_stance"}, {0.3, 0.05},
       {{0, {{false, false, true, true}}}, {1, kAll}, {0, {{true, true, false, false}}}, {1, kAll}}},
      {"gallop", {"single_stance", "double_stance", "flight"}, {0.05, 0.1, 0.1},  // transverse
       {{0, {{false, false, true, false}}},
        {1, {{false, false, true, true}}},
        {1, {{true, false, false, true}}},
        {1, {{true, true, false, false}}},
        {0, {{false, true, false, false}}},
        {2, {{false, false, false, false}}}}},
      {"pronk", {"stance", "flight"}, {0.2, 0.15},
       {{0, kAll}, {1, {{false, false, false, false}}}}},
  }};
  return patterns;
}

const GaitPattern& PatternOf(GaitType g) { return Patterns()[static_cast<int>(g)]; }

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

Status CheckDuration(const std::string& field, double v) {
  if (!std::isfinite(v) || !(v > 0.0))
    return InvalidArgument(field + " = " + Num(v) + ", expected a finite duration > 0 [s]");
  return Status::Ok();
}

int DurationIndex(GaitType g, const std::string& name) {
  const auto& names = PatternOf(g).duration_names;
  for (size_t k = 0; k < names.size(); ++k)
    if (names[k] == name) return static_cast<int>(k);
  return -1;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s.empty() ? "none" : s;
}

// Reads a scalar duration; errors name `field`.
Status ReadDuration(const YAML::Node& node, const std::string& field, double* out) {
  double v;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, v))
    return InvalidArgument(field + ": expected a duration in seconds");
  VERTEBRA_RETURN_IF_ERROR(CheckDuration(field, v));
  *out = v;
  return Status::Ok();
}

}  // namespace

const char* GaitName(GaitType gait) { return PatternOf(gait).name; }

const std::vector<GaitType>& AllGaits() {
  static const std::vector<GaitType> all = {GaitType::kStand, GaitType::kWalk,   GaitType::kTrot,
                                            GaitType::kPace,  GaitType::kBound,  GaitType::kGallop,
                                            GaitType::kPronk};
  return all;
}

Result<GaitType> GaitTypeFromName(const std::string& name) {
  std::vector<std::string> names;
  for (GaitType g : AllGaits()) {
    if (name == GaitName(g)) return g;
    names.push_back(GaitName(g));
  }
  return NotFound("unknown gait '" + name + "' (expected one of: " + Join(names) + ")");
}

GaitLibrary::GaitLibrary() {
  for (GaitType g : AllGaits()) durations_[static_cast<int>(g)] = PatternOf(g).defaults;
}

GaitLibrary GaitLibrary::Defaults() { return GaitLibrary(); }

std::vector<std::string> GaitLibrary::DurationNames(GaitType gait) {
  return PatternOf(gait).duration_names;
}

double GaitLibrary::duration(GaitType gait, const std::string& name) const {
  const int k = DurationIndex(gait, name);
  return k < 0 ? std::nan("") : durations_[static_cast<int>(gait)][k];
}

Status GaitLibrary::SetDuration(GaitType gait, const std::string& name, double seconds) {
  const std::string field = std::string("gaits.") + GaitName(gait) + "." + name;
  const int k = DurationIndex(gait, name);
  if (k < 0)
    return InvalidArgument(field + ": unknown field (expected " + Join(DurationNames(gait)) + ")");
  VERTEBRA_RETURN_IF_ERROR(CheckDuration(field, seconds));
  durations_[static_cast<int>(gait)][k] = seconds;
  return Status::Ok();
}

Status GaitLibrary::SetInitialStance(double seconds) {
  VERTEBRA_RETURN_IF_ERROR(CheckDuration("initial_stance", seconds));
  initial_stance_ = seconds;
  return Status::Ok();
}

Status GaitLibrary::SetFinalStance(double seconds) {
  VERTEBRA_RETURN_IF_ERROR(CheckDuration("final_stance", seconds));
  final_stance_ = seconds;
  return Status::Ok();
}

std::vector<GaitSegment> GaitLibrary::Cycle(GaitType gait) const {
  std::vector<GaitSegment> cycle;
  for (const PatternSegment& p : PatternOf(gait).segments)
    cycle.push_back({p.contact, durations_[static_cast<int>(gait)][p.duration_index]});
  return cycle;
}

double GaitLibrary::CycleDuration(GaitType gait) const {
  double c = 0.0;
  for (const GaitSegment& s : Cycle(gait)) c += s.duration;
  return c;
}

Result<GaitLibrary> GaitLibrary::ParseYaml(const std::string& text, const std::string& source) {
  GaitLibrary lib;
  auto fail = [&source](const Status& s) { return s.WithContext(source); };
  try {
    YAML::Node root;
    VERTEBRA_RETURN_IF_ERROR(internal::LoadYaml(text, source, &root));
    if (root.IsNull()) return lib;
    if (!root.IsMap()) return fail(InvalidArgument("expected a YAML map"));
    for (const auto& kv : root) {
      const std::string key = kv.first.as<std::string>();
      if (key == "schema_version") {
        if (kv.second.as<std::string>("") != "1")
          return fail(InvalidArgument("schema_version = " + kv.second.as<std::string>("?") +
                                      ", expected 1"));
      } else if (key == "initial_stance" || key == "final_stance") {
        double v;
        Status s = ReadDuration(kv.second, key, &v);
        if (!s.ok()) return fail(s);
        s = key == "initial_stance" ? lib.SetInitialStance(v) : lib.SetFinalStance(v);
        if (!s.ok()) return fail(s);
      } else if (key == "gaits") {
        if (!kv.second.IsMap()) return fail(InvalidArgument("gaits: expected a map of gait names"));
        for (const auto& g : kv.second) {
          const std::string gname = g.first.as<std::string>();
          Result<GaitType> type = GaitTypeFromName(gname);
          if (!type.ok()) return fail(InvalidArgument("gaits." + gname + ": " + type.status().message()));
          if (g.second.IsNull()) continue;
          if (!g.second.IsMap())
            return fail(InvalidArgument("gaits." + gname + ": expected a map of durations"));
          for (const auto& d : g.second) {
            const std::string dname = d.first.as<std::string>();
            const std::string field = "gaits." + gname + "." + dname;
            if (DurationIndex(*type, dname) < 0)
              return fail(InvalidArgument(field + ": unknown field (expected " +
                                          Join(DurationNames(*type)) + ")"));
            double v;
            Status s = ReadDuration(d.second, field, &v);
            if (!s.ok()) return fail(s);
            s = lib.SetDuration(*type, dname, v);
            if (!s.ok()) return fail(s);
          }
        }
      } else {
        return fail(InvalidArgument("unknown field '" + key +
                                    "' (expected schema_version, initial_stance, final_stance, gaits)"));
      }
    }
  } catch (const YAML::Exception& e) {
    return fail(InvalidArgument(std::string("invalid YAML: ") + e.what()));
  }
  return lib;
}

Result<GaitLibrary> GaitLibrary::LoadFile(const std::string& path) {
  std::string text;
  VERTEBRA_RETURN_IF_ERROR(ReadRegularFile(path, limits::kMaxGaitsFileBytes, "gaits file", &text));
  return ParseYaml(text, path);
}

namespace {
// The horizon T of a schedule [s]: finite and > 0; `ctx` names the schedule.
Status CheckTotalDuration(const std::string& ctx, double total_duration) {
  if (!std::isfinite(total_duration) || !(total_duration > 0.0))
    return InvalidArgument(ctx + ": total duration T = " + Num(total_duration) +
                           ", expected a finite duration > 0 [s]");
  return Status::Ok();
}
}  // namespace

Result<GaitSchedule> GaitSchedule::Generate(GaitType gait, double total_duration,
                                            const GaitLibrary& library) {
  const std::string ctx = std::string("gait schedule '") + GaitName(gait) + "'";
  VERTEBRA_RETURN_IF_ERROR(CheckTotalDuration(ctx, total_duration));
  GaitSchedule s;
  s.gait_ = gait;
  s.total_ = total_duration;
  if (gait == GaitType::kStand) {
    for (ContactPhases& p : s.phases_) p = ContactPhases{true, {total_duration}};
    return s;
  }
  const double stances = library.initial_stance() + library.final_stance();
  const double remaining = total_duration - stances;
  if (!(remaining > 1e-9))
    return InvalidArgument(ctx + ": total duration T = " + Num(total_duration) +
                           " s is too short, expected more than initial_stance + final_stance = " +
                           Num(stances) + " s");
  const std::vector<GaitSegment> cycle = library.Cycle(gait);
  const double nominal = library.CycleDuration(gait);
  s.num_cycles_ = std::max(1, static_cast<int>(std::lround(remaining / nominal)));
  const double scale = remaining / (s.num_cycles_ * nominal);
  s.cycle_ = nominal * scale;

  // Whole-body segments as (end time, contact); the last end time is exactly T.
  // Every end time is rounded to the tick grid (common/time_grid.h), so phase switches
  // are canonical times that knots, constraint points and output rows can hit exactly.
  auto on_grid = [](double time) { return TickTime(NearestTick(time)); };
  std::vector<std::pair<double, std::array<bool, kNumFeet>>> segments;
  double t = on_grid(library.initial_stance());
  segments.push_back({t, kAll});
  for (int c = 0; c < s.num_cycles_; ++c) {
    const double cycle_start = library.initial_stance() + c * s.cycle_;
    double offset = 0.0;
    for (const GaitSegment& seg : cycle) {
      offset += seg.duration * scale;
      segments.push_back({on_grid(cycle_start + offset), seg.contact});
    }
  }
  segments.back().first = on_grid(total_duration - library.final_stance());
  segments.push_back({CanonicalTime(total_duration), kAll});
  for (size_t k = 1; k < segments.size(); ++k)
    if (!(segments[k].first > segments[k - 1].first))
      return InvalidArgument(ctx + ": a scaled gait segment is shorter than the 0.1 ms time grid");

  for (int foot = 0; foot < kNumFeet; ++foot) {
    ContactPhases& p = s.phases_[foot];
    p.first_in_contact = true;
    double phase_start = 0.0;
    for (size_t k = 0; k < segments.size(); ++k) {
      const bool last = k + 1 == segments.size();
      if (last || segments[k + 1].second[foot] != segments[k].second[foot]) {
        p.durations.push_back(segments[k].first - phase_start);
        phase_start = segments[k].first;
      }
    }
  }
  return s;
}


namespace {

const char* const kFeetNames[kNumFeet] = {"LF", "RF", "LH", "RH"};

std::string FootField(int foot, const char* what) {
  return std::string("initial_state.feet.") + kFeetNames[foot] + "." + what;
}

// The nominal cycle in ticks: segment i spans [ends[i-1], ends[i]) (ends[-1] = 0).
struct TickCycle {
  std::vector<std::int64_t> ends;
  std::vector<std::array<bool, kNumFeet>> contact;
  std::int64_t length() const { return ends.back(); }
  std::int64_t begin(int i) const { return i == 0 ? 0 : ends[i - 1]; }
  int size() const { return static_cast<int>(ends.size()); }
  int SegmentAt(std::int64_t tau) const {
    for (int i = 0; i < size(); ++i)
      if (tau < ends[i]) return i;
    return size() - 1;
  }
  // Ticks foot f has spent in its current phase at tau (-1: the foot never changes
  // contact in the cycle), and the whole length of that phase.
  std::int64_t Elapsed(int f, std::int64_t tau, std::int64_t* run) const {
    const int j = SegmentAt(tau);
    const bool c = contact[j][f];
    std::int64_t back = tau - begin(j), fwd = ends[j] - tau;
    int k = j, n = 0;
    for (; n < size(); ++n) {
      const int prev = (k + size() - 1) % size();
      if (contact[prev][f] != c) break;
      back += ends[prev] - begin(prev);
      k = prev;
    }
    if (n == size()) return -1;
    for (int q = (j + 1) % size(); contact[q][f] == c; q = (q + 1) % size()) fwd += ends[q] - begin(q);
    if (run) *run = back + fwd;
    return back;
  }
  // The same for a cycle entered from an all-feet stance at 0 (the start stance):
  // ticks since foot f's last switch in [0, tau], or -1 if it has not switched (it is
  // still in the start stance).
  std::int64_t ElapsedSinceStart(int f, std::int64_t tau) const {
    const int j = SegmentAt(tau);
    for (int i = j; i >= 0; --i) {
      const bool before = i == 0 ? true : contact[i - 1][f];
      if (contact[i][f] != before) return tau - begin(i);
    }
    return -1;
  }
};

std::string ContactList(const std::array<bool, kNumFeet>& c, bool in_contact) {
  std::string s;
  for (int f = 0; f < kNumFeet; ++f)
    if (c[f] == in_contact) s += (s.empty() ? "" : "+") + std::string(kFeetNames[f]);
  return s.empty() ? "none" : s;
}

}  // namespace

Result<GaitSchedule> GaitSchedule::GenerateFrom(GaitType gait, double total_duration, const GaitLibrary& library,
                                                const std::array<FootPhaseState, kNumFeet>& feet,
                                                bool final_stance) {
  const std::string ctx = std::string("gait schedule '") + GaitName(gait) + "' from initial_state";
  VERTEBRA_RETURN_IF_ERROR(CheckTotalDuration(ctx, total_duration));
  GaitSchedule s;
  s.gait_ = gait;
  s.total_ = total_duration;
  for (int f = 0; f < kNumFeet; ++f) s.initial_phase_time_[f] = feet[f].phase_time;
  std::array<bool, kNumFeet> given{};
  for (int f = 0; f < kNumFeet; ++f) given[f] = feet[f].in_contact;
  const bool all_down = given[0] && given[1] && given[2] && given[3];
  if (gait == GaitType::kStand) {
    for (int f = 0; f < kNumFeet; ++f)
      if (!feet[f].in_contact)
        return InvalidArgument("field '" + FootField(f, "in_contact") +
                               "': gait 'stand' keeps every foot on the ground, but this foot is swinging");
    for (ContactPhases& p : s.phases_) p = ContactPhases{true, {total_duration}};
    return s;
  }
  // The nominal cycle on the tick grid.
  TickCycle cyc;
  double acc = 0.0;
  for (const GaitSegment& seg : library.Cycle(gait)) {
    acc += seg.duration;
    const std::int64_t end = NearestTick(acc);
    if (end <= (cyc.ends.empty() ? 0 : cyc.ends.back()))
      return InvalidArgument(ctx + ": a gait segment is shorter than the 0.1 ms time grid");
    cyc.ends.push_back(end);
    cyc.contact.push_back(seg.contact);
  }
  // A swing foot's phase time must be shorter than its longest swing in the cycle (a
  // stance may have lasted longer than any stance of the cycle: the start stance).
  for (int f = 0; f < kNumFeet; ++f) {
    std::int64_t longest = 0;
    bool bounded = true;
    for (int i = 0; i < cyc.size(); ++i) {
      if (cyc.contact[i][f] != given[f]) continue;
      std::int64_t run = 0;
      if (cyc.Elapsed(f, cyc.begin(i), &run) < 0) bounded = false;
      longest = std::max(longest, run);
    }
    if (longest == 0 && bounded && !(all_down && given[f]))
      return InvalidArgument("field '" + FootField(f, "in_contact") + "': gait '" + GaitName(gait) + "' never has this foot " +
                             (given[f] ? "in contact" : "in the air"));
    if (!given[f] && bounded && feet[f].phase_time >= TickTime(longest) - 0.5 * kTickSeconds)
      return InvalidArgument("field '" + FootField(f, "phase_time") + "': " + Num(feet[f].phase_time) +
                             " s is beyond the foot's swing phase in gait '" + GaitName(gait) + "' (" +
                             Num(TickTime(longest)) + " s)");
  }
  // Best cycle offset. Two readings of the state at each tau: (A) inside the repeating
  // cycle: every foot's phase time is its elapsed time in the cycle; (B) in the first
  // cycle after a start stance: a foot that has not switched since the cycle began is
  // still in that stance (its phase time at least tau), the others as in (A) but counted
  // from the cycle's start. The misfit is the largest |elapsed - phase_time| (for a foot
  // still in the start stance, max(0, tau - phase_time)); the smallest wins, ties broken
  // by the smallest sum of the misfits, then (A) before (B), then the earliest tau.
  std::int64_t best_tau = -1;
  double best_misfit = std::numeric_limits<double>::infinity(), best_sum = best_misfit;
  bool best_from_start = false;
  int worst_foot = 0;
  bool contact_seen = false;
  for (std::int64_t tau = 0; tau < cyc.length(); ++tau) {
    const int j = cyc.SegmentAt(tau);
    if (cyc.contact[j] != given) continue;
    contact_seen = true;
    for (int reading = 0; reading < 2; ++reading) {
      double misfit = 0.0, sum = 0.0;
      int worst = 0;
      for (int f = 0; f < kNumFeet; ++f) {
        double d = 0.0;
        const std::int64_t e = reading == 0 ? cyc.Elapsed(f, tau, nullptr) : cyc.ElapsedSinceStart(f, tau);
        if (e >= 0) {
          d = std::abs(TickTime(e) - feet[f].phase_time);
        } else if (reading == 1) {
          d = std::max(0.0, TickTime(tau) - feet[f].phase_time);
        }
        sum += d;
        if (d > misfit) misfit = d, worst = f;
      }
      if (misfit < best_misfit - 1e-12 || (misfit < best_misfit + 1e-12 && sum < best_sum - 1e-12))
        best_misfit = misfit, best_sum = sum, best_tau = tau, worst_foot = worst, best_from_start = reading == 1;
    }
  }
  const bool fits = best_tau >= 0 && best_misfit <= kPhaseFitTolerance;
  // Whole-body segments as (end tick, contact), from t = 0.
  std::vector<std::pair<std::int64_t, std::array<bool, kNumFeet>>> segs;
  std::int64_t tau = 0;
  if (!fits) {
    if (!all_down) {
      if (!contact_seen)
        return InvalidArgument("field 'initial_state.feet': no segment of the '" + std::string(GaitName(gait)) +
                               "' cycle has " + ContactList(given, false) + " in the air and " +
                               ContactList(given, true) + " on the ground");
      return InvalidArgument("field '" + FootField(worst_foot, "phase_time") + "': the phase times do not fit the '" +
                             GaitName(gait) + "' cycle: the best fit is off by " + Num(best_misfit) +
                             " s at this foot (at most " + Num(kPhaseFitTolerance) + " s)");
    }
    double stood = feet[0].phase_time;
    for (int f = 1; f < kNumFeet; ++f) stood = std::min(stood, feet[f].phase_time);
    // At least kMinTailSegment: the first lift-off is never at t = 0.
    const std::int64_t rest = NearestTick(std::max(kMinTailSegment, library.initial_stance() - stood));
    segs.push_back({rest, {{true, true, true, true}}});
  } else {
    tau = best_tau;
    s.cycle_offset_ = TickTime(tau);
    for (int f = 0; f < kNumFeet; ++f) {
      const std::int64_t e = best_from_start ? cyc.ElapsedSinceStart(f, tau) : cyc.Elapsed(f, tau, nullptr);
      s.initial_phase_time_[f] = e < 0 ? feet[f].phase_time : TickTime(e);
    }
  }
  const std::int64_t horizon = NearestTick(total_duration);
  const std::int64_t stop = final_stance ? horizon - NearestTick(library.final_stance()) : horizon;
  const std::int64_t start = segs.empty() ? 0 : segs.back().first;
  // The cycle from tau on: segment j's end, shifted so that tau is at `start`.
  int j = cyc.SegmentAt(tau);
  std::int64_t shift = start - tau;  // tick of the cycle's origin on the plan's clock
  bool first = true;
  for (int guard = 0; guard < 1000000; ++guard) {
    const std::int64_t end = cyc.ends[j] + shift;
    if (final_stance) {
      if (end > stop && !first) break;
      segs.push_back({end, cyc.contact[j]});
      if (end >= horizon)
        return InvalidArgument(ctx + ": duration T = " + Num(total_duration) +
                               " s ends before the current gait segment (at " + Num(TickTime(end)) +
                               " s) and a final stance of " + Num(library.final_stance()) + " s");
    } else {
      segs.push_back({std::min(end, horizon), cyc.contact[j]});
      if (end >= horizon) break;
    }
    first = false;
    if (++j == cyc.size()) j = 0, shift += cyc.length();
  }
  if (final_stance) {
    segs.push_back({horizon, {{true, true, true, true}}});
  } else if (segs.size() >= 2) {
    const std::int64_t prev_end = segs[segs.size() - 2].first;
    if (horizon - prev_end < NearestTick(kMinTailSegment)) {
      segs.pop_back();
      segs.back().first = horizon;
    }
  }
  // Per foot, consecutive segments with the same contact merge into one phase.
  s.cycle_ = TickTime(cyc.length());
  s.num_cycles_ = static_cast<int>(std::ceil(static_cast<double>(horizon) / cyc.length()));
  for (int f = 0; f < kNumFeet; ++f) {
    ContactPhases& p = s.phases_[f];
    p.first_in_contact = segs.front().second[f];
    std::int64_t phase_start = 0;
    for (size_t k = 0; k < segs.size(); ++k) {
      const bool last = k + 1 == segs.size();
      if (last || segs[k + 1].second[f] != segs[k].second[f]) {
        p.durations.push_back(TickTime(segs[k].first) - TickTime(phase_start));
        phase_start = segs[k].first;
      }
    }
    if (p.first_in_contact != given[f])
      return Internal(ctx + ": foot " + kFeetNames[f] + " starts in the wrong contact state");
  }
  return s;
}

double GaitSchedule::PhaseTimeAt(int foot, double t, Side side) const {
  const ContactPhases& p = phases_[foot];
  const int k = p.PhaseAt(t, side);
  return t - p.StartTime(k) + (k == 0 ? initial_phase_time_[foot] : 0.0);
}

bool GaitSchedule::ContactAt(int foot, double t) const {
  const ContactPhases& p = phases_[foot];
  return p.InContact(p.PhaseAt(t));
}

}  // namespace vertebra
