#include "vertebra/service/plan_service.h"

#include <cmath>
#include <set>
#include <sstream>

#include "vertebra/problem/gait.h"
#include "vertebra/terrain/height_map.h"
#include "vertebra/terrain/terrain_factory.h"

namespace vertebra::service {
namespace {

std::string Clip(const std::string& s) { return s.size() > 40 ? s.substr(0, 37) + "..." : s; }

std::string Num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

// Collects the first error and the field it names.
class Checker {
 public:
  bool ok() const { return status_.ok(); }
  const Status& status() const { return status_; }
  const std::string& field() const { return field_; }

  void Fail(const std::string& field, const std::string& what) {
    if (!ok()) return;
    field_ = field;
    status_ = InvalidArgument("field '" + field + "': " + what);
  }
  void FailWith(const std::string& field, const Status& status) {
    if (!ok()) return;
    field_ = field;
    status_ = InvalidArgument("field '" + field + "': " + status.message());
  }
  void Id(const std::string& field, const std::string& s, bool allow_empty) {
    if (s.size() > kMaxIdLength) {
      Fail(field, std::to_string(s.size()) + " characters, expected at most " + std::to_string(kMaxIdLength));
    } else if (!allow_empty && s.empty()) {
      Fail(field, "must not be empty");
    } else {
      for (unsigned char c : s) {
        if (c < 0x20 || c == 0x7f) {
          Fail(field, "contains a control character");
          break;
        }
      }
    }
  }

