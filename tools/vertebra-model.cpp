// vertebra-model: prints a robot's centroidal quantities as JSON, for checking
// a robot description against other dynamics libraries.
#include <cmath>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli_checks.h"
#include "vertebra/common/finite_json.h"
#include "vertebra/common/limits.h"
#include "vertebra/common/read_file.h"
#include "vertebra/common/euler.h"
#include "vertebra/model/centroidal_momentum.h"
#include "vertebra/model/robot_model.h"
#include "vertebra/model/tree_kinematics.h"

namespace {

constexpr const char* kConventions = R"(Conventions (include/vertebra/notation.md):
  Every 6-vector puts the angular part first, the linear part second.
  q   = (roll, pitch, yaw, x, y, z, joints...): ZYX Euler angles theta_IB [rad] with
        R_IB = Rz(yaw) Ry(pitch) Rx(roll), base position r_IB in I [m], then the joints
        in "joint_names" order (torso joints, then legs LF RF LH RH, hip to foot).
  qd  = (omega_IB_B, v_IB_B, joint rates): base angular and linear velocity in the
        base frame B [rad/s, m/s] (v_IB_B = R_IB^T d/dt r_IB), then joint rates.
  qdd = d/dt qd, component-wise (base spatial acceleration in B, joint accelerations).
  h_G = (k_G, l_G): angular momentum about the CoM and linear momentum, in I.
  A_G (6 x nv) maps qd to h_G; dA_G = d/dt A_G; dh_G = A_G qdd + dA_G qd.
  "cd" uses every link (nv = 6 + all joints); "trbd" lumps each leg into its torso
  segment at the nominal leg posture (nv = 6 + torso joints; leg entries of the
  state are ignored).
state.json: {"q": [...], "qd": [...], "qdd": [...]}, each of size 6 + joints;
  any omitted vector defaults to the nominal standing posture at rest (base at the
  nominal height).)";

