#include "vertebra/io/plan_io.h"

#include "../common/atomic_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <utility>

#include "vertebra/common/read_file.h"
#include "json_reader.h"
#include "vertebra/common/finite_json.h"
#include "vertebra/common/limits.h"

namespace vertebra {
namespace {

using json = nlohmann::json;
using internal::Describe;
using internal::Index;
using internal::Num;
using Reader = internal::JsonReader;

// ----------------------------------------------------------------- writing

json NodeSplineToJson(const NodeSpline& s) {
  json nodes = json::array();
  for (int k = 0; k < s.num_nodes(); ++k) {
    const double* b = s.node_block(k);
    nodes.push_back(std::vector<double>(b, b + s.block_size()));
  }
  return {{"dim", s.dim()}, {"node_times", s.node_times()}, {"nodes", std::move(nodes)}};
}

json BlocksToJson(const PhaseSpline& s) {
  json blocks = json::array();
  for (int i = 0; i < s.num_blocks(); ++i) {
    const double* b = s.block(i);
    blocks.push_back(std::vector<double>(b, b + s.block_info(i).size));
  }
  return blocks;
}

// ----------------------------------------------------------------- reading

// Node times and parameter blocks of `spline` from obj[key].
Status ReadNodeSpline(const Reader& rd, const json& root, const char* key, NodeSpline* spline) {
  const json* obj = nullptr;
  VERTEBRA_RETURN_IF_ERROR(rd.Get(root, "", key, &obj));
  const std::string path = key;
  int dim = 0;
  VERTEBRA_RETURN_IF_ERROR(rd.Integer(*obj, path, "dim", spline->dim(), spline->dim(), &dim));
  const json* times = nullptr;
  VERTEBRA_RETURN_IF_ERROR(rd.Get(*obj, path, "node_times", &times));
  std::vector<double> t;
  VERTEBRA_RETURN_IF_ERROR(rd.Numbers(*times, path + ".node_times", spline->num_nodes(), &t));
  for (int k = 0; k < spline->num_nodes(); ++k) {
    if (t[k] != spline->node_time(k))
      return rd.Error(Index(path + ".node_times", k),
                      Num(t[k]) + " differs from the node time the layout gives, " +
                          Num(spline->node_time(k)));
  }
  const json* nodes = nullptr;
  VERTEBRA_RETURN_IF_ERROR(rd.Get(*obj, path, "nodes", &nodes));
  VERTEBRA_RETURN_IF_ERROR(rd.Array(*nodes, path + ".nodes", spline->num_nodes(), "nodes",
                                    " (one per node time)"));
  std::vector<double> b;
  for (int k = 0; k < spline->num_nodes(); ++k) {
    VERTEBRA_RETURN_IF_ERROR(rd.Numbers((*nodes)[k], Index(path + ".nodes", k), spline->block_size(), &b));
    VERTEBRA_RETURN_IF_ERROR(rd.Bounded(b, Index(path + ".nodes", k), limits::kMaxPlanValue));
    std::copy(b.begin(), b.end(), spline->node_block(k));
  }
  return Status::Ok();
}

// Parameter blocks of a phase spline from the array at `path`.
Status ReadBlocks(const Reader& rd, const json& v, const std::string& path, const std::string& why,
                  PhaseSpline* spline) {
  VERTEBRA_RETURN_IF_ERROR(rd.Array(v, path, spline->num_blocks(), "blocks", why));
  std::vector<double> b;
  for (int i = 0; i < spline->num_blocks(); ++i) {
    VERTEBRA_RETURN_IF_ERROR(rd.Numbers(v[i], Index(path, i), spline->block_info(i).size, &b));
    VERTEBRA_RETURN_IF_ERROR(rd.Bounded(b, Index(path, i), limits::kMaxPlanValue));
    std::copy(b.begin(), b.end(), spline->block(i));
  }
  return Status::Ok();
}

Status ReadPhases(const Reader& rd, const json& foot, const std::string& path, double duration,
                  ContactPhases* phases) {
  const json* obj = nullptr;
  VERTEBRA_RETURN_IF_ERROR(rd.Get(foot, path, "phases", &obj));
  const std::string p = path + ".phases";
  VERTEBRA_RETURN_IF_ERROR(rd.Keys(*obj, p, {"first_in_contact", "durations"}));
  VERTEBRA_RETURN_IF_ERROR(rd.Bool(*obj, p, "first_in_contact", &phases->first_in_contact));
  const json* d = nullptr;
  VERTEBRA_RETURN_IF_ERROR(rd.Get(*obj, p, "durations", &d));
  VERTEBRA_RETURN_IF_ERROR(rd.Numbers(*d, p + ".durations", -1, &phases->durations));
  if (phases->durations.empty()) return rd.Error(p + ".durations", "expected at least one phase");
  for (size_t i = 0; i < phases->durations.size(); ++i) {
    if (!(phases->durations[i] > 0.0))
      return rd.Error(Index(p + ".durations", i), "expected a duration > 0 [s], got " +
                                                      Num(phases->durations[i]));
  }
  const double total = phases->TotalDuration();
  if (std::abs(total - duration) > 1e-9 * std::max(1.0, duration))
    return rd.Error(p + ".durations", "sum to " + Num(total) + " s, expected layout.duration = " +
                                          Num(duration) + " s");
  return Status::Ok();
}

Result<LoadedPlan> Parse(const json& root, const RobotModel* model, const std::string& source) {
  const Reader rd(source);
  if (!root.is_object()) return InvalidArgument(source + ": expected a JSON object, got " + Describe(root));
  LoadedPlan plan;
  VERTEBRA_RETURN_IF_ERROR(rd.Keys(root, "", {"schema_version", "status", "robot", "problem", "layout",
                                              "base_position", "base_euler", "torso", "feet"}));

  const json* version = nullptr;
  VERTEBRA_RETURN_IF_ERROR(rd.Get(root, "", "schema_version", &version));
  if (!version->is_number_integer())
    return rd.Error("schema_version", "expected an integer, got " + Describe(*version));
  if (version->get<long long>() != kPlanSchemaVersion)
    return rd.Error("schema_version", "version " + Describe(*version) +
                                          " is not supported; this build reads version " +
                                          std::to_string(kPlanSchemaVersion));
  VERTEBRA_RETURN_IF_ERROR(rd.String(root, "", "status", &plan.status));

  // Robot, checked against the caller's model before anything else.
  const json* robot = nullptr;
  VERTEBRA_RETURN_IF_ERROR(rd.Get(root, "", "robot", &robot));
  VERTEBRA_RETURN_IF_ERROR(rd.Keys(*robot, "robot", {"id", "model_hash", "rigid", "torso_joint_names"}));
  VERTEBRA_RETURN_IF_ERROR(rd.String(*robot, "robot", "id", &plan.robot_id));
  VERTEBRA_RETURN_IF_ERROR(rd.String(*robot, "robot", "model_hash", &plan.model_hash));
  VERTEBRA_RETURN_IF_ERROR(rd.Bool(*robot, "robot", "rigid", &plan.rigid));
  if (model && (plan.robot_id != model->id() || plan.model_hash != model->hash()))
    return FailedPrecondition(source + ": the plan was made for robot '" + plan.robot_id +
                              "' (model hash " + plan.model_hash + ") but the model given is '" +
                              model->id() + "' (model hash " + model->hash() +
                              "); re-plan with this model or load the plan's robot");
  const json* names = nullptr;
  VERTEBRA_RETURN_IF_ERROR(rd.Get(*robot, "robot", "torso_joint_names", &names));
  if (!names->is_array())
    return rd.Error("robot.torso_joint_names", "expected an array of strings, got " + Describe(*names));
  for (size_t i = 0; i < names->size(); ++i) {
    if (!(*names)[i].is_string() || (*names)[i].get<std::string>().empty())
      return rd.Error(Index("robot.torso_joint_names", i),
                      "expected a non-empty string, got " + Describe((*names)[i]));
    plan.torso_joint_names.push_back((*names)[i].get<std::string>());
  }

  const json* problem = nullptr;
  VERTEBRA_RETURN_IF_ERROR(rd.Get(root, "", "problem", &problem));
  if (!problem->is_object()) return rd.Error("problem", "expected an object, got " + Describe(*problem));
  plan.problem = *problem;

  // Layout.
  const json* lj = nullptr;
  VERTEBRA_RETURN_IF_ERROR(rd.Get(root, "", "layout", &lj));
  TrajectoryLayout layout;
  VERTEBRA_RETURN_IF_ERROR(rd.Positive(*lj, "layout", "duration", &layout.duration));
  if (layout.duration > limits::kMaxDuration)
    return rd.Error("layout.duration", "must be at most " + Num(limits::kMaxDuration) + " s, got " + Num(layout.duration));
  VERTEBRA_RETURN_IF_ERROR(rd.Positive(*lj, "layout", "base_node_dt", &layout.base_node_dt));
  VERTEBRA_RETURN_IF_ERROR(rd.Integer(*lj, "layout", "num_torso_joints", 0, 1000, &layout.num_torso_joints));
  VERTEBRA_RETURN_IF_ERROR(rd.Integer(*lj, "layout", "swing_pieces", 1, 1000, &layout.swing_pieces));
  VERTEBRA_RETURN_IF_ERROR(
      rd.Integer(*lj, "layout", "stance_force_pieces", 1, 1000, &layout.stance_force_pieces));
  const int nt = layout.num_torso_joints;
  if (static_cast<int>(plan.torso_joint_names.size()) != nt)
    return rd.Error("robot.torso_joint_names", "has " + std::to_string(plan.torso_joint_names.size()) +
                                                   " names, expected layout.num_torso_joints = " +
                                                   std::to_string(nt));
  if (plan.rigid && nt != 0)
    return rd.Error("layout.num_torso_joints", "expected 0 for a rigid plan (robot.rigid = true), got " +
                                                   std::to_string(nt));
  if (model && !plan.rigid) {
    if (nt != model->num_torso_joints())
      return FailedPrecondition(source + ": field 'layout.num_torso_joints': " + std::to_string(nt) +
                                ", but robot '" + model->id() + "' has " +
                                std::to_string(model->num_torso_joints()) + " torso joints");
    for (int i = 0; i < nt; ++i) {
      if (plan.torso_joint_names[i] != model->joint(i).name)
        return FailedPrecondition(source + ": field '" + Index("robot.torso_joint_names", i) + "': '" +
                                  plan.torso_joint_names[i] + "', but torso joint " + std::to_string(i) +
                                  " of robot '" + model->id() + "' is '" + model->joint(i).name + "'");
    }
  }
  // Base/torso knots: base_position.node_times (base_euler and torso must repeat them).
  {
    const json* bp = nullptr;
    const json* times = nullptr;
    VERTEBRA_RETURN_IF_ERROR(rd.Get(root, "", "base_position", &bp));
    VERTEBRA_RETURN_IF_ERROR(rd.Get(*bp, "base_position", "node_times", &times));
    if (!times->is_array() || times->size() < 2 || times->size() > 1000000)
      return rd.Error("base_position.node_times", "expected an array of 2 to 10^6 times, got " + Describe(*times));
    VERTEBRA_RETURN_IF_ERROR(rd.Numbers(*times, "base_position.node_times", times->size(), &layout.node_times));
  }

  // Contact schedules.
  const json* feet = nullptr;
  VERTEBRA_RETURN_IF_ERROR(rd.Get(root, "", "feet", &feet));
  VERTEBRA_RETURN_IF_ERROR(rd.Array(*feet, "feet", kNumFeet, "feet", " (LF RF LH RH)"));
  std::array<ContactPhases, kNumFeet> phases;
  for (int i = 0; i < kNumFeet; ++i) {
    const std::string path = Index("feet", i);
    std::string name;
    VERTEBRA_RETURN_IF_ERROR(rd.Keys((*feet)[i], path, {"name", "phases", "position_blocks", "force_blocks"}));
    VERTEBRA_RETURN_IF_ERROR(rd.String((*feet)[i], path, "name", &name));
    if (name != FootName(i))
      return rd.Error(path + ".name", "expected '" + std::string(FootName(i)) + "' (feet are LF RF LH RH), got '" +
                                          name + "'");
    VERTEBRA_RETURN_IF_ERROR(ReadPhases(rd, (*feet)[i], path, layout.duration, &phases[i]));
  }

  auto created = Trajectory::Create(layout, phases);
  if (!created.ok()) return created.status().WithContext(source + ": layout and feet[].phases");
  plan.trajectory = std::move(created).value();
  Trajectory& traj = *plan.trajectory;

  VERTEBRA_RETURN_IF_ERROR(ReadNodeSpline(rd, root, "base_position", &traj.base_position()));
  VERTEBRA_RETURN_IF_ERROR(ReadNodeSpline(rd, root, "base_euler", &traj.base_euler()));
  if (nt > 0) {
    VERTEBRA_RETURN_IF_ERROR(ReadNodeSpline(rd, root, "torso", traj.torso()));
  } else if (root.contains("torso") && !root["torso"].is_null()) {
    return rd.Error("torso", "present, but layout.num_torso_joints = 0");
  }
  for (int i = 0; i < kNumFeet; ++i) {
    const std::string path = Index("feet", i);
    const json* blocks = nullptr;
    VERTEBRA_RETURN_IF_ERROR(rd.Get((*feet)[i], path, "position_blocks", &blocks));
    VERTEBRA_RETURN_IF_ERROR(ReadBlocks(rd, *blocks, path + ".position_blocks",
                                        " (from " + path + ".phases and layout.swing_pieces)",
                                        &traj.foot(i)));
    VERTEBRA_RETURN_IF_ERROR(rd.Get((*feet)[i], path, "force_blocks", &blocks));
    VERTEBRA_RETURN_IF_ERROR(ReadBlocks(rd, *blocks, path + ".force_blocks",
                                        " (from " + path + ".phases and layout.stance_force_pieces)",
                                        &traj.force(i)));
  }
  return plan;
}

Result<LoadedPlan> ParseNoThrow(const json& root, const RobotModel* model, const std::string& source) {
  try {
    return Parse(root, model, source);
  } catch (const std::exception& e) {
    return Internal(source + ": unexpected error while reading the plan: " + e.what());
  } catch (...) {
    return Internal(source + ": unexpected error while reading the plan");
  }
}

}  // namespace

json PlanToJson(const Trajectory& trajectory, const RobotModel& model, bool rigid, const json& problem,
                const std::string& status) {
  const TrajectoryLayout& layout = trajectory.layout();
  std::vector<std::string> names;
  for (int i = 0; i < layout.num_torso_joints; ++i)
    names.push_back(i < model.num_torso_joints() ? model.joint(i).name : "torso_joint_" + std::to_string(i));
  json j;
  j["schema_version"] = kPlanSchemaVersion;
  j["status"] = status;
  j["robot"] = {{"id", model.id()}, {"model_hash", model.hash()}, {"rigid", rigid},
                {"torso_joint_names", names}};
  j["problem"] = problem;
  j["layout"] = {{"duration", layout.duration},
                 {"base_node_dt", layout.base_node_dt},
                 {"num_torso_joints", layout.num_torso_joints},
                 {"swing_pieces", layout.swing_pieces},
                 {"stance_force_pieces", layout.stance_force_pieces}};
  j["base_position"] = NodeSplineToJson(trajectory.base_position());
  j["base_euler"] = NodeSplineToJson(trajectory.base_euler());
  if (trajectory.torso()) j["torso"] = NodeSplineToJson(*trajectory.torso());
  json feet = json::array();
  for (int i = 0; i < kNumFeet; ++i) {
    const ContactPhases& p = trajectory.phases(i);
    feet.push_back({{"name", FootName(i)},
                    {"phases", {{"first_in_contact", p.first_in_contact}, {"durations", p.durations}}},
                    {"position_blocks", BlocksToJson(trajectory.foot(i))},
                    {"force_blocks", BlocksToJson(trajectory.force(i))}});
  }
  j["feet"] = std::move(feet);
  return j;
}

Result<std::string> PlanJsonText(const Trajectory& trajectory, const RobotModel& model, bool rigid,
                                 const json& problem, const std::string& status) {
  try {
    const json j = PlanToJson(trajectory, model, rigid, problem, status);
    // What we emit must be readable: run the reader's checks (NaN, sizes, ...).
    auto check = ParseNoThrow(j, &model, "plan.json");
    if (!check.ok()) return check.status();
    VERTEBRA_RETURN_IF_ERROR(CheckFiniteJson(j, "plan.json"));  // also the copied problem
    std::string text;
    try {
      text = j.dump(2);
    } catch (const json::exception& e) {
      return InvalidArgument(std::string("cannot serialize the plan: ") + e.what());
    }
    text += '\n';
    return text;
  } catch (const std::exception& e) {
    return Internal(std::string("unexpected error while serializing the plan: ") + e.what());
  } catch (...) {
    return Internal("unexpected error while serializing the plan");
  }
}

Status WritePlanJson(const std::string& path, const Trajectory& trajectory, const RobotModel& model,
                     bool rigid, const json& problem, const std::string& status) {
  Result<std::string> text = PlanJsonText(trajectory, model, rigid, problem, status);
  if (!text.ok()) {
    return text.status().code() == StatusCode::kInternal ? text.status().WithContext(path)
                                                         : text.status().WithContext("refusing to write " + path);
  }
  return internal::WriteFileAtomically(path, *text);
}

Result<LoadedPlan> PlanFromJson(const json& plan, const RobotModel* model) {
  return ParseNoThrow(plan, model, "plan.json");
}

Result<LoadedPlan> ReadPlanJson(const std::string& path, const RobotModel* model) {
  try {
    std::string text;
    VERTEBRA_RETURN_IF_ERROR(ReadRegularFile(path, limits::kMaxPlanJsonBytes, "plan file", &text));
    json root;
    try {
      root = json::parse(text);
    } catch (const json::parse_error& e) {
      return InvalidArgument(path + ": not valid JSON: " + e.what());
    }
    return ParseNoThrow(root, model, path);
  } catch (const std::exception& e) {
    return Internal(path + ": unexpected error while reading the plan: " + e.what());
  } catch (...) {
    return Internal(path + ": unexpected error while reading the plan");
  }
}

}  // namespace vertebra
