#include "vertebra/problem/leg_swing_torque_constraint.h"

#include <cmath>

#include <ceres/jet.h>

#include "vertebra/model/dynamics_residual.h"
#include "vertebra/problem/foot_in_segment.h"

namespace vertebra {

namespace {

constexpr int kMaxBodies = 12;  // path + leg subtree bodies the stack workspace holds
constexpr double kDamping = 0.02;  // [m/rad] as leg_joint_model.cpp
using Jet = LegSwingDynamics::Jet;

template <typename T>
using V3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using M3 = Eigen::Matrix<T, 3, 3>;

inline double Value(double x) { return x; }
inline double Value(const Jet& x) { return x.a; }

// (A^-1 when lambda = 0, else A^T (A A^T + lambda^2 1)^-1) by the adjugate.
template <typename T>
M3<T> Inverse3(const M3<T>& A, double lambda) {
  const M3<T> B = lambda == 0.0 ? A : M3<T>(A * A.transpose() + M3<T>::Identity() * T(lambda * lambda));
  M3<T> adj;
  adj(0, 0) = B(1, 1) * B(2, 2) - B(1, 2) * B(2, 1);
  adj(0, 1) = B(0, 2) * B(2, 1) - B(0, 1) * B(2, 2);
  adj(0, 2) = B(0, 1) * B(1, 2) - B(0, 2) * B(1, 1);
  adj(1, 0) = B(1, 2) * B(2, 0) - B(1, 0) * B(2, 2);
  adj(1, 1) = B(0, 0) * B(2, 2) - B(0, 2) * B(2, 0);
  adj(1, 2) = B(0, 2) * B(1, 0) - B(0, 0) * B(1, 2);
  adj(2, 0) = B(1, 0) * B(2, 1) - B(1, 1) * B(2, 0);
  adj(2, 1) = B(0, 1) * B(2, 0) - B(0, 0) * B(2, 1);
  adj(2, 2) = B(0, 0) * B(1, 1) - B(0, 1) * B(1, 0);
  const T det = B(0, 0) * adj(0, 0) + B(0, 1) * adj(1, 0) + B(0, 2) * adj(2, 0);
  const M3<T> Binv = adj / det;
  return lambda == 0.0 ? Binv : M3<T>(A.transpose() * Binv);
}

// Spatial motion vector (angular; linear) in B about B's origin.
template <typename T>
struct Motion {
  V3<T> w, v;
};
// V x m (spatial cross product of motion vectors).
template <typename T>
Motion<T> Cross(const Motion<T>& V, const Motion<T>& m) {
  return {V.w.cross(m.w), V.w.cross(m.v) + V.v.cross(m.w)};
}

// Lifts the IK solution q (double) to T: value q, derivative dq/dr times that of r.
inline V3<double> LiftIk(const LegJointModel::State& s, const V3<double>&) { return Vec3(s.q.head<3>()); }
inline V3<Jet> LiftIk(const LegJointModel::State& s, const V3<Jet>& r) {
  V3<Jet> q;
  for (int i = 0; i < 3; ++i) {
    q[i] = Jet(s.q[i]);
    for (int c = 0; c < 3; ++c) q[i].v += s.dq_dr(i, c) * r[c].v;
  }
  return q;
}

}  // namespace

std::optional<LegSwingDynamics> LegSwingDynamics::Make(const RobotModel& model,
                                                       std::shared_ptr<const LegJointModel> leg) {
  const RigidBodyTree& tree = model.full_tree();
  const int nt = model.num_torso_joints();
  LegSwingDynamics d;
  d.leg_ = std::move(leg);
  d.q_nominal_ = model.nominal_torso_positions();
  const int hip = tree.body_of_joint(d.leg_->joint[0]);
  // Path B -> S: the ancestors of the hip body (base excluded), base first.
  std::vector<int> path;
  for (int b = tree.body(hip).parent; b > 0; b = tree.body(b).parent) path.insert(path.begin(), b);
  std::vector<int> full;  // full-tree body of each entry of bodies_
  for (int b : path) {
    const int qj = tree.body(b).joint.q_index;
    if (qj < 0 || qj >= nt) return std::nullopt;  // a non-torso joint above the leg
    Body body;
    body.parent = static_cast<int>(full.size()) - 1;
    body.joint = tree.body(b).joint;
    body.q_slot = static_cast<int>(d.path_joint_.size());
    d.path_joint_.push_back(qj);
    full.push_back(b);
    d.bodies_.push_back(body);
  }
  if (static_cast<int>(d.path_joint_.size()) > kMaxPath) return std::nullopt;
  d.segment_ = static_cast<int>(full.size()) - 1;
  // The leg's subtree in topological order.
  for (int b = hip; b < tree.num_bodies(); ++b) {
    if (!tree.IsAncestorOrSelf(hip, b)) continue;
    const TreeBody& tb = tree.body(b);
    Body body;
    body.leg = true;
    body.joint = tb.joint;
    body.q_slot = -1;
    for (int k = 0; k < 3; ++k)
      if (tb.joint.q_index == d.leg_->joint[k]) body.q_slot = k;
    if (body.q_slot < 0 || tb.joint.type != JointType::kRevolute) return std::nullopt;  // an extra joint in the leg
    body.parent = -2;
    for (int k = 0; k < static_cast<int>(full.size()); ++k)
      if (full[k] == tb.parent) body.parent = k;
    if (tb.parent == 0) body.parent = -1;
    if (body.parent == -2) return std::nullopt;
    body.mass = tb.mass;
    body.com = tb.com;
    body.inertia_com = tb.inertia_com;
    d.leg_body_[body.q_slot] = static_cast<int>(full.size());
    full.push_back(b);
    d.bodies_.push_back(body);
  }
  if (static_cast<int>(d.bodies_.size()) > kMaxBodies) return std::nullopt;
  d.foot_body_ = -1;
  for (int k = 0; k < static_cast<int>(full.size()); ++k)
    if (full[k] == model.foot_body(d.leg_->foot)) d.foot_body_ = k;
  if (d.foot_body_ < 0 || !d.bodies_[d.foot_body_].leg) return std::nullopt;
  d.foot_in_body_ = model.foot_in_body(d.leg_->foot);
  const int n = static_cast<int>(d.bodies_.size());
  d.below_.assign(3 * n, 0);
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < n; ++k) d.below_[j * n + k] = tree.IsAncestorOrSelf(full[d.leg_body_[j]], full[k]);
  return d;
}