 private:
  Status status_;
  std::string field_;
};

std::string FieldFromMessage(const std::string& message) {
  const std::string key = "field '";
  const size_t a = message.find(key);
  if (a == std::string::npos) return "";
  const size_t b = message.find('\'', a + key.size());
  if (b == std::string::npos) return "";
  return message.substr(a + key.size(), b - a - key.size());
}

}  // namespace

const char* PlanCodeName(int32_t code) {
  switch (code) {
    case kPlanOk: return "success";
    case kPlanInternal: return "internal_error";
    case kPlanBadRequest: return "bad_request";
    case kPlanInfeasible: return "infeasible";
    case kPlanTimeLimit: return "time_limit";
    case kPlanBusy: return "busy";
    case kPlanCancelled: return "cancelled";
    default: return "unknown";
  }
}

Result<PlanService::Request> MakePlanRequest(const ProblemConfig& c, double deadline_s,
                                             const std::string& request_id) {
  if (!c.gaits_file.empty()) {
    return InvalidArgument("field 'gaits_file': cannot be sent to a server (servers use the built-in gait durations)");
  }
  ProblemConfig sent = c;
  if (!c.terrain_params.file.empty()) {  // servers read no files: the height map goes inline
    auto map = HeightMapTerrain::LoadFile(c.terrain_params.file);
    if (!map.ok()) return map.status().WithContext("field 'terrain.file'");
    auto g = std::make_shared<HeightMapGrid>();
    g->origin_x = (*map)->origin_x();
    g->origin_y = (*map)->origin_y();
    g->resolution = (*map)->resolution();
    g->rows = (*map)->rows();
    g->cols = (*map)->cols();
    for (int j = 0; j < g->rows; ++j)
      for (int i = 0; i < g->cols; ++i) g->heights.push_back((*map)->sample(i, j));
    if ((*map)->friction_coefficient() && !c.terrain_params.values.count("friction_coefficient"))
      sent.terrain_params.values["friction_coefficient"] = *(*map)->friction_coefficient();
    sent.terrain_params.file.clear();
    sent.terrain_params.grid = g;
  }
  PlanService::Request r;
  r.request_id(request_id);
  r.robot(c.robot);
  r.problem_yaml(ProblemConfigToYaml(sent));
  if (r.problem_yaml().size() > kMaxProblemYamlBytes) {
    return InvalidArgument("field 'problem_yaml': the problem is " + std::to_string(r.problem_yaml().size()) +
                           " bytes as YAML, at most " + std::to_string(kMaxProblemYamlBytes) +
                           " can be sent (a smaller height map?)");
  }
  r.deadline_s(deadline_s);
  return r;
}

Result<ProblemConfig> PlanRequestToConfig(const PlanService::Request& r, std::string* field) {
  Checker k;
  ProblemConfig c;
  auto fail = [&]() -> Result<ProblemConfig> {
    if (field) *field = k.field();
    return k.status();
  };
  k.Id("request_id", r.request_id(), true);
  k.Id("robot", r.robot(), true);
  if (r.problem_yaml().size() > kMaxProblemYamlBytes)
    k.Fail("problem_yaml", std::to_string(r.problem_yaml().size()) + " bytes, expected at most " +
                               std::to_string(kMaxProblemYamlBytes));
  if (!(r.deadline_s() >= 0.0 && r.deadline_s() <= kMaxDeadlineS))
    k.Fail("deadline_s", "must be in [0, " + Num(kMaxDeadlineS) + "] s (0: server default), got " + Num(r.deadline_s()));
  k.Id("warm_start_id", r.warm_start_id(), true);
  if (!(r.warm_start_elapsed() >= 0.0 && r.warm_start_elapsed() <= kMaxWarmStartElapsedS))
    k.Fail("warm_start_elapsed", "must be a time in [0, " + Num(kMaxWarmStartElapsedS) + "] s, got " +
                                     Num(r.warm_start_elapsed()));
  else if (r.warm_start_id().empty() && r.warm_start_elapsed() != 0.0)
    k.Fail("warm_start_elapsed", "given (" + Num(r.warm_start_elapsed()) + " s) without warm_start_id");
  if (!k.ok()) return fail();

  // The problem: the problem-file schema and loader, nothing else.
  if (!r.robot().empty()) c.robot = r.robot();
  Status loaded = ParseProblemYaml(r.problem_yaml().empty() ? "{}" : r.problem_yaml(), "problem_yaml", &c);
  if (loaded.ok() && !c.gaits_file.empty())
    loaded = InvalidArgument("field 'gaits_file': servers read no files named by a request");
  if (loaded.ok() && !c.terrain_params.file.empty())
    loaded = InvalidArgument("field 'terrain.file': servers read no files named by a request; give the "
                             "height map inline (terrain.grid)");
  if (loaded.ok() && !GaitTypeFromName(c.gait).ok()) {
    std::string names;
    for (GaitType g : AllGaits()) names += std::string(names.empty() ? "" : ", ") + GaitName(g);
    loaded = InvalidArgument("field 'gait': unknown gait '" + Clip(c.gait) + "', expected one of " + names);
  }
  if (loaded.ok()) {  // unknown terrain names and parameters, bad inline height maps
    auto made = MakeTerrain(c.terrain, c.terrain_params);
    if (!made.ok()) {
      const std::string inner = FieldFromMessage(made.status().message());
      const std::string f = inner.empty() || inner == "name" ? "terrain" : "terrain." + inner;
      loaded = InvalidArgument("field '" + f + "': " + made.status().message());
    }
  }
  // The number of trajectory rows a reply would carry.
  if (loaded.ok() && c.duration * c.output_rate > 1e6)
    loaded = InvalidArgument("field 'output.rate': duration * output.rate must be at most 1e6 samples");
  if (!loaded.ok()) {
    const std::string inner = FieldFromMessage(loaded.message());
    k.Fail(inner.empty() ? "problem_yaml" : "problem_yaml." + inner, loaded.message());
    return fail();
  }
  if (!r.robot().empty() && c.robot != r.robot()) {
    k.Fail("robot", "'" + r.robot() + "' differs from problem_yaml's robot '" + Clip(c.robot) + "'");
    return fail();
  }
  if (field) field->clear();
  return c;
}

std::string GoalIdHex(const std::array<uint8_t, 16>& uuid) {
  static const char* kHex = "0123456789abcdef";
  std::string out;
  for (uint8_t b : uuid) out += kHex[b >> 4], out += kHex[b & 15];
  return out;
}

PlanService::Request PlanRequestFromGoal(const vertebra_msgs::action::Plan_Goal& g, const std::string& request_id) {
  PlanService::Request r;
  r.target(g.target());
  r.request_id(request_id);
  r.robot(g.robot());
  r.problem_yaml(g.problem_yaml());
  r.deadline_s(g.deadline_s());
  r.warm_start_id(g.warm_start_id());
  r.warm_start_elapsed(g.warm_start_elapsed());
  r.omit_csv(g.omit_csv());
  return r;
}

}  // namespace vertebra::service
