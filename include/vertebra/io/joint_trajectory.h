// A plan converted to joint space (the output of ik/plan_to_joints.h) and its
// file, joints.csv (schema: include/vertebra/ik/joints_schema.md).
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "vertebra/common/status.h"
#include "vertebra/model/robot_model.h"

namespace vertebra {

// The whole converted plan: columns are samples.
struct JointTrajectory {
  std::vector<std::string> joint_names;
  std::vector<int> leg_joint_feet;  // per joint: foot index, or -1 for torso joints
  std::vector<double> t;
  Eigen::MatrixXd q, qd, qdd, tau;  // num_joints x num_samples; tau: full-body
  Eigen::MatrixXd tau_qs, q_needed; // as JointSample (not in joints.csv, nor in the service reply)
  std::vector<std::array<bool, kNumFeet>> contact;
  nlohmann::json summary;           // see joints_schema.md (io/joints_summary.h)
  int num_samples() const { return static_cast<int>(t.size()); }
};

// joints.csv (schema: joints_schema.md). Refuses a non-finite number, naming
// its column and time. Errors name the path.
Status WriteJointsCsv(const std::string& path, const JointTrajectory& joints);

}  // namespace vertebra