template <typename T>
void LegSwingDynamics::Calc(const SwingTorqueInput<T>& in, LegJointModel::State* state, V3<T>* tau) const {
  using std::cos;
  using std::sin;
  const int n = static_cast<int>(bodies_.size());
  // Base: R = R_IB (ZYX), omega = E_B thetad, omegad = d/dt (E_B thetad).
  const T cr = cos(in.theta[0]), sr = sin(in.theta[0]);
  const T cp = cos(in.theta[1]), sp = sin(in.theta[1]);
  const T cy = cos(in.theta[2]), sy = sin(in.theta[2]);
  M3<T> R;
  R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr, sy * cp, sy * sp * sr + cy * cr,
      sy * sp * cr - cy * sr, -sp, cp * sr, cp * cr;
  const T &rd = in.theta_d[0], &pd = in.theta_d[1], &yd = in.theta_d[2];
  const T &rdd = in.theta_dd[0], &pdd = in.theta_dd[1], &ydd = in.theta_dd[2];
  V3<T> omega(rd - sp * yd, cr * pd + sr * cp * yd, -sr * pd + cr * cp * yd);
  V3<T> omegad(rdd - cp * pd * yd - sp * ydd,
               -sr * rd * pd + cr * pdd + cr * rd * cp * yd - sr * sp * pd * yd + sr * cp * ydd,
               -cr * rd * pd - sr * pdd - sr * rd * cp * yd - cr * sp * pd * yd + cr * cp * ydd);
  const V3<T> g_I(T(0.0), T(0.0), T(-kGravity));
  const M3<T> Rt = R.transpose();
  const V3<T> v = Rt * in.r_d;
  const Motion<T> V0{omega, v};
  const Motion<T> A0{omegad, V3<T>(Rt * (in.r_dd - g_I) - omega.cross(v))};

  std::array<M3<T>, kMaxBodies> Rb;
  std::array<V3<T>, kMaxBodies> rb;
  std::array<Motion<T>, kMaxBodies> S, V, A;
  // Joint frame and body pose of body k at joint position q (products with the
  // constant transforms stay Jet x double).
  auto frame = [&](int k, const T& q) {
    const Body& b = bodies_[k];
    const Mat3 Rpre = b.joint.X_parent_pre.linear();
    const Vec3 tpre = b.joint.X_parent_pre.translation();
    M3<T> R_pre;
    V3<T> r_J;
    if (b.parent < 0) {
      R_pre = Rpre.cast<T>();
      r_J = tpre.cast<T>();
    } else {
      R_pre = Rb[b.parent] * Rpre;
      r_J = rb[b.parent] + Rb[b.parent] * tpre;
    }
    const Vec3 axis = b.joint.sign * b.joint.axis;
    M3<T> R_J;
    if (b.joint.type == JointType::kRevolute) {
      // R_pre Rot(axis, q) = R_pre + sin q (R_pre K) + (1 - cos q) (R_pre K^2), K = [axis]x.
      const Mat3 K = Skew(axis);
      const T s = sin(q), c = cos(q);
      R_J = R_pre + (R_pre * K) * s + (R_pre * Mat3(K * K)) * (T(1.0) - c);
      const V3<T> a = R_pre * axis;  // the axis is invariant under its own rotation
      S[k] = {a, r_J.cross(a)};
    } else {
      R_J = R_pre;
      const V3<T> a = R_pre * axis;
      r_J += a * q;
      S[k] = {V3<T>::Zero(), a};
    }
    Rb[k] = R_J * Mat3(b.joint.X_post_child.linear());
    rb[k] = r_J + R_J * Vec3(b.joint.X_post_child.translation());
  };
  auto parent_motion = [&](int k, const std::array<Motion<T>, kMaxBodies>& X, const Motion<T>& X0) {
    return bodies_[k].parent < 0 ? X0 : X[bodies_[k].parent];
  };
  // Path B -> S.
  int k = 0;
  for (; k < n && !bodies_[k].leg; ++k) {
    const int s = bodies_[k].q_slot;
    frame(k, in.q[s]);
    const Motion<T> Sqd{S[k].w * in.q_d[s], S[k].v * in.q_d[s]};
    const Motion<T> Vp = parent_motion(k, V, V0), Ap = parent_motion(k, A, A0);
    V[k] = {Vp.w + Sqd.w, Vp.v + Sqd.v};
    const Motion<T> c = Cross(V[k], Sqd);
    A[k] = {Ap.w + S[k].w * in.q_dd[s] + c.w, Ap.v + S[k].v * in.q_dd[s] + c.v};
  }
  const int first_leg = k;
  const M3<T> R_BS = segment_ < 0 ? M3<T>(M3<T>::Identity()) : Rb[segment_];
  const V3<T> r_BS = segment_ < 0 ? V3<T>(V3<T>::Zero()) : rb[segment_];
  const Motion<T> VS = segment_ < 0 ? V0 : V[segment_];
  // IK at the foot relative to S.
  const V3<T> y = Rt * in.d;
  const V3<T> r_SF = R_BS.transpose() * (y - r_BS);
  leg_->Solve(Vec3(Value(r_SF[0]), Value(r_SF[1]), Value(r_SF[2])), state);
  const V3<T> q = LiftIk(*state, r_SF);
  for (k = first_leg; k < n; ++k) frame(k, q[bodies_[k].q_slot]);
  const V3<T> x_F = rb[foot_body_] + Rb[foot_body_] * foot_in_body_;
  M3<T> J;
  for (int j = 0; j < 3; ++j) J.col(j) = S[leg_body_[j]].v + S[leg_body_[j]].w.cross(x_F);
  const M3<T> J_inv = Inverse3<T>(J, state->invertible ? 0.0 : kDamping);
  const V3<T> qd = J_inv * (Rt * in.p_d - (VS.v + VS.w.cross(x_F)));
  // Leg rates, and accelerations with qdd = 0.
  for (k = first_leg; k < n; ++k) {
    const T qdk = qd[bodies_[k].q_slot];
    const Motion<T> Sqd{S[k].w * qdk, S[k].v * qdk};
    const Motion<T> Vp = parent_motion(k, V, V0), Ap = parent_motion(k, A, A0);
    V[k] = {Vp.w + Sqd.w, Vp.v + Sqd.v};
    const Motion<T> c = Cross(V[k], Sqd);
    A[k] = {Ap.w + c.w, Ap.v + c.v};
  }
  const Motion<T>& VF = V[foot_body_];
  const Motion<T>& AF = A[foot_body_];
  const V3<T> a0 = AF.v + AF.w.cross(x_F) + VF.w.cross(VF.v + VF.w.cross(x_F));
  const V3<T> qdd = J_inv * (Rt * (in.p_dd - g_I) - a0);
  for (k = first_leg; k < n; ++k)
    for (int j = 0; j < 3; ++j)
      if (below_[j * n + k]) {
        A[k].w += S[leg_body_[j]].w * qdd[j];
        A[k].v += S[leg_body_[j]].v * qdd[j];
      }
  // Newton-Euler per leg body, then tau_j = S_j . sum of the wrenches below j.
  std::array<V3<T>, kMaxBodies> fk, nk;
  for (k = first_leg; k < n; ++k) {
    const Body& b = bodies_[k];
    const V3<T> c = rb[k] + Rb[k] * b.com;
    const V3<T>& w = V[k].w;
    const V3<T> a_c = A[k].v + A[k].w.cross(c) + w.cross(V[k].v + w.cross(c));
    fk[k] = a_c * b.mass;
    // I_c x = R_Bk (I_com (R_Bk^T x)).
    const M3<T> Rt_k = Rb[k].transpose();
    const V3<T> Iw = Rb[k] * V3<T>(b.inertia_com * V3<T>(Rt_k * w));
    const V3<T> Ia = Rb[k] * V3<T>(b.inertia_com * V3<T>(Rt_k * A[k].w));
    nk[k] = Ia + w.cross(Iw) + c.cross(fk[k]);
  }
  for (int j = 0; j < 3; ++j) {
    V3<T> f = V3<T>::Zero(), m = V3<T>::Zero();
    for (k = first_leg; k < n; ++k)
      if (below_[j * n + k]) {
        f += fk[k];
        m += nk[k];
      }
    const Motion<T>& Sj = S[leg_body_[j]];
    (*tau)[j] = Sj.w.dot(m) + Sj.v.dot(f);
  }
}

