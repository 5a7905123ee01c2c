// The state a plan starts from when it is not the standing rest pose (replanning:
// config/problems/README.md, "Initial state"). Key `initial_state` of a problem file,
// `vertebra-solve --initial-state state.json` (the same fields as JSON), and inside
// problem_yaml over DDS.
//
//   initial_state:
//     base:
//       position: [x, y, z]          # r_IB [m] in I (required)
//       euler: [roll, pitch, yaw]    # theta_IB [rad], ZYX (notation.md) (required)
//       velocity: [vx, vy, vz]       # rd_IB [m/s] in I (default 0)
//       euler_rates: [.., .., ..]    # thetad_IB [rad/s] (default 0): Euler-angle rates,
//                                    # not omega; omega_IB_B = E_B(theta) thetad
//     torso:                         # default: nominal positions, at rest
//       positions: [..]              # role-file order, or {joint_name: value, ...}
//       velocities: [..]             # the same, [rad/s] or [m/s]
//     feet:                          # all four feet, by name LF RF LH RH
//       LF: {position: [x, y, z], in_contact: true, phase_time: 0.12}
//       RF: {position: [..], in_contact: false, phase_time: 0.05, velocity: [..]}
//
// `phase_time` [s] is how long the foot has been in its current phase (stance or
// swing); the gait schedule continues from there (gait.h, GaitSchedule::GenerateFrom).
// `velocity` [m/s] in I is for a swing foot only (optional: its start velocity is then
// free). The first node of the plan is pinned to every given quantity.
//
// Checks without the robot (Validate): every number finite and within the global
// bounds, phase_time >= 0, every foot given once. With the robot and terrain
// (CheckAgainstRobot, at problem build): torso vector lengths and joint names, a stance
// foot on the terrain, every foot inside its range-of-motion box. Errors name the field,
// e.g. "field 'initial_state.feet.LF.position': stance foot 0.05 m above the terrain".
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "vertebra/common/spatial.h"
#include "vertebra/common/status.h"
#include "vertebra/model/motion_sample.h"
#include "vertebra/model/robot_model.h"
#include "vertebra/problem/trajectory.h"
#include "vertebra/terrain/terrain.h"

namespace YAML {
class Node;
}

namespace vertebra {

// Torso joint values either as a vector in role-file order (names empty) or by name.
struct JointValues {
  std::vector<std::string> names;  // empty: `values` in role-file order
  std::vector<double> values;
  bool empty() const { return values.empty(); }
};

struct InitialFootState {
  Vec3 position = Vec3::Zero();  // p_i [m] in I
  bool in_contact = true;
  double phase_time = 0.0;       // [s] time already spent in the current phase
  bool has_velocity = false;     // swing feet only
  Vec3 velocity = Vec3::Zero();  // pd_i [m/s] in I
};

struct InitialState {
  Vec3 position = Vec3::Zero();     // r_IB [m]
  Vec3 euler = Vec3::Zero();        // theta_IB [rad]
  Vec3 velocity = Vec3::Zero();     // rd_IB [m/s] in I
  Vec3 euler_rates = Vec3::Zero();  // thetad_IB [rad/s]
  JointValues torso_positions;      // default: nominal
  JointValues torso_velocities;     // default: zero
  std::array<InitialFootState, kNumFeet> feet;  // LF RF LH RH

  // Robot-free checks (finite, bounded, phase_time >= 0). Messages name the field.
  Status Validate() const;
};

// Reads an `initial_state` mapping (YAML or JSON text parsed by yaml-cpp). `source`
// prefixes the messages (a file name).
Status ParseInitialState(const YAML::Node& node, const std::string& source, InitialState* out);
// The same from text (YAML, or JSON: `--initial-state state.json`). The text may be the
// block itself or a document with a top-level `initial_state` key.
Status ParseInitialStateText(const std::string& text, const std::string& source, InitialState* out);
// Reads a file of that text (size-limited like a problem file).
Status LoadInitialStateFile(const std::string& path, InitialState* out);

// The block as YAML text (a mapping, no `initial_state:` key), numbers in their shortest
// exact form, so ParseInitialStateText reads back the same state; and as JSON (plan.json).
std::string InitialStateToYaml(const InitialState& state);
nlohmann::json InitialStateToJson(const InitialState& state);

// Torso positions and rates resolved against the robot (role-file order): nominal / zero
// when not given. Errors: wrong vector length, unknown or repeated joint name.
Status ResolveTorso(const InitialState& state, const RobotModel& model, Eigen::VectorXd* q, Eigen::VectorXd* qd);

// A stance foot farther than this from the terrain, or a foot farther than this outside
// its range-of-motion box, is rejected [m].
constexpr double kInitialStanceTerrainTolerance = 0.01;
constexpr double kInitialRangeOfMotionTolerance = 0.01;

// Checks the state against the robot and the terrain: torso (ResolveTorso), each stance
// foot within kInitialStanceTerrainTolerance of the terrain height, each foot inside its
// range-of-motion box (RomBox, to kInitialRangeOfMotionTolerance) at the given base pose and torso positions. `rigid`: the
// torso is at its nominal posture whatever the state says.
Status CheckAgainstRobot(const InitialState& state, const RobotModel& model, const Terrain& terrain, bool rigid);

// Standing at rest: base at (x, y) at terrain height + the nominal base height, level,
// facing `yaw`; torso nominal; feet at their nominal footholds on the terrain, in
// contact, phase_time 0 (the gait then starts with its initial stance).
InitialState RestInitialState(const RobotModel& model, const Terrain& terrain, double x, double y, double yaw);

// The state of a plan at time t [s] (right-hand limit, Side::kAfter): base, torso and
// feet from the trajectory, each foot's contact from its schedule and its phase_time =
// t - its phase's start (+ initial_phase_time[foot] in its first phase: the phase time
// the plan itself started with). A swing foot carries its velocity; torso values are
// role-file vectors (empty in rigid mode).
InitialState InitialStateFromTrajectory(const Trajectory& trajectory,
                                        const std::array<double, kNumFeet>& initial_phase_time, double t);

}  // namespace vertebra
