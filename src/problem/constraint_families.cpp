#include "vertebra/problem/constraint_families.h"

namespace vertebra {
namespace {

// Markdown table cell text: '|' escaped.
std::string Cell(const char* text) {
  std::string out;
  for (const char* c = text; *c; ++c) {
    if (*c == '|') out += '\\';
    out += *c;
  }
  return out;
}

}  // namespace

const char* FamilyGroupName(FamilyGroup group) {
  switch (group) {
    case FamilyGroup::kDynamics: return "dynamics";
    case FamilyGroup::kKinematics: return "kinematics";
    case FamilyGroup::kContact: return "contact";
    case FamilyGroup::kBounds: return "bounds";
    case FamilyGroup::kJointLimits: return "joint limits";
    case FamilyGroup::kCount: break;
  }
  return "unknown";
}

std::string FamiliesMarkdownTable() {
  std::string out =
      "| family (`violations` key) | unit | group | on by default | natural violation | dense metrics |\n"
      "|---|---|---|---|---|---|\n";
  for (const FamilyInfo& f : kFamilies) {
    std::string dense;
    for (DenseFamily d : f.dense) {
      if (d == kNoDense) continue;
      dense += (dense.empty() ? "`" : ", `") + std::string(DenseFamilyName(d)) + "`";
    }
    out += "| `" + std::string(f.name) + "` | " + Cell(f.unit) + " | " + FamilyGroupName(f.group) + " | " +
           (f.on_by_default ? (f.group == FamilyGroup::kJointLimits ? "yes (`joint_limits` can turn it off)" : "yes")
                            : "no (`joint_limits`)") +
           " | " + Cell(f.violation) + " | " + dense + " |\n";
  }
  out += "\n| dense metric (`dense` key) | unit | value at one sample | tolerance |\n|---|---|---|---|\n";
  // The option that sets each tolerance, found by probing a config: the field
  // a metric reads changes when that option changes.
  for (const DenseFamilyInfo& d : kDenseFamilies) {
    ProblemConfig probe;
    const double base = d.tolerance(probe);
    const char* option = "?";
    struct Field {
      const char* path;
      double* value;
    };
    const Field fields[] = {
        {"dense_check.tolerance.dynamics_linear", &probe.dense_tol_dynamics_linear},
        {"dense_check.tolerance.dynamics_angular", &probe.dense_tol_dynamics_angular},
        {"dense_check.tolerance.position", &probe.dense_tol_position},
        {"dense_check.tolerance.angle", &probe.dense_tol_angle},
        {"dense_check.tolerance.force", &probe.dense_tol_force},
        {"dense_check.tolerance.torso_velocity", &probe.dense_tol_torso_velocity},
        {"dense_check.tolerance.torso_acceleration", &probe.dense_tol_torso_acceleration},
        {"joint_limits.dense_tolerance.position", &probe.joint_limits.dense_tol_position},
        {"joint_limits.dense_tolerance.velocity", &probe.joint_limits.dense_tol_velocity},
        {"joint_limits.dense_tolerance.torque", &probe.joint_limits.dense_tol_torque},
    };
    for (const Field& field : fields) {
      const double keep = *field.value;
      *field.value = keep * 2.0 + 1.0;
      const bool reads = d.tolerance(probe) != base;
      *field.value = keep;
      if (reads) {
        option = field.path;
        break;
      }
    }
    out += "| `" + std::string(d.name) + "` | " + Cell(d.unit) + " | " + Cell(d.value) + " | `" + option + "` |\n";
  }
  return out;
}

}  // namespace vertebra
