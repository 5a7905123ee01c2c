// Plan -> joint trajectory (thesis 6-1, Figure 6-5) and model accuracy along
// the plan (6-3-2, 6-4, Figure 6-7).
//
// For every output sample of a plan (Trajectory, or the rows of a
// trajectory.csv) the converter
//  1. takes the torso joints from the plan and computes every TRBD segment's
//     motion (SegmentMotionCalculator),
//  2. solves the leg IK (positions, Eq. 3-7) and the differential IK (rates and
//     accelerations, Eq. 3-10 with DLS and singular filtering, Appendix A-4),
//  3. computes every joint's torque by full-body inverse dynamics
//     (CalcInverseDynamics, recursive Newton-Euler over model.full_tree(),
//     every link's own inertia): the base moves as the plan says (twist and
//     acceleration from its splines, gravity folded in), every joint moves as
//     converted (torso q, qd, qdd from the plan's splines; leg q from the IK,
//     qd and qdd from the first- and second-order differential IK on the
//     plan's foot velocity and acceleration, i.e. the exact time derivatives
//     of the IK answer wherever DLS does not damp, see ik.max_*_error), and
//     the planned contact forces act at the feet (the full tree's foot points,
//     forces rotated into B). The base's residual wrench (what the full tree
//     would still need at the base for the plan's base motion) is reported;
//  4. also computes the quasi-static leg torques tau_qs = -J^T f from the
//     planned contact forces (J = d r_IF / d q_leg, 3 x n in I), the massless-
//     leg figure of TRBD, kept as a second, labelled figure;
//  5. checks joint positions (the leg positions the IK would need without
//     joint limits where it had to hold a joint at a limit), rates and
//     full-body torques against the URDF limits (JointLimitVerdict);
//  6. optionally, the base accelerations (omegad_IB_B; d/dt v_IB_B) that the
//     full centroidal model (CD, model.full_tree(), every link moving with the
//     IK joint trajectory) and the TRBD model (model.trbd_tree()) give for the
//     planned contact forces (SolveBaseAcceleration), compared with the plan's
//     own base accelerations.
// Checks go into a summary (JointTrajectory::summary; schema in
// include/vertebra/ik/joints_schema.md; io/joints_summary.h).
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "vertebra/common/status.h"
#include "vertebra/ik/robot_ik.h"
#include "vertebra/ik/segment_motion.h"
#include "vertebra/io/joint_trajectory.h"
#include "vertebra/io/joints_summary.h"
#include "vertebra/model/dynamics_residual.h"
#include "vertebra/model/inverse_dynamics.h"
#include "vertebra/model/motion_sample.h"
#include "vertebra/model/robot_model.h"

namespace vertebra {

struct PlanToJointsOptions {
  double rate_hz = 1000.0;          // output rate [Hz] (Trajectory input only)
  double collocation_dt = 0.1;      // [s] dynamics collocation spacing of the plan
  double singular_sigma_min = 0.04; // [m/rad] near-singular when sigma_min below this ...
  double singular_condition = 100.0;// ... or the condition number above this
  bool model_accuracy = true;       // CD / TRBD base accelerations (section 4)
  int max_listed_times = 20;        // times listed per category in the summary
  // Threads for whole-plan conversion (PlanToJoints, SamplesToJoints); 0: the
  // hardware threads. Samples are split into fixed chunks whose statistics are
  // merged in order, so the output is the same for any thread count.
  int threads = 0;
  // Per-sample IK. A trajectory sample that ends against a joint limit is
  // flagged and refined locally from the nominal branch; the multi-start
  // closest-point search of single queries (up to ~0.8 ms) is off here.
  LegIkOptions ik = [] {
    LegIkOptions o;
    o.multi_start = false;
    return o;
  }();
  DlsOptions dls;
};

// One converted sample. Vectors have model.num_joints() entries (joint order
// of RobotModel::joint_names()).
struct JointSample {
  double t = 0.0;
  Eigen::VectorXd q, qd, qdd;  // [rad], [rad/s], [rad/s^2] (or m)
  Eigen::VectorXd tau;         // [N m] (or N) full-body inverse dynamics, every joint
  Eigen::VectorXd tau_qs;      // [N m] quasi-static leg torques -J^T f (zero for torso joints)
  // Positions the plan needs: q, except for a leg the IK held at a joint
  // limit, which gets the answer of the same IK without joint limits.
  Eigen::VectorXd q_needed;
  Vec6 base_residual = Vec6::Zero();  // [N m; N] F_0 of CalcInverseDynamics, in B about B's origin
  std::array<LegIkResult, kNumFeet> ik{};
  std::array<DifferentialIkReport, kNumFeet> rates{};
  std::array<bool, kNumFeet> contact{};
};

// Per-sample converter. Allocates in Create only; Calc and the model-accuracy
// calls do not allocate.
class JointTrajectoryConverter {
 public:
  static Result<JointTrajectoryConverter> Create(RobotModelPtr model,
                                                 const PlanToJointsOptions& options = {});

