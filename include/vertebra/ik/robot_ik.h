// Whole-robot IK. Positions (Eq. 3-7): leg joint angles from the base pose,
// the torso-segment poses relative to the base and the world foot positions.
// Rates (Eq. 3-10): leg joint velocities and accelerations from the world foot
// motion and the motion of each torso segment. One LegIk and one
// LegDifferentialIk per foot (LF RF LH RH), each in the frame of its segment S.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Geometry>

#include "vertebra/common/status.h"
#include "vertebra/ik/differential_ik.h"
#include "vertebra/ik/leg_ik.h"
#include "vertebra/model/robot_model.h"

namespace vertebra {

// What the whole-robot IK needs to know about one leg.
struct RobotIkLeg {
  LegChain chain;                  // from the segment frame S to the foot point
  Eigen::VectorXd nominal;         // [rad] nominal leg joint positions, hip to foot
  std::vector<JointLimits> limits; // one per leg joint
  std::vector<int> joint_indices;  // positions of the leg joints in the full joint vector
  int segment = 0;                 // index of S in the caller's segment-pose list (0 = base)
};

class RobotIk {
 public:
  // num_joints: size of the full joint vector (torso + leg joints).
  static Result<RobotIk> Create(const std::array<RobotIkLeg, kNumFeet>& legs, int num_joints,
                                const LegIkOptions& options = {},
                                const DlsOptions& dls_options = {});
  // From a loaded robot: LegInfo::chain/nominal/joints/segment and the joint
  // limits (continuous joints get infinite bounds).
  static Result<RobotIk> FromModel(const RobotModel& model, const LegIkOptions& options = {},
                                   const DlsOptions& dls_options = {});

  int num_joints() const { return num_joints_; }
  const LegIk& leg(int foot) const { return legs_[foot]; }
  const LegDifferentialIk& leg_rates(int foot) const { return rates_[foot]; }
  int segment(int foot) const { return segment_[foot]; }
  const std::vector<int>& joint_indices(int foot) const { return joint_indices_[foot]; }

  // r_IB [m] and theta_IB (ZYX roll, pitch, yaw [rad], notation.md): base pose.
  // X_BS[k]: pose of torso segment k relative to the base B (X_BS[0] is the
  // base itself, normally identity); must cover every leg's segment index.
  // r_IF_I [m]: world foot positions, LF RF LH RH.
  // Writes the leg entries of q_joints (size num_joints(); other entries are
  // left as they are) and one LegIkResult per foot. Returns InvalidArgument on
  // size mismatches; otherwise Ok, even when a foot is unreachable (see results).
  // frames (optional): each leg's joint frames at its answer, in its segment
  // frame, for CalcLegJointRates.
  Status CalcLegJointPositions(const Vec3& r_IB, const Vec3& theta_IB,
                               const std::vector<Eigen::Isometry3d>& X_BS,
                               const std::array<Vec3, kNumFeet>& r_IF_I,
                               Eigen::VectorXd* q_joints,
                               std::array<LegIkResult, kNumFeet>* results,
                               std::array<LegFrames, kNumFeet>* frames = nullptr) const;

  // The same from the segments' world poses X_IS (SegmentMotion, e.g. from
  // SegmentMotionCalculator), covering every leg's segment index.
  Status CalcLegJointPositions(const std::vector<SegmentMotion>& segments,
                               const std::array<Vec3, kNumFeet>& r_IF_I,
                               Eigen::VectorXd* q_joints,
                               std::array<LegIkResult, kNumFeet>* results,
                               std::array<LegFrames, kNumFeet>* frames = nullptr) const;

  // segments[k]: motion of torso segment k (world pose, twist and its rate, in
  // S; see SegmentMotion), covering every leg's segment index. r_IF_I [m],
  // rd_IF_I [m/s], rdd_IF_I [m/s^2]: world foot motion. q_joints: full joint
  // vector holding the leg positions (e.g. from CalcLegJointPositions).
  // jacobians (optional): each leg's J_r_SF (3 x n, in its segment frame S).
  // Writes the leg entries of qd_joints [rad/s] and, if not null, qdd_joints
  // [rad/s^2] (both size num_joints()), and one report per foot if not null.
  // frames (optional): the joint frames at q_joints from CalcLegJointPositions
  // (then no forward kinematics is repeated).
  Status CalcLegJointRates(const std::vector<SegmentMotion>& segments,
                           const std::array<Vec3, kNumFeet>& r_IF_I,
                           const std::array<Vec3, kNumFeet>& rd_IF_I,
                           const std::array<Vec3, kNumFeet>& rdd_IF_I,
                           const Eigen::VectorXd& q_joints, Eigen::VectorXd* qd_joints,
                           Eigen::VectorXd* qdd_joints,
                           std::array<DifferentialIkReport, kNumFeet>* reports,
                           std::array<LegJacobian, kNumFeet>* jacobians = nullptr,
                           const std::array<LegFrames, kNumFeet>* frames = nullptr) const;

 private:
  RobotIk() = default;
  // Leg IK for targets r_SF_S [m] in each leg's segment frame.
  void SolveLegs(const std::array<Vec3, kNumFeet>& r_SF_S, Eigen::VectorXd* q_joints,
                 std::array<LegIkResult, kNumFeet>* results,
                 std::array<LegFrames, kNumFeet>* frames) const;
  std::vector<LegIk> legs_;               // kNumFeet entries
  std::vector<LegDifferentialIk> rates_;  // kNumFeet entries
  std::array<int, kNumFeet> segment_{};
  std::array<std::vector<int>, kNumFeet> joint_indices_;
  int num_joints_ = 0;
};

}  // namespace vertebra