nlohmann::json Matrix(const Eigen::MatrixXd& M) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < M.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < M.cols(); ++c) row.push_back(M(r, c));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json Vector(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

// Reads an optional vector of the given size; returns false with a message.
bool ReadVector(const nlohmann::json& j, const char* key, int size, Eigen::VectorXd* out, std::string* err) {
  if (!j.contains(key)) return true;
  const auto& a = j[key];
  if (!a.is_array() || static_cast<int>(a.size()) != size) {
    *err = std::string("state: field '") + key + "': expected an array of " + std::to_string(size) + " numbers";
    return false;
  }
  for (int i = 0; i < size; ++i) {
    if (!a[i].is_number()) {
      *err = std::string("state: field '") + key + "[" + std::to_string(i) + "]': expected a number";
      return false;
    }
    (*out)[i] = a[i].get<double>();
    if (!std::isfinite((*out)[i])) {
      *err = std::string("state: field '") + key + "[" + std::to_string(i) + "]': must be finite";
      return false;
    }
    // Positions [m], angles [rad] and their rates: |v| <= limits::kMaxPlanValue.
    if (std::abs((*out)[i]) > vertebra::limits::kMaxPlanValue) {
      *err = std::string("state: field '") + key + "[" + std::to_string(i) + "]': " + vertebra::ShortestDecimal((*out)[i]) +
             " is outside [-1e9, 1e9]";
      return false;
    }
  }
  return true;
}

nlohmann::json Centroidal(const vertebra::RigidBodyTree& tree, const vertebra::Mat3& R, const Eigen::VectorXd& q_tree,
                          const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) {
  using namespace vertebra;
  const int nj = tree.num_joints();
  TreeData d(tree);
  CalcTreePositions(tree, q_tree, &d);
  CalcTreeVelocities(tree, qd.segment(6, nj), &d);
  Eigen::MatrixXd A(6, tree.nv()), Ad(6, tree.nv());
  CalcCentroidalMomentumMatrix(tree, &d, R, qd.head<3>(), A, Ad);
  const Eigen::VectorXd v = qd.head(6 + nj), a = qdd.head(6 + nj);
  nlohmann::json out;
  out["A_G"] = Matrix(A);
  out["dA_G"] = Matrix(Ad);
  out["h_G"] = Vector(A * v);
  out["dh_G"] = Vector(A * a + Ad * v);
  out["mass"] = d.mass;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace vertebra;
  CLI::App app{std::string("Prints a robot's joint names, mass, CoM and centroidal momentum matrices "
                           "(CD and TRBD) as JSON.\n\n") + kConventions};
  std::string robot = "spot_articulated";
  std::string state_path;
  app.add_option("--robot", robot, "robot id (config/robots/<id>.yaml) or path to a role file")->capture_default_str();
  app.add_option("--state", state_path, "state.json with q, qd, qdd (see conventions)");
  if (const std::optional<int> exit_code = vertebra::cli::ParseOrExitCode(app, argc, argv)) return *exit_code;
  if (const std::string flag = vertebra::cli::FirstEmptyValue(app); !flag.empty()) {
    std::cerr << "vertebra-model: " << flag << ": must not be empty\n";
    return 2;
  }
  try {
    auto model = LoadRobot(robot);
    if (!model.ok()) {
      std::cerr << "vertebra-model: " << model.status().message() << "\n";
      return 2;
    }
    const RobotModel& m = **model;
    const int nj = m.num_joints();
    Eigen::VectorXd q(6 + nj), qd = Eigen::VectorXd::Zero(6 + nj), qdd = Eigen::VectorXd::Zero(6 + nj);
    q << 0, 0, 0, 0, 0, m.nominal_base_height(), m.nominal_joint_positions();
    if (!state_path.empty()) {
      std::string text;
      Status read = ReadRegularFile(state_path, limits::kMaxStateJsonBytes, "state file", &text);
      if (!read.ok()) {
        std::cerr << "vertebra-model: --state: " << read.message() << "\n";
        return 2;
      }
      nlohmann::json j;
      try {
        j = nlohmann::json::parse(text);
      } catch (const std::exception& e) {
        std::cerr << "vertebra-model: --state: '" << state_path << "' is not valid JSON: " << e.what() << "\n";
        return 2;
      }
      std::string err;
      if (!j.is_object()) err = "state: expected a JSON object with q, qd, qdd";
      for (auto it = j.begin(); err.empty() && it != j.end(); ++it)
        if (it.key() != "q" && it.key() != "qd" && it.key() != "qdd")
          err = "state: field '" + it.key().substr(0, 40) + "': unknown key (expected q, qd, qdd)";
      if (err.empty() && (!ReadVector(j, "q", 6 + nj, &q, &err) || !ReadVector(j, "qd", 6 + nj, &qd, &err) ||
                          !ReadVector(j, "qdd", 6 + nj, &qdd, &err))) {
      }
      if (!err.empty()) {
        std::cerr << "vertebra-model: " << err << "\n";
        return 2;
      }
    }
    const Mat3 R = RotationFromEulerZyx(q.head<3>());
    nlohmann::json out;
    out["robot"] = m.id();
    out["model_hash"] = m.hash();
    out["joint_names"] = m.joint_names();
    out["total_mass"] = m.total_mass();
    {
      TreeData d(m.full_tree());
      CalcTreePositions(m.full_tree(), q.tail(nj), &d);
      out["com"] = Vector(q.segment<3>(3) + R * d.com_total);
    }
    out["q"] = Vector(q);
    out["qd"] = Vector(qd);
    out["qdd"] = Vector(qdd);
    out["cd"] = Centroidal(m.full_tree(), R, q.tail(nj), qd, qdd);
    out["trbd"] = Centroidal(m.trbd_tree(), R, q.segment(6, m.num_torso_joints()), qd, qdd);
    const std::vector<std::string> names = m.joint_names();
    out["trbd"]["joint_names"] = std::vector<std::string>(names.begin(), names.begin() + m.num_torso_joints());
    const Status finite = CheckFiniteJson(out, "vertebra-model output");
    if (!finite.ok()) {
      std::cerr << "vertebra-model: " << finite.message() << "\n";
      return 2;
    }
    std::cout << out.dump(2) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "vertebra-model: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