  const RobotModel& model() const { return *model_; }
  const RobotIk& ik() const { return ik_; }
  const PlanToJointsOptions& options() const { return options_; }
  // A JointSample with vectors sized for this robot.
  JointSample MakeSample() const;

  // Converts one plan sample. s.q, s.q_d, s.q_dd: the torso joints (size
  // num_torso_joints(), or 0 for a rigid plan: torso at nominal, at rest).
  Status Calc(const TrajectorySample& s, JointSample* out);

  // Segment motions of the last Calc (one per TRBD body).
  const SegmentMotionCalculator& segments() const { return segments_; }

  // Base accelerations (omegad_IB_B [rad/s^2]; d/dt v_IB_B [m/s^2]):
  // from the plan's splines; from CD with every joint of `joints` (a prior Calc
  // for the same sample); from TRBD with the plan's torso joints.
  static Vec6 PlanBaseAcceleration(const TrajectorySample& s);
  Vec6 CdBaseAcceleration(const TrajectorySample& s, const JointSample& joints);
  Vec6 TrbdBaseAcceleration(const TrajectorySample& s);

 private:
  JointTrajectoryConverter(RobotModelPtr model, RobotIk ik, RobotIk ik_unbounded,
                           const PlanToJointsOptions& options);
  void FillDynamicsInput(const TrajectorySample& s, DynamicsInput* in) const;

  RobotModelPtr model_;
  RobotIk ik_;
  RobotIk ik_unbounded_;  // the same legs without joint position limits
  PlanToJointsOptions options_;
  SegmentMotionCalculator segments_;
  DynamicsData cd_data_, trbd_data_;
  InverseDynamicsData id_data_;
  std::array<LegIkResult, kNumFeet> ik_unbounded_results_{};
  Eigen::VectorXd torso_q_, torso_qd_, torso_qdd_;  // TRBD tree joints
  std::array<LegJacobian, kNumFeet> jacobians_;  // per leg, in its segment frame
  std::array<LegFrames, kNumFeet> frames_;       // per leg at its IK answer, in its segment frame
};

// JointTrajectory (the whole converted plan) and WriteJointsCsv: io/joint_trajectory.h.

// Output sample times of WriteTrajectoryCsv: k / rate for k / rate < T (to
// within 1e-6 of a period), then T.
std::vector<double> OutputSampleTimes(double duration, double rate_hz);
// Collocation times of the planner's dynamics constraints: k dt while
// k dt <= T - 1e-9, then T.
std::vector<double> CollocationTimes(double duration, double dt);

// Converts a plan sampled at options.rate_hz. Collocation points are sampled
// exactly at CollocationTimes(T, options.collocation_dt).
// `trajectory` is any SampledMotion, e.g. the plan's Trajectory
// (problem/trajectory.h) or a plan read back (io/plan_io.h).
Result<JointTrajectory> PlanToJoints(const RobotModelPtr& model, const SampledMotion& trajectory,
                                     const PlanToJointsOptions& options = {});

// Converts given samples (e.g. trajectory.csv rows, SamplesFromCsv in
// io/trajectory_csv.h); a sample
// is a collocation point when its t is within 1e-9 s of a collocation time.
Result<JointTrajectory> SamplesToJoints(const RobotModelPtr& model,
                                        const std::vector<TrajectorySample>& samples,
                                        const PlanToJointsOptions& options = {});

// Resamples trajectory samples (e.g. trajectory.csv rows) at rate_hz over
// their own time span: t_0 + k / rate while below t_end, then t_end. Between
// rows, every quantity given with its first and second derivative (base
// position and Euler angles, torso joints, feet) follows the quintic Hermite
// polynomial matching value, rate and acceleration at both rows, so the three
// stay consistent; forces are interpolated linearly; contact flags are those
// of the earlier row. A sample at a row's time is that row exactly.
// InvalidArgument naming "rate" or "samples".
Result<std::vector<TrajectorySample>> ResampleSamples(const std::vector<TrajectorySample>& samples,
                                                      double rate_hz);

// The summary's verdict (JointLimitVerdictOf): io/joints_summary.h.

}  // namespace vertebra
