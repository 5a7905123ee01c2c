#include "vertebra/service/ik_service.h"

#include <cmath>

#include "vertebra/common/euler.h"
#include "vertebra/common/limits.h"
#include "vertebra/model/kinematics.h"

namespace vertebra::service {
namespace {

Status Bad(std::string* out, const std::string& field, const std::string& what) {
  if (out) *out = field;
  return InvalidArgument("field '" + field + "': " + what);
}

// The bounds vertebra-ik applies to the same values (limits.h).
bool SanePosition(double v) { return std::isfinite(v) && std::abs(v) <= limits::kMaxCoordinate; }
bool SaneAngle(double v) { return std::isfinite(v) && std::abs(v) <= limits::kMaxAngle; }
std::string Bound(double b) { return std::to_string(static_cast<int>(b)); }

}  // namespace

Status SolveIkRequest(const RobotModel& model, const RobotIk& ik, const IkService::Request& r,
                      IkService::Response* out, std::string* field) {
  auto vec = [](const vertebra_msgs::msg::Vec3& v) { return Vec3(v.x(), v.y(), v.z()); };
  const Vec3 r_IB = vec(r.base_position()), theta = vec(r.base_euler());
  for (int i = 0; i < 3; ++i) {
    if (!SanePosition(r_IB[i]))
      return Bad(field, "base_position", "must be finite with |x| <= " + Bound(limits::kMaxCoordinate) + " m");
    if (!SaneAngle(theta[i]))
      return Bad(field, "base_euler", "must be finite with |angle| <= " + Bound(limits::kMaxAngle) + " rad");
  }
  const int nt = model.num_torso_joints();
  if (!r.torso_joints().empty() && static_cast<int>(r.torso_joints().size()) != nt) {
    return Bad(field, "torso_joints",
               std::to_string(r.torso_joints().size()) + " values, robot '" + model.id() + "' has " +
                   std::to_string(nt) + " torso joints (or send none for nominal)");
  }
  for (size_t i = 0; i < r.torso_joints().size(); ++i)
    if (!SaneAngle(r.torso_joints()[i]))
      return Bad(field, "torso_joints[" + std::to_string(i) + "]",
                 "must be finite with |q| <= " + Bound(limits::kMaxAngle) + " rad");
  if (r.feet().size() != static_cast<size_t>(kNumFeet))
    return Bad(field, "feet", std::to_string(r.feet().size()) + " positions, expected 4 (LF, RF, LH, RH)");
  std::array<Vec3, kNumFeet> feet;
  for (int f = 0; f < kNumFeet; ++f) {
    feet[f] = vec(r.feet()[f]);
    for (int i = 0; i < 3; ++i)
      if (!SanePosition(feet[f][i]))
        return Bad(field, "feet[" + std::to_string(f) + "]",
                   "must be finite with |x| <= " + Bound(limits::kMaxCoordinate) + " m");
  }

  Eigen::VectorXd q = model.nominal_joint_positions();
  for (int i = 0; i < static_cast<int>(r.torso_joints().size()); ++i) q[i] = r.torso_joints()[i];
  // Torso segment poses relative to the base, from the torso joints.
  KinematicsData data(model);
  CalcForwardKinematics(model, theta, r_IB, q, &data);
  Eigen::Isometry3d X_IB = Eigen::Isometry3d::Identity();
  X_IB.linear() = RotationFromEulerZyx(theta);
  X_IB.translation() = r_IB;
  const Eigen::Isometry3d X_BI = X_IB.inverse();
  std::vector<Eigen::Isometry3d> X_BS;
  for (int s = 0; s < model.trbd_tree().num_bodies(); ++s) {
    const int body = model.full_tree().FindBody(model.trbd_tree().body(s).name);
    X_BS.push_back(body >= 0 ? X_BI * BodyPose(data, body) : Eigen::Isometry3d::Identity());
  }
  std::array<LegIkResult, kNumFeet> results;
  Status s = ik.CalcLegJointPositions(r_IB, theta, X_BS, feet, &q, &results);
  if (!s.ok()) return Internal("IK: " + s.message());

  bool all = true;
  out->feet().clear();
  for (int f = 0; f < kNumFeet; ++f) {
    vertebra_msgs::msg::IkFootResult fr;
    fr.unreachable(results[f].unreachable);
    fr.limit_clamped(results[f].limit_clamped);
    fr.distance(results[f].distance);
    out->feet().push_back(fr);
    all &= results[f].reached();
  }
  out->q(std::vector<double>(q.data(), q.data() + q.size()));
  out->joint_names(model.joint_names());
  out->code(all ? 0 : 3);
  out->message(all ? "every foot reached" : "some foot is unreachable or clamped at a joint limit (see feet)");
  if (field) field->clear();
  return Status::Ok();
}

}  // namespace vertebra::service
