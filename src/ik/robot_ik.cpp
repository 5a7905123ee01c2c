#include "vertebra/ik/robot_ik.h"

#include <limits>
#include <sstream>

#include "vertebra/common/euler.h"

namespace vertebra {

Result<RobotIk> RobotIk::Create(const std::array<RobotIkLeg, kNumFeet>& legs, int num_joints,
                                const LegIkOptions& options, const DlsOptions& dls_options) {
  RobotIk ik;
  ik.num_joints_ = num_joints;
  ik.legs_.reserve(kNumFeet);
  ik.rates_.reserve(kNumFeet);
  for (int f = 0; f < kNumFeet; ++f) {
    const RobotIkLeg& leg = legs[f];
    Result<LegIk> leg_ik = LegIk::Create(leg.chain, leg.nominal, leg.limits, options);
    if (!leg_ik.ok()) return leg_ik.status().WithContext(std::string("RobotIk: leg ") + FootName(f));
    Result<LegDifferentialIk> rates = LegDifferentialIk::Create(leg.chain, dls_options);
    if (!rates.ok()) return rates.status().WithContext(std::string("RobotIk: leg ") + FootName(f));
    if (static_cast<int>(leg.joint_indices.size()) != leg_ik->num_joints()) {
      std::ostringstream m;
      m << "RobotIk: leg " << FootName(f) << ": joint_indices has " << leg.joint_indices.size()
        << " entries; expected " << leg_ik->num_joints();
      return InvalidArgument(m.str());
    }
    for (int idx : leg.joint_indices) {
      if (idx < 0 || idx >= num_joints) {
        std::ostringstream m;
        m << "RobotIk: leg " << FootName(f) << ": joint index " << idx << " outside [0, "
          << num_joints << ")";
        return InvalidArgument(m.str());
      }
    }
    if (leg.segment < 0) {
      return InvalidArgument(std::string("RobotIk: leg ") + FootName(f) + ": segment < 0");
    }
    ik.legs_.push_back(std::move(*leg_ik));
    ik.rates_.push_back(std::move(*rates));
    ik.segment_[f] = leg.segment;
    ik.joint_indices_[f] = leg.joint_indices;
  }
  return ik;
}

Result<RobotIk> RobotIk::FromModel(const RobotModel& model, const LegIkOptions& options,
                                   const DlsOptions& dls_options) {
  std::array<RobotIkLeg, kNumFeet> legs;
  for (int f = 0; f < kNumFeet; ++f) {
    const LegInfo& info = model.leg(f);
    legs[f].chain = info.chain;
    legs[f].nominal = info.nominal;
    legs[f].joint_indices = info.joints;
    legs[f].segment = info.segment;
    for (int idx : info.joints) {
      JointLimits l = model.joint(idx).limits;
      if (model.joint(idx).continuous) {
        l.lower = -std::numeric_limits<double>::infinity();
        l.upper = std::numeric_limits<double>::infinity();
      }
      legs[f].limits.push_back(l);
    }
  }
  return Create(legs, model.num_joints(), options, dls_options);
}

Status RobotIk::CalcLegJointPositions(const Vec3& r_IB, const Vec3& theta_IB,
                                      const std::vector<Eigen::Isometry3d>& X_BS,
                                      const std::array<Vec3, kNumFeet>& r_IF_I,
                                      Eigen::VectorXd* q_joints,
                                      std::array<LegIkResult, kNumFeet>* results,
                                      std::array<LegFrames, kNumFeet>* frames) const {
  if (q_joints == nullptr || q_joints->size() != num_joints_) {
    return InvalidArgument("RobotIk::CalcLegJointPositions: q_joints must have num_joints() entries");
  }
  for (int f = 0; f < kNumFeet; ++f) {
    if (segment_[f] >= static_cast<int>(X_BS.size())) {
      return InvalidArgument(
          "RobotIk::CalcLegJointPositions: X_BS does not cover the segment of every leg");
    }
  }
  Eigen::Isometry3d X_IB = Eigen::Isometry3d::Identity();
  X_IB.linear() = RotationFromEulerZyx(theta_IB);
  X_IB.translation() = r_IB;
  const Eigen::Isometry3d X_BI = X_IB.inverse();
  std::array<Vec3, kNumFeet> r_SF_S;
  for (int f = 0; f < kNumFeet; ++f) {
    r_SF_S[f] = X_BS[segment_[f]].inverse() * (X_BI * r_IF_I[f]);  // X_SB X_BI r_IF_I
  }
  SolveLegs(r_SF_S, q_joints, results, frames);
  return Status::Ok();
}

Status RobotIk::CalcLegJointPositions(const std::vector<SegmentMotion>& segments,
                                      const std::array<Vec3, kNumFeet>& r_IF_I,
                                      Eigen::VectorXd* q_joints,
                                      std::array<LegIkResult, kNumFeet>* results,
                                      std::array<LegFrames, kNumFeet>* frames) const {
  if (q_joints == nullptr || q_joints->size() != num_joints_) {
    return InvalidArgument("RobotIk::CalcLegJointPositions: q_joints must have num_joints() entries");
  }
  std::array<Vec3, kNumFeet> r_SF_S;
  for (int f = 0; f < kNumFeet; ++f) {
    if (segment_[f] >= static_cast<int>(segments.size())) {
      return InvalidArgument(
          "RobotIk::CalcLegJointPositions: segments does not cover the segment of every leg");
    }
    const Eigen::Isometry3d& X_IS = segments[segment_[f]].X_IS;
    r_SF_S[f] = X_IS.linear().transpose() * (r_IF_I[f] - X_IS.translation());
  }
  SolveLegs(r_SF_S, q_joints, results, frames);
  return Status::Ok();
}

void RobotIk::SolveLegs(const std::array<Vec3, kNumFeet>& r_SF_S, Eigen::VectorXd* q_joints,
                        std::array<LegIkResult, kNumFeet>* results,
                        std::array<LegFrames, kNumFeet>* frames) const {
  LegVector q;
  for (int f = 0; f < kNumFeet; ++f) {
    const LegIkResult res =
        legs_[f].Solve(r_SF_S[f], &q, nullptr, frames != nullptr ? &(*frames)[f] : nullptr);
    if (results != nullptr) (*results)[f] = res;
    for (int k = 0; k < q.size(); ++k) (*q_joints)[joint_indices_[f][k]] = q[k];
  }
}

Status RobotIk::CalcLegJointRates(const std::vector<SegmentMotion>& segments,
                                  const std::array<Vec3, kNumFeet>& r_IF_I,
                                  const std::array<Vec3, kNumFeet>& rd_IF_I,
                                  const std::array<Vec3, kNumFeet>& rdd_IF_I,
                                  const Eigen::VectorXd& q_joints, Eigen::VectorXd* qd_joints,
                                  Eigen::VectorXd* qdd_joints,
                                  std::array<DifferentialIkReport, kNumFeet>* reports,
                                  std::array<LegJacobian, kNumFeet>* jacobians,
                                  const std::array<LegFrames, kNumFeet>* frames) const {
  if (q_joints.size() != num_joints_ || qd_joints == nullptr || qd_joints->size() != num_joints_ ||
      (qdd_joints != nullptr && qdd_joints->size() != num_joints_)) {
    return InvalidArgument(
        "RobotIk::CalcLegJointRates: q_joints, qd_joints and qdd_joints must have num_joints() entries");
  }
  for (int f = 0; f < kNumFeet; ++f) {
    if (segment_[f] >= static_cast<int>(segments.size())) {
      return InvalidArgument(
          "RobotIk::CalcLegJointRates: segments does not cover the segment of every leg");
    }
  }
  LegVector q, qd, qdd;
  for (int f = 0; f < kNumFeet; ++f) {
    const std::vector<int>& idx = joint_indices_[f];
    q.resize(static_cast<int>(idx.size()));
    for (int k = 0; k < q.size(); ++k) q[k] = q_joints[idx[k]];
    const DifferentialIkReport rep =
        rates_[f].CalcFromWorld(q, segments[segment_[f]], r_IF_I[f], rd_IF_I[f], rdd_IF_I[f], &qd,
                                qdd_joints != nullptr ? &qdd : nullptr,
                                jacobians != nullptr ? &(*jacobians)[f] : nullptr,
                                frames != nullptr ? &(*frames)[f] : nullptr);
    if (reports != nullptr) (*reports)[f] = rep;
    for (int k = 0; k < q.size(); ++k) {
      (*qd_joints)[idx[k]] = qd[k];
      if (qdd_joints != nullptr) (*qdd_joints)[idx[k]] = qdd[k];
    }
  }
  return Status::Ok();
}

}  // namespace vertebra
