// JointTrajectoryConverter: one plan sample to joint space (plan_to_joints.h).
#include <cmath>
#include <limits>
#include <string>

#include "vertebra/common/finite_json.h"
#include "vertebra/common/limits.h"
#include "vertebra/ik/plan_to_joints.h"
#include "vertebra/model/tree_kinematics.h"

namespace vertebra {

JointTrajectoryConverter::JointTrajectoryConverter(RobotModelPtr model, RobotIk ik, RobotIk ik_unbounded,
                                                   const PlanToJointsOptions& options)
    : model_(std::move(model)),
      ik_(std::move(ik)),
      ik_unbounded_(std::move(ik_unbounded)),
      options_(options),
      segments_(model_->trbd_tree()),
      cd_data_(model_->full_tree()),
      trbd_data_(model_->trbd_tree()),
      id_data_(model_->full_tree()),
      torso_q_(model_->trbd_tree().num_joints()),
      torso_qd_(model_->trbd_tree().num_joints()),
      torso_qdd_(model_->trbd_tree().num_joints()) {}

Result<JointTrajectoryConverter> JointTrajectoryConverter::Create(RobotModelPtr model,
                                                                  const PlanToJointsOptions& o) {
  if (model == nullptr) return InvalidArgument("JointTrajectoryConverter: model is null");
  if (!(o.collocation_dt > 0.0) || !std::isfinite(o.collocation_dt))
    return InvalidArgument("collocation_dt: must be a finite number > 0");
  if (o.collocation_dt < limits::kMinCollocationDt || o.collocation_dt > limits::kMaxDuration)
    return InvalidArgument("collocation_dt: must be in [" + ShortestDecimal(limits::kMinCollocationDt) + ", " +
                           ShortestDecimal(limits::kMaxDuration) + "] s, got " + ShortestDecimal(o.collocation_dt));
  if (!(o.singular_sigma_min >= 0.0) || !(o.singular_condition > 0.0))
    return InvalidArgument("singular thresholds: must be >= 0 and > 0");
  if (model->trbd_tree().num_joints() != model->num_torso_joints())
    return Internal("JointTrajectoryConverter: TRBD tree joints != torso joints");
  if (model->full_tree().num_joints() != model->num_joints())
    return Internal("JointTrajectoryConverter: full tree joints != robot joints");
  Result<RobotIk> ik = RobotIk::FromModel(*model, o.ik, o.dls);
  if (!ik.ok()) return ik.status();
  // The same legs without position limits: the positions a clamped sample needs.
  std::array<RobotIkLeg, kNumFeet> free_legs;
  for (int f = 0; f < kNumFeet; ++f) {
    const LegInfo& info = model->leg(f);
    free_legs[f].chain = info.chain;
    free_legs[f].nominal = info.nominal;
    free_legs[f].joint_indices = info.joints;
    free_legs[f].segment = info.segment;
    free_legs[f].limits.assign(info.joints.size(), JointLimits{});
  }
  Result<RobotIk> ik_free = RobotIk::Create(free_legs, model->num_joints(), o.ik, o.dls);
  if (!ik_free.ok()) return ik_free.status();
  return JointTrajectoryConverter(std::move(model), std::move(*ik), std::move(*ik_free), o);
}

JointSample JointTrajectoryConverter::MakeSample() const {
  JointSample s;
  const int nj = model_->num_joints();
  s.q = model_->nominal_joint_positions();
  s.qd = Eigen::VectorXd::Zero(nj);
  s.qdd = Eigen::VectorXd::Zero(nj);
  s.tau = Eigen::VectorXd::Zero(nj);
  s.tau_qs = Eigen::VectorXd::Zero(nj);
  s.q_needed = s.q;
  return s;
}

namespace {
Status SetTorso(const RobotModel& m, const TrajectorySample& s, Eigen::VectorXd* q,
                Eigen::VectorXd* qd, Eigen::VectorXd* qdd) {
  const int nt = m.num_torso_joints();
  if (s.q.size() == nt && s.q_d.size() == nt && s.q_dd.size() == nt) {
    *q = s.q;
    *qd = s.q_d;
    *qdd = s.q_dd;
  } else if (s.q.size() == 0 && s.q_d.size() == 0 && s.q_dd.size() == 0) {
    *q = m.nominal_joint_positions().head(nt);
    qd->setZero();
    qdd->setZero();
  } else {
    return InvalidArgument("sample torso joints: expected " + std::to_string(nt) +
                           " (or 0 for a rigid plan), got " + std::to_string(s.q.size()));
  }
  return Status::Ok();
}
}  // namespace

Status JointTrajectoryConverter::Calc(const TrajectorySample& s, JointSample* out) {
  const int nj = model_->num_joints();
  if (out->q.size() != nj || out->qd.size() != nj || out->qdd.size() != nj ||
      out->tau.size() != nj || out->tau_qs.size() != nj || out->q_needed.size() != nj)
    return InvalidArgument("JointTrajectoryConverter::Calc: output not sized (use MakeSample)");
  VERTEBRA_RETURN_IF_ERROR(SetTorso(*model_, s, &torso_q_, &torso_qd_, &torso_qdd_));
  BaseState b;
  b.r = s.r, b.r_d = s.r_d, b.r_dd = s.r_dd;
  b.theta = s.theta, b.theta_d = s.theta_d, b.theta_dd = s.theta_dd;
  VERTEBRA_RETURN_IF_ERROR(segments_.Calc(b, torso_q_, torso_qd_, torso_qdd_));
  const int nt = model_->num_torso_joints();
  out->t = s.t;
  out->q.head(nt) = torso_q_;
  out->qd.head(nt) = torso_qd_;
  out->qdd.head(nt) = torso_qdd_;
  for (int f = 0; f < kNumFeet; ++f) {
    if (!s.p[f].allFinite() || !s.p_d[f].allFinite() || !s.p_dd[f].allFinite() ||
        !s.f[f].allFinite())
      return InvalidArgument(std::string("sample foot ") + FootName(f) + ": non-finite value");
  }
  VERTEBRA_RETURN_IF_ERROR(
      ik_.CalcLegJointPositions(segments_.segments(), s.p, &out->q, &out->ik, &frames_));
  VERTEBRA_RETURN_IF_ERROR(ik_.CalcLegJointRates(segments_.segments(), s.p, s.p_d, s.p_dd, out->q,
                                                 &out->qd, &out->qdd, &out->rates,
                                                 &jacobians_, &frames_));
  // Quasi-static torques tau = -J^T f with J = R_IS J_r_SF (world frame).
  for (int f = 0; f < kNumFeet; ++f) {
    const std::vector<int>& idx = ik_.joint_indices(f);
    const int n = static_cast<int>(idx.size());
    const LegJacobian& J = jacobians_[f];  // at the IK positions, from the rates pass
    const Mat3 R_IS = segments_.segments()[ik_.segment(f)].X_IS.linear();
    const Vec3 f_S = R_IS.transpose() * s.f[f];  // J_I^T f_I = J_S^T R_IS^T f_I
    for (int k = 0; k < n; ++k) out->tau_qs[idx[k]] = -J.col(k).dot(f_S);
  }
  // Positions needed: legs held at a joint limit get the unbounded IK answer.
  out->q_needed = out->q;
  bool clamped = false;
  for (int f = 0; f < kNumFeet; ++f) clamped = clamped || out->ik[f].limit_clamped;
  if (clamped) {
    VERTEBRA_RETURN_IF_ERROR(
        ik_unbounded_.CalcLegJointPositions(segments_.segments(), s.p, &out->q_needed, &ik_unbounded_results_));
    for (int f = 0; f < kNumFeet; ++f)
      if (!out->ik[f].limit_clamped)
        for (int idx : ik_.joint_indices(f)) out->q_needed[idx] = out->q[idx];
  }
  // Full-body inverse dynamics (inverse_dynamics.h) with the plan's base
  // motion, gravity folded into the base acceleration (A0 = A - R_IB^T g_I),
  // and the planned contact forces at the full tree's foot points.
  {
    const RigidBodyTree& tree = model_->full_tree();
    CalcTreePositions(tree, out->q, &id_data_.tree);
    Mat3 R_IB;
    Vec6 V_B, A0;
    CalcBaseTwistAndAcceleration(b, &R_IB, &V_B, &A0);
    A0.tail<3>() += R_IB.transpose() * Vec3(0.0, 0.0, kGravity);
    std::array<PointForce, kNumFeet> forces;
    for (int f = 0; f < kNumFeet; ++f) {
      const int body = model_->foot_body(f);
      forces[f].body = body;
      forces[f].r_BP_B = id_data_.tree.r_BS[body] + id_data_.tree.R_BS[body] * model_->foot_in_body(f);
      forces[f].f_B = R_IB.transpose() * s.f[f];
    }
    out->base_residual =
        CalcInverseDynamics(tree, &id_data_, V_B, A0, out->qd, out->qdd, forces.data(), kNumFeet, out->tau);
  }
  out->contact = s.contact;
  return Status::Ok();
}

Vec6 JointTrajectoryConverter::PlanBaseAcceleration(const TrajectorySample& s) {
  BaseState b;
  b.r = s.r, b.r_d = s.r_d, b.r_dd = s.r_dd;
  b.theta = s.theta, b.theta_d = s.theta_d, b.theta_dd = s.theta_dd;
  Vec6 A;
  CalcBaseTwistAndAcceleration(b, nullptr, nullptr, &A);
  return A;
}

void JointTrajectoryConverter::FillDynamicsInput(const TrajectorySample& s,
                                                 DynamicsInput* in) const {
  in->theta = s.theta, in->theta_d = s.theta_d, in->theta_dd = s.theta_dd;
  in->r = s.r, in->r_d = s.r_d, in->r_dd = s.r_dd;
  in->num_feet = kNumFeet;
  for (int f = 0; f < kNumFeet; ++f) {
    in->p[f] = s.p[f];
    in->f[f] = s.f[f];
  }
}

Vec6 JointTrajectoryConverter::CdBaseAcceleration(const TrajectorySample& s,
                                                  const JointSample& joints) {
  DynamicsInput in;
  FillDynamicsInput(s, &in);
  in.q = joints.q.data();
  in.q_d = joints.qd.data();
  in.q_dd = joints.qdd.data();
  Vec6 A;
  SolveBaseAcceleration(model_->full_tree(), in, &cd_data_, &A);
  return A;
}

Vec6 JointTrajectoryConverter::TrbdBaseAcceleration(const TrajectorySample& s) {
  if (!SetTorso(*model_, s, &torso_q_, &torso_qd_, &torso_qdd_).ok())
    return Vec6::Constant(std::numeric_limits<double>::quiet_NaN());
  DynamicsInput in;
  FillDynamicsInput(s, &in);
  in.q = torso_q_.data();
  in.q_d = torso_qd_.data();
  in.q_dd = torso_qdd_.data();
  Vec6 A;
  SolveBaseAcceleration(model_->trbd_tree(), in, &trbd_data_, &A);
  return A;
}


}  // namespace vertebra