template void LegSwingDynamics::Calc<double>(const SwingTorqueInput<double>&, LegJointModel::State*, Vec3*) const;
template void LegSwingDynamics::Calc<Jet>(const SwingTorqueInput<Jet>&, LegJointModel::State*, V3<Jet>*) const;

Vec3 LegSwingDynamics::CalcFromSample(const TrajectorySample& s, LegJointModel::State* state) const {
  SwingTorqueInput<double> in;
  const int i = leg_->foot;
  in.theta = s.theta;
  in.theta_d = s.theta_d;
  in.theta_dd = s.theta_dd;
  in.d = s.p[i] - s.r;
  in.r_d = s.r_d;
  in.r_dd = s.r_dd;
  in.p_d = s.p_d[i];
  in.p_dd = s.p_dd[i];
  for (std::size_t k = 0; k < path_joint_.size(); ++k) {
    const int j = path_joint_[k];
    const bool torso = s.q.size() > j;
    in.q[k] = torso ? s.q[j] : q_nominal_[j];
    in.q_d[k] = torso ? s.q_d[j] : 0.0;
    in.q_dd[k] = torso ? s.q_dd[j] : 0.0;
  }
  Vec3 tau;
  Calc(in, state, &tau);
  return tau;
}

std::unique_ptr<LegSwingTorqueConstraint> LegSwingTorqueConstraint::Make(const RobotModel& model,
                                                                         std::shared_ptr<const LegJointModel> leg,
                                                                         Trajectory* traj, double t, Side side) {
  std::vector<LimitRow> rows = SymmetricLimitRows(leg->effort, leg->n);
  if (rows.empty()) return nullptr;
  std::optional<LegSwingDynamics> dyn = LegSwingDynamics::Make(model, std::move(leg));
  if (!dyn) return nullptr;
  return std::unique_ptr<LegSwingTorqueConstraint>(
      new LegSwingTorqueConstraint(model, std::move(*dyn), std::move(rows), traj, t, side));
}

