// vertebra-bench --torso-comparison: what the articulated torso changes, on the
// grid of thesis Figure 5-2 (gaits x final distances, T = 3 s, flat ground),
// for the rigid and the articulated torso of the same robot and for each gait
// cycle rule (ProblemConfig::cycle_rule: fixed, speed_adaptive).
//
//   vertebra-bench --torso-comparison [--gaits walk,trot,pace,bound,gallop]
//       [--distances 1,2,3,4,5,6,7] [--duration 3] [--rules fixed,speed_adaptive]
//       [--modes articulated,rigid] [--max-time 30] [--threads 0]
//       [--robot spot_articulated] [--out-dir torso_comparison]
//
// Every cell is one RunPlanJob (the same problem as the --sweep cell, SweepProblem,
// plus the cycle rule). Its files go to <out-dir>/<rule>/<gait>_<distance>m_<mode>/:
// plan.json, trajectory.csv, report.json, dense.csv (WritePlanOutputs), and the
// joint trajectory of that trajectory.csv (SamplesToJoints: the rows as they are,
// like `vertebra-ik --trajectory`, without the model-accuracy section):
// joints.csv and joints.summary.json (include/vertebra/ik/joints_schema.md).
// The physical measures are computed from those two CSV files (ComputeMeasures),
// so anyone can recompute them. The whole grid goes to <out-dir>/comparison.json,
// a table to stdout and plots to <out-dir>/comparison.html (Chart.js from the
// Debian libjs-chart.js package, inlined; articulated solid, rigid dashed).
//
// Exit status: 0 when every cell ran (whatever its outcome), 2 on bad input.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vertebra/common/status.h"
#include "vertebra/io/trajectory_csv.h"

namespace vertebra::bench {

// Physical measures of one plan from its trajectory.csv and joints.csv (rows at
// the same times). Definitions (also in docs/torso_comparison.md):
//  - per foot F: peak_force = max over rows of |f_F| (Euclidean norm of
//    <F>_fx,fy,fz [N]); rms_force = sqrt(mean over all rows of |f_F|^2) [N]
//    (swing rows count as 0);
//  - peak_pitch_rate = max over rows of |dpitch| (Euler-angle rate) [rad/s];
//  - duty_factor = mean over feet of (rows with <F>_contact = 1) / rows;
//  - stride_length = mean over feet and successive touch-downs of the
//    horizontal (x, y) distance between the foot positions at the first stance
//    row of each touch-down (a row in contact after a row in swing) [m]; NaN
//    when no foot touches down twice;
//  - leg_positive_work = sum over leg joints j of the trapezoid integral over
//    the joints.csv rows of max(0, tau_j d_j) [J], with tau_j the full-body
//    inverse-dynamics torque of joints.csv;
//  - torso_positive_work: NaN (not computed here, although joints.csv has
//    full-body torso torques);
//  - torso_range: per torso joint, max - min of its position over joints.csv
//    rows [rad], and that as a fraction of the URDF range (NaN if unlimited).
struct PlanMeasures {
  double peak_force[4] = {0, 0, 0, 0};  // LF RF LH RH [N]
  double rms_force[4] = {0, 0, 0, 0};   // [N]
  double peak_pitch_rate = 0.0;         // [rad/s]
  double duty_factor = 0.0;             // [-]
  double stride_length = 0.0;           // [m]
  double leg_positive_work = 0.0;       // [J]
  double torso_positive_work = 0.0;     // [J], NaN: not available
  std::vector<std::string> torso_joints;
  std::vector<double> torso_range;          // [rad]
  std::vector<double> torso_range_fraction; // of URDF upper - lower
};

// `torso_joints`: the model's torso joint names; `torso_limit_range`: their
// URDF upper - lower (infinity when unlimited). Errors name the file and column.
Result<PlanMeasures> ComputeMeasures(const CsvTable& trajectory, const CsvTable& joints,
                                     const std::vector<std::string>& leg_joints,
                                     const std::vector<std::string>& torso_joints,
                                     const std::vector<double>& torso_limit_range);

nlohmann::json MeasuresToJson(const PlanMeasures& m);

}  // namespace vertebra::bench

// Parses argv (which contains --torso-comparison), runs the grid, returns the exit status.
int RunTorsoComparison(int argc, char** argv);
