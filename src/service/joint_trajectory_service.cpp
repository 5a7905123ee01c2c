#include "vertebra/service/joint_trajectory_service.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include <nlohmann/json.hpp>

#include "vertebra/service/plan_service.h"
#include "vertebra/io/plan_io.h"

namespace vertebra::service {
namespace {

using json = nlohmann::json;

std::string Num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

// The first error of a request: its field and message ("field 'F': what").
struct Rejection {
  int32_t code = kPlanOk;
  std::string field, message;
  bool ok() const { return code == kPlanOk; }
};

Rejection Bad(const std::string& field, const std::string& what) {
  return {kPlanBadRequest, field, "field '" + field + "': " + what};
}

// An option that is 0 for "default" or else finite and in [lo, hi].
Rejection CheckOption(const char* field, double v, double lo, double hi, const char* unit) {
  if (!std::isfinite(v)) return Bad(field, "must be a finite number, got " + Num(v));
  if (v == 0.0) return {};
  if (v < lo || v > hi)
    return Bad(field, "must be 0 (default) or in [" + Num(lo) + ", " + Num(hi) + "]" + unit + ", got " + Num(v));
  return {};
}

// plan_io's messages ("plan.json: field 'layout.duration': ...", "plan.json:
// missing field 'feet'", the robot / hash mismatch) as a request field under
// plan_json and a message naming it.
Rejection PlanError(const Status& status, const std::string& plan_robot, const RobotModel* model) {
  std::string m = status.message();
  const std::string prefix = "plan.json: ";
  if (m.rfind(prefix, 0) == 0) m = m.substr(prefix.size());
  for (const std::string key : {"missing field '", "field '"}) {
    const size_t a = m.find(key);
    if (a == std::string::npos) continue;
    const size_t b = m.find('\'', a + key.size());
    if (b == std::string::npos) continue;
    const std::string inner = m.substr(a + key.size(), b - a - key.size());
    const std::string field = "plan_json." + inner;
    std::string rest = m.substr(b + 1);
    if (rest.rfind(": ", 0) == 0) rest = rest.substr(2);
    if (key == "missing field '") rest = "missing";
    return Bad(field, rest);
  }
  if (m.find("the plan was made for robot") != std::string::npos)
    return Bad(model != nullptr && plan_robot == model->id() ? "plan_json.robot.model_hash" : "plan_json.robot.id", m);
  if (m.rfind("layout and feet[].phases", 0) == 0) return Bad("plan_json.layout", m);
  return Bad("plan_json", m);
}

std::string LoadedList(const std::map<std::string, RobotModelPtr>& robots) {
  std::string s;
  for (const auto& [id, model] : robots) s += (s.empty() ? "" : ", ") + id;
  return s;
}

Rejection Convert(const std::map<std::string, RobotModelPtr>& robots, const JointTrajectoryService::Request& r,
                  JointTrajectoryService::Response* out, std::string* robot_used, int threads) {
  // Options: finite, 0 (default) or in range.
  Rejection k;
  if (!(k = CheckOption("rate_hz", r.rate_hz(), 1e-9, kMaxJointTrajectoryRateHz, " Hz")).ok()) return k;
  if (!(k = CheckOption("collocation_dt", r.collocation_dt(), kMinCollocationDt, limits::kMaxDuration, " s")).ok())
    return k;
  if (!(k = CheckOption("sigma_min", r.sigma_min(), 1e-12, limits::kMaxIkThreshold, " m/rad")).ok()) return k;
  if (!(k = CheckOption("condition_max", r.condition_max(), 1e-12, limits::kMaxIkThreshold, "")).ok()) return k;
  if (r.robot().size() > kMaxIdLength)
    return Bad("robot", std::to_string(r.robot().size()) + " characters, expected at most " +
                            std::to_string(kMaxIdLength));
  for (unsigned char c : r.robot())
    if (c < 0x20 || c == 0x7f) return Bad("robot", "contains a control character");
  if (r.plan_json().empty()) return Bad("plan_json", "is empty; expected the text of a plan.json");
  if (r.plan_json().size() > kMaxPlanJsonBytes)
    return Bad("plan_json", std::to_string(r.plan_json().size()) + " bytes, expected at most " +
                                std::to_string(kMaxPlanJsonBytes) + " (16 MiB)");

  // The plan: JSON syntax, then its robot, then every field against the model.
  json root;
  try {
    root = json::parse(r.plan_json());
  } catch (const json::parse_error& e) {
    return Bad("plan_json", std::string("not valid JSON: ") + e.what());
  }
  std::string plan_robot;
  if (root.is_object() && root.contains("robot") && root["robot"].is_object() && root["robot"].contains("id") &&
      root["robot"]["id"].is_string()) {
    plan_robot = root["robot"]["id"].get<std::string>();
  } else {
    // Let the plan reader name the first field at fault (it fails at robot.id at the latest).
    auto plain = PlanFromJson(root, nullptr);
    if (!plain.ok()) return PlanError(plain.status(), "", nullptr);
    return Bad("plan_json.robot.id", "missing");
  }
  const std::string robot = r.robot().empty() ? plan_robot : r.robot();
  if (!r.robot().empty() && r.robot() != plan_robot)
    return Bad("robot", "'" + r.robot() + "', but the plan (plan_json.robot.id) was made for robot '" +
                            plan_robot.substr(0, kMaxIdLength) + "'");
  const auto found = robots.find(robot);
  if (found == robots.end())
    return Bad(r.robot().empty() ? "plan_json.robot.id" : "robot",
               "'" + robot.substr(0, kMaxIdLength) + "' is not loaded by this server (loaded: " + LoadedList(robots) +
                   ")");
  const RobotModelPtr& model = found->second;
  *robot_used = robot;
  auto plan = PlanFromJson(root, model.get());
  if (!plan.ok()) return PlanError(plan.status(), plan_robot, model.get());

  PlanToJointsOptions opt;
  opt.rate_hz = r.rate_hz() > 0 ? r.rate_hz() : kDefaultJointTrajectoryRateHz;
  opt.singular_sigma_min = r.sigma_min() > 0 ? r.sigma_min() : kDefaultSingularSigmaMin;
  opt.singular_condition = r.condition_max() > 0 ? r.condition_max() : kDefaultSingularCondition;
  opt.model_accuracy = r.model_accuracy();
  opt.threads = std::max(1, threads);
  std::string dt_field = "collocation_dt";
  opt.collocation_dt = kDefaultCollocationDt;
  if (r.collocation_dt() > 0) {
    opt.collocation_dt = r.collocation_dt();
  } else if (plan->problem.is_object() && plan->problem.contains("discretization") &&
             plan->problem["discretization"].is_object() &&
             plan->problem["discretization"].contains("dynamics_dt") &&
             plan->problem["discretization"]["dynamics_dt"].is_number()) {
    // As vertebra-ik: the plan's own collocation spacing.
    opt.collocation_dt = plan->problem["discretization"]["dynamics_dt"].get<double>();
    dt_field = "plan_json.problem.discretization.dynamics_dt";
  }
  const double T = plan->trajectory->duration();
  if (!std::isfinite(opt.collocation_dt) || !(opt.collocation_dt >= kMinCollocationDt))
    return Bad(dt_field, "collocation spacing " + Num(opt.collocation_dt) + " s, expected at least " +
                             Num(kMinCollocationDt) + " s");

  // Reply size, before converting anything: N = ceil(T * rate) + 1 samples at most.
  const double samples = std::ceil(T * opt.rate_hz) + 1.0;
  const double joints = model->num_joints();
  const double values = samples * joints * 4.0;
  if (samples > static_cast<double>(kMaxJointTrajectorySamples) ||
      values > static_cast<double>(kMaxJointTrajectoryValues))
    return Bad("rate_hz", Num(opt.rate_hz) + " Hz over the plan's " + Num(T) + " s gives " + Num(samples) +
                              " samples x " + Num(joints) + " joints x 4 (q, qd, qdd, tau) = " + Num(values) +
                              " values; a reply holds at most " + std::to_string(kMaxJointTrajectorySamples) +
                              " samples and " + std::to_string(kMaxJointTrajectoryValues) +
                              " values: lower rate_hz");
  if (T / opt.collocation_dt + 1.0 > static_cast<double>(kMaxJointTrajectorySamples))
    return Bad(dt_field, Num(opt.collocation_dt) + " s over " + Num(T) + " s gives more than " +
                             std::to_string(kMaxJointTrajectorySamples) + " collocation points");

  auto jt = PlanToJoints(model, *plan->trajectory, opt);
  if (!jt.ok()) {
    if (jt.status().code() == StatusCode::kInvalidArgument || jt.status().code() == StatusCode::kFailedPrecondition)
      return Bad("plan_json", jt.status().message());
    return {kPlanInternal, "", "conversion failed: " + jt.status().message()};
  }

  // Sample-major joint data: the column-major J x N matrices' own memory order.
  const int N = jt->num_samples();
  auto flat = [](const Eigen::MatrixXd& m) { return std::vector<double>(m.data(), m.data() + m.size()); };
  out->joint_names(jt->joint_names);
  out->joint_feet(std::vector<int32_t>(jt->leg_joint_feet.begin(), jt->leg_joint_feet.end()));
  out->t(jt->t);
  out->q(flat(jt->q));
  out->qd(flat(jt->qd));
  out->qdd(flat(jt->qdd));
  out->tau(flat(jt->tau));
  std::vector<bool> contact(static_cast<size_t>(N) * kNumFeet);
  for (int s = 0; s < N; ++s)
    for (int f = 0; f < kNumFeet; ++f) contact[static_cast<size_t>(s) * kNumFeet + f] = jt->contact[s][f];
  out->contact(std::move(contact));
  out->summary_json(jt->summary.dump(2));

  const json& ik = jt->summary["ik"];
  const long unreachable = ik.value("unreachable_samples", 0L), clamped = ik.value("limit_clamped_samples", 0L);
  // As vertebra-ik's exit 3: the joint-limit verdict (summary.joint_limits).
  const JointLimitVerdict verdict = JointLimitVerdictOf(jt->summary);
  if (unreachable > 0 || clamped > 0) {
    return {kPlanInfeasible, "",
            std::to_string(N) + " samples converted; some foot was unreachable at " + std::to_string(unreachable) +
                " and held at a joint limit at " + std::to_string(clamped) + " of them (see summary.ik)" +
                (verdict.within ? "" : "; " + verdict.message)};
  }
  if (!verdict.within) return {kPlanInfeasible, "", std::to_string(N) + " samples converted; " + verdict.message};
  return {kPlanOk, "", std::to_string(N) + " samples converted; every foot reached, within every joint limit"};
}

}  // namespace

const char* JointTrajectoryCodeName(int32_t code) {
  return code == kPlanInfeasible ? "beyond_limits" : PlanCodeName(code);
}

JointTrajectoryService::Request MakeJointTrajectoryRequest(std::string plan_json, double rate_hz) {
  JointTrajectoryService::Request r;
  r.plan_json(std::move(plan_json));
  r.rate_hz(rate_hz);
  r.collocation_dt(0.0);
  r.sigma_min(kDefaultSingularSigmaMin);
  r.condition_max(kDefaultSingularCondition);
  r.model_accuracy(true);
  return r;
}

Status ConvertJointTrajectoryRequest(const std::map<std::string, RobotModelPtr>& robots,
                                     const JointTrajectoryService::Request& request,
                                     JointTrajectoryService::Response* response, std::string* robot,
                                     int threads) {
  Rejection result;
  std::string used;
  try {
    result = Convert(robots, request, response, &used, threads);
  } catch (const std::exception& e) {
    result = {kPlanInternal, "", std::string("internal error: ") + e.what()};
  }
  if (result.code == kPlanBadRequest || result.code == kPlanInternal) {
    // No partial joint data with an error.
    *response = JointTrajectoryService::Response();
  }
  if (robot != nullptr) *robot = used;
  response->code(result.code);
  response->error_field(result.field);
  response->message(result.message);
  if (result.code == kPlanBadRequest) return InvalidArgument(result.message);
  if (result.code == kPlanInternal) return Internal(result.message);
  return Status::Ok();
}

Result<JointTrajectory> JointTrajectoryFromResponse(const JointTrajectoryService::Response& r) {
  if (r.code() != kPlanOk && r.code() != kPlanInfeasible)
    return FailedPrecondition("the reply carries no joint trajectory (code " + std::to_string(r.code()) + " " +
                              PlanCodeName(r.code()) + ": " + r.message() + ")");
  JointTrajectory jt;
  const size_t J = r.joint_names().size(), N = r.t().size();
  if (J == 0) return InvalidArgument("reply field 'joint_names': empty");
  if (N == 0) return InvalidArgument("reply field 't': empty");
  if (r.joint_feet().size() != J)
    return InvalidArgument("reply field 'joint_feet': " + std::to_string(r.joint_feet().size()) +
                           " entries, expected one per joint (" + std::to_string(J) + ")");
  for (size_t j = 0; j < J; ++j)
    if (r.joint_feet()[j] < -1 || r.joint_feet()[j] >= kNumFeet)
      return InvalidArgument("reply field 'joint_feet[" + std::to_string(j) + "]': " +
                             std::to_string(r.joint_feet()[j]) + ", expected -1..3");
  jt.joint_names = r.joint_names();
  jt.leg_joint_feet.assign(r.joint_feet().begin(), r.joint_feet().end());
  jt.t = r.t();
  const std::pair<const char*, const std::vector<double>*> arrays[] = {
      {"q", &r.q()}, {"qd", &r.qd()}, {"qdd", &r.qdd()}, {"tau", &r.tau()}};
  Eigen::MatrixXd* mats[] = {&jt.q, &jt.qd, &jt.qdd, &jt.tau};
  for (int a = 0; a < 4; ++a) {
    const std::vector<double>& v = *arrays[a].second;
    if (v.size() != N * J)
      return InvalidArgument(std::string("reply field '") + arrays[a].first + "': " + std::to_string(v.size()) +
                             " values, expected samples x joints = " + std::to_string(N * J));
    // Sample-major on the wire -> one column per sample.
    *mats[a] = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor>>(
        v.data(), static_cast<Eigen::Index>(J), static_cast<Eigen::Index>(N));
  }
  if (r.contact().size() != N * kNumFeet)
    return InvalidArgument("reply field 'contact': " + std::to_string(r.contact().size()) +
                           " values, expected samples x 4 = " + std::to_string(N * kNumFeet));
  jt.contact.resize(N);
  for (size_t k = 0; k < N; ++k)
    for (int f = 0; f < kNumFeet; ++f) jt.contact[k][f] = r.contact()[k * kNumFeet + f];
  try {
    jt.summary = json::parse(r.summary_json());
  } catch (const json::parse_error& e) {
    return InvalidArgument(std::string("reply field 'summary_json': not valid JSON: ") + e.what());
  }
  if (!jt.summary.is_object()) return InvalidArgument("reply field 'summary_json': expected a JSON object");
  return jt;
}

}  // namespace vertebra::service
