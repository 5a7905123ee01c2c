// The problem as JSON: every option of problem_options.h at its problem-file
// path plus the structured keys (terrain, goal, reference, joint_limits). Stored
// verbatim under "problem" in plan.json (schemas.md) and echoed by the service.
#pragma once

#include <nlohmann/json.hpp>

#include "vertebra/problem/problem_config.h"

namespace vertebra {

// Absent optionals and an empty gaits_file are left out; the reference block
// only with points.
nlohmann::json ProblemConfigToJson(const ProblemConfig& config);

}  // namespace vertebra