LegSwingTorqueConstraint::LegSwingTorqueConstraint(const RobotModel& model, LegSwingDynamics dyn,
                                                   std::vector<LimitRow> rows, Trajectory* traj, double t, Side side)
    : Constraint(ConstraintFamily::kLegSwingTorque, t, JointTorqueScale(model)),
      dyn_(std::move(dyn)),
      rows_(std::move(rows)),
      q_(model.nominal_torso_positions()) {
  pos_ = NodeSample::Make(traj->base_position(), t, &params_, side);
  eul_ = NodeSample::Make(traj->base_euler(), t, &params_, side);
  if (traj->torso() != nullptr) torso_ = NodeSample::Make(*traj->torso(), t, &params_, side);
  foot_ = PhaseSample::Make(traj->foot(dyn_.leg().foot), t, &params_, side);
  nt_ = torso_ ? traj->torso()->dim() : 0;
  qd_.setZero(q_.size());
  qdd_.setZero(q_.size());
  const int nr = static_cast<int>(rows_.size());
  for (RowMajorMatrix* m : {&wq_, &wqd_, &wqdd_}) m->setZero(nr, nt_);
  Finalize(std::vector<RowType>(rows_.size(), RowType::kInequality));
}

template <typename T>
void LegSwingTorqueConstraint::Sample(double const* const* p, SwingTorqueInput<T>* in) const {
  Vec3 r, rd, rdd, th, thd, thdd, pf, pfd, pfdd;
  pos_.Eval(p, r.data(), rd.data(), rdd.data());
  eul_.Eval(p, th.data(), thd.data(), thdd.data());
  foot_.Eval(p, &pf, &pfd, &pfdd);
  if (torso_) torso_->Eval(p, q_.data(), qd_.data(), qdd_.data());
  const Vec3 d = pf - r;
  const Vec3* src[8] = {&th, &thd, &thdd, &d, &rd, &rdd, &pfd, &pfdd};
  V3<T>* dst[8] = {&in->theta, &in->theta_d, &in->theta_dd, &in->d, &in->r_d, &in->r_dd, &in->p_d, &in->p_dd};
  for (int b = 0; b < 8; ++b)
    for (int c = 0; c < 3; ++c) (*dst[b])[c] = T((*src[b])[c]);
  const std::vector<int>& path = dyn_.path_joints();
  for (std::size_t k = 0; k < path.size(); ++k) {
    in->q[k] = T(q_[path[k]]);
    in->q_d[k] = T(qd_[path[k]]);
    in->q_dd[k] = T(qdd_[path[k]]);
  }
  if constexpr (std::is_same_v<T, Jet>) {
    for (int b = 0; b < 8; ++b)
      for (int c = 0; c < 3; ++c) (*dst[b])[c].v[3 * b + c] = 1.0;
    if (torso_)  // torso joints without spline variables (rigid mode) stay constant
      for (std::size_t k = 0; k < path.size(); ++k) {
        in->q[k].v[24 + 3 * k] = 1.0;
        in->q_d[k].v[24 + 3 * k + 1] = 1.0;
        in->q_dd[k].v[24 + 3 * k + 2] = 1.0;
      }
  }
}

