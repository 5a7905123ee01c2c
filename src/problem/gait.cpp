#include "vertebra/problem/gait.h"

#include <cmath>
#include <fstream>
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

Result<GaitSchedule> GaitSchedule::Generate(GaitType gait, double total_duration,
                                            const GaitLibrary& library) {
  const std::string ctx = std::string("gait schedule '") + GaitName(gait) + "'";
  if (!std::isfinite(total_duration) || !(total_duration > 0.0))
    return InvalidArgument(ctx + ": total duration T = " + Num(total_duration) +
                           ", expected a finite duration > 0 [s]");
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

bool GaitSchedule::ContactAt(int foot, double t) const {
  const ContactPhases& p = phases_[foot];
  return p.InContact(p.PhaseAt(t));
}

}  // namespace vertebra
