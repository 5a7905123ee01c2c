// plan.json: the serialized plan that the solver binary writes and the IK tool
// and the DDS service read (schema: schemas.md next to this header).
//
// A plan file holds everything needed to re-evaluate the plan exactly: the
// robot (id, RobotModel::hash(), rigid flag, torso joint names), the problem
// as the caller describes it (stored verbatim), the trajectory layout, each
// foot's contact schedule, and every parameter block of every spline of the
// Trajectory (trajectory.h). Doubles round-trip bit for bit: the writer emits
// the shortest decimal that parses back to the same double.
//
// Errors (never exceptions) name the file and the JSON field path:
//   "plan.json: field 'base_position.nodes[3]': expected 6 numbers".
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vertebra/common/status.h"
#include "vertebra/model/robot_model.h"
#include "vertebra/problem/trajectory.h"

namespace vertebra {

constexpr int kPlanSchemaVersion = 2;  // 2: knots at phase switches (node_times from the file)

// The plan as JSON. `problem` is stored verbatim under "problem" (it should be
// a JSON object; WritePlanJson rejects anything else). `status` is a free-form
// outcome label such as "success" or "best_iterate". The torso joint names are
// those of the first trajectory.num_torso_joints() joints of `model` (torso
// joints come first, notation.md). Non-finite parameters come out as null;
// WritePlanJson refuses them, PlanFromJson rejects them.
nlohmann::json PlanToJson(const Trajectory& trajectory, const RobotModel& model, bool rigid,
                          const nlohmann::json& problem, const std::string& status);

// Writes PlanToJson(...) to `path` (via a temporary file renamed into place, so
// a reader never sees half a plan). Fails, naming the field, if a parameter is
// not finite or `problem` is not an object; fails naming the path on I/O errors.
Status WritePlanJson(const std::string& path, const Trajectory& trajectory, const RobotModel& model,
                     bool rigid, const nlohmann::json& problem, const std::string& status);

// The text WritePlanJson writes (PlanToJson(...) after the reader's checks,
// dumped with 2-space indent and a final newline), for callers that send the
// plan rather than write it (the DDS service): equal to the file by
// construction. Fails, naming the field, as WritePlanJson does.
Result<std::string> PlanJsonText(const Trajectory& trajectory, const RobotModel& model, bool rigid,
                                 const nlohmann::json& problem, const std::string& status);

struct LoadedPlan {
  std::unique_ptr<Trajectory> trajectory;  // rebuilt with Trajectory::Create, parameters restored
  std::string robot_id;
  std::string model_hash;                  // RobotModel::hash() of the writer's model
  std::string status;                      // the writer's outcome label
  bool rigid = false;
  nlohmann::json problem;                  // as passed to PlanToJson
  std::vector<std::string> torso_joint_names;  // one per torso spline dimension
};

// Parses and validates a plan (schema_version, presence and type of every field,
// sizes of every array against the layout, finiteness of every number, contact
// schedules summing to the duration, node times equal to those the layout gives).
// If `model` is not null, a plan whose robot id or model hash differs is rejected
// (kFailedPrecondition, naming both ids and both hashes), as is one whose torso
// joints do not match the model's. Error messages start with "plan.json: ".
Result<LoadedPlan> PlanFromJson(const nlohmann::json& plan, const RobotModel* model);

// Reads and parses the file; messages start with the path instead of "plan.json".
// A missing file is kNotFound, text that is not JSON is kInvalidArgument.
Result<LoadedPlan> ReadPlanJson(const std::string& path, const RobotModel* model);

}  // namespace vertebra