bool LegSwingTorqueConstraint::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  const double s = 1.0 / scale();
  const int nr = static_cast<int>(rows_.size());
  if (jacobians == nullptr) {
    SwingTorqueInput<double> in;
    Sample(p, &in);
    Vec3 tau;
    dyn_.Calc(in, &state_, &tau);
    for (int k = 0; k < nr; ++k) residuals[k] = s * (rows_[k].sign * tau[rows_[k].index] + rows_[k].offset);
    return true;
  }
  SwingTorqueInput<Jet> in;
  Sample(p, &in);
  V3<Jet> tau;
  dyn_.Calc(in, &state_, &tau);
  ZeroJacobians(nr, parameter_block_sizes(), jacobians);
  // dc/d(input) per row, grouped as the splines take them (row-major nr x 3).
  double D[8][FootInSegment::kMaxRows * 3];
  for (int k = 0; k < nr; ++k) {
    const Jet& tk = tau[rows_[k].index];
    const double w = s * rows_[k].sign;
    residuals[k] = s * (rows_[k].sign * tk.a + rows_[k].offset);
    for (int b = 0; b < 8; ++b)
      for (int c = 0; c < 3; ++c) D[b][3 * k + c] = w * tk.v[3 * b + c];
  }
  AddNodeJacobian(eul_, nr, D[0], D[1], D[2], jacobians);
  AddPhaseJacobian(foot_, nr, D[3], D[6], D[7], jacobians);
  for (int k = 0; k < 3 * nr; ++k) D[3][k] = -D[3][k];  // d/dr = -d/d(p - r)
  AddNodeJacobian(pos_, nr, D[3], D[4], D[5], jacobians);
  if (torso_) {
    wq_.setZero();
    wqd_.setZero();
    wqdd_.setZero();
    const std::vector<int>& path = dyn_.path_joints();
    for (int k = 0; k < nr; ++k) {
      const Jet& tk = tau[rows_[k].index];
      const double w = s * rows_[k].sign;
      for (std::size_t j = 0; j < path.size(); ++j) {
        wq_(k, path[j]) = w * tk.v[24 + 3 * j];
        wqd_(k, path[j]) = w * tk.v[24 + 3 * j + 1];
        wqdd_(k, path[j]) = w * tk.v[24 + 3 * j + 2];
      }
    }
    AddNodeJacobian(*torso_, nr, wq_.data(), wqd_.data(), wqdd_.data(), jacobians);
  }
  return true;
}

bool LegSwingTorqueConstraint::InsideWorkspace(double const* const* p) const {
  SwingTorqueInput<double> in;
  Sample(p, &in);
  Vec3 tau;
  dyn_.Calc(in, &state_, &tau);
  return state_.exact;
}

}  // namespace vertebra
