#include "vertebra/model/dynamics_residual.h"

#include <cmath>

#include "vertebra/common/euler.h"
#include "vertebra/model/tree_kinematics.h"

namespace vertebra {
namespace {

// Second derivatives of E_B (which depends on roll and pitch only):
// returns d/dtheta_k (dE_B/dtheta_m * w) for the given w, as a 3x3 matrix
// whose column k is  sum_m (d^2 E_B / dtheta_k dtheta_m) w  ...  applied to thetad.
// Here: column k = (d/dtheta_k Edot) thetad, Edot = sum_m dE_m thetad_m.
Mat3 EdotThetadDerivative(double cr, double sr, double cp, double sp, const Vec3& thd) {
  Mat3 rr, rp, pp;
  rr << 0, 0, 0, 0, -cr, -sr * cp, 0, sr, -cr * cp;
  rp << 0, 0, 0, 0, 0, -cr * sp, 0, 0, sr * sp;
  pp << 0, 0, sp, 0, 0, -sr * cp, 0, 0, -cr * cp;
  Mat3 out;
  out.col(0) = (rr * thd.x() + rp * thd.y()) * thd;
  out.col(1) = (rp * thd.x() + pp * thd.y()) * thd;
  out.col(2).setZero();
  return out;
}


}  // namespace

Vec6 CalcDynamicsResidual(const RigidBodyTree& tree, const DynamicsInput& in, DynamicsData* d,
                          DynamicsJacobians* jac) {
  const int nj = tree.num_joints();
  for (int j = 0; j < nj; ++j) {
    d->q[j] = in.q[j];
    d->q_d[j] = in.q_d[j];
    d->q_dd[j] = in.q_dd[j];
  }
  CalcTreePositions(tree, d->q, &d->tree);

  // Base kinematics from the Euler parameterization (Eq. 4-7).
  const EulerZyxTerms et(in.theta);
  const Mat3& R = et.R;
  const Mat3& E = et.E;
  const std::array<Mat3, 3>& dE = et.dE;
  const Mat3 Edot = dE[0] * in.theta_d.x() + dE[1] * in.theta_d.y();
  const Vec3 g_I(0.0, 0.0, -kGravity);
  const Vec3 w = E * in.theta_d;
  const Vec3 wd = E * in.theta_dd + Edot * in.theta_d;
  const Vec3 v = R.transpose() * in.r_d;
  const Vec3 vd = R.transpose() * in.r_dd - w.cross(v);
  const Vec3 g_B = R.transpose() * g_I;
  Vec6 V_B, A0;
  V_B << w, v;
  A0 << wd, vd - g_B;
  d->R_IB = R;
  d->omega_IB_B = w;
  d->v_IB_B = v;

  const Vec6 G = CalcBaseWrench(tree, &d->tree, V_B, A0, d->q_d, d->q_dd,
                                jac ? &d->wrench : nullptr);
  const Vec3& c = d->tree.com_total;
  const Vec3 c_I = in.r + R * c;
  d->r_IG = c_I;
  const Vec3 D_tau = G.head<3>() - c.cross(G.tail<3>());
  const Vec3 D_f = G.tail<3>();

  Vec3 F = Vec3::Zero(), tau_c = Vec3::Zero();
  for (int i = 0; i < in.num_feet; ++i) {
    F += in.f[i];
    tau_c += (in.p[i] - c_I).cross(in.f[i]);
  }
  Vec6 g;
  g << R * D_tau - tau_c, R * D_f - F;
  if (jac == nullptr) return g;

  // dg/dG = Rbar T with T = [[1, -[c]x], [0, 1]]: top rows R dG_top - (R [c]x) dG_bottom.
  const Mat3 Rcx = R * Skew(c);
  auto apply_RT = [&](const auto& dG, auto&& out) __attribute__((always_inline)) {
    out.template topRows<3>().noalias() = R * dG.template topRows<3>();
    out.template topRows<3>().noalias() -= Rcx * dG.template bottomRows<3>();
    out.template bottomRows<3>().noalias() = R * dG.template bottomRows<3>();
  };
  const BaseWrenchDerivatives& wd_ = d->wrench;
  const Mat3 Fx = Skew(F);

  // Joints: through G and through the CoM c (in D_tau and in the contact torque).
  if (nj > 0) {  // (no 6 x 0 blocks: Eigen offsets their null data pointer, UB)
    apply_RT(wd_.d_q, jac->d_q);
    apply_RT(wd_.d_qd, jac->d_q_d);
    apply_RT(wd_.d_qdd, jac->d_q_dd);
  }
  for (int j = 0; j < nj; ++j) {
    const int cj = tree.body_of_joint(j);
    const Vec6& Sj = d->tree.S[cj];
    const Vec3 dc = (Sj.head<3>().cross(d->tree.mc_sub[cj]) + d->tree.m_sub[cj] * Sj.tail<3>()) /
                    d->tree.mass;
    const Vec3 Rdc = R * dc;
    jac->d_q.col(j).head<3>() += (R * G.tail<3>()).cross(Rdc) - F.cross(Rdc);
  }

  // Base translation: r enters only through the contact torque about c_I.
  jac->d_r.setZero();
  jac->d_r.topRows<3>() = -Fx;
  // rd: v = R^T rd, vd = R^T rdd - w x v.
  {
    // dv/drd = R^T, dvd/drd = -[w]x R^T, dvd/drdd = R^T.
    const Mat3 Rt = R.transpose();
    const Mat3 dvd = -Skew(w) * Rt;
    Eigen::Matrix<double, 6, 3> dG;
    dG.noalias() = wd_.d_V.rightCols<3>() * Rt;
    dG.noalias() += wd_.d_A.rightCols<3>() * dvd;
    apply_RT(dG, jac->d_r_d);
    dG.noalias() = wd_.d_A.rightCols<3>() * Rt;
    apply_RT(dG, jac->d_r_dd);
  }
  // Euler rates and accelerations.
  {
    // Columns k: dw = E e_k, dwd = dE_k thetad + Edot e_k, dvd = [v]x dw.
    Mat3 dwd;
    for (int k = 0; k < 3; ++k) dwd.col(k) = dE[k] * in.theta_d;
    dwd += Edot;
    const Mat3 dvd = Skew(v) * E;
    Eigen::Matrix<double, 6, 3> dG;
    dG.noalias() = wd_.d_V.leftCols<3>() * E;
    dG.noalias() += wd_.d_A.leftCols<3>() * dwd;
    dG.noalias() += wd_.d_A.rightCols<3>() * dvd;
    apply_RT(dG, jac->d_theta_d);
    dG.noalias() = wd_.d_A.leftCols<3>() * E;
    apply_RT(dG, jac->d_theta_dd);
  }
  // Euler angles: through R (outer rotation, v, vd, g_B, c_I) and E (w, wd).
  {
    const std::array<Mat3, 3>& dR = et.dR;
    const Mat3 dEdot_thd = EdotThetadDerivative(et.cr, et.sr, et.cp, et.sp, in.theta_d);
    Eigen::Matrix<double, 6, 3> dVs, dAs;
    for (int k = 0; k < 3; ++k) {
      const Vec3 dw = dE[k] * in.theta_d;
      const Vec3 dwd = dE[k] * in.theta_dd + dEdot_thd.col(k);
      const Vec3 dv = dR[k].transpose() * in.r_d;
      const Vec3 dvd = dR[k].transpose() * in.r_dd - dw.cross(v) - w.cross(dv);
      const Vec3 dgB = dR[k].transpose() * g_I;
      dVs.col(k) << dw, dv;
      dAs.col(k) << dwd, dvd - dgB;
    }
    Eigen::Matrix<double, 6, 3> dG;
    dG.noalias() = wd_.d_V * dVs;
    dG.noalias() += wd_.d_A * dAs;
    apply_RT(dG, jac->d_theta);
    for (int k = 0; k < 3; ++k) {
      jac->d_theta.col(k).head<3>() += dR[k] * D_tau - Fx * (dR[k] * c);
      jac->d_theta.col(k).tail<3>() += dR[k] * D_f;
    }
  }
  for (int i = 0; i < kMaxFeet; ++i) {
    if (i >= in.num_feet) {
      jac->d_p[i].setZero();
      jac->d_f[i].setZero();
      continue;
    }
    jac->d_p[i].topRows<3>() = Skew(in.f[i]);
    jac->d_p[i].bottomRows<3>().setZero();
    jac->d_f[i].topRows<3>() = -Skew(in.p[i] - c_I);
    jac->d_f[i].bottomRows<3>() = -Mat3::Identity();
  }
  return g;
}

BaseMotion CalcBaseMotion(const DynamicsInput& in, bool with_derivatives) {
  const EulerZyxTerms et(in.theta, with_derivatives);
  const Mat3& R = et.R;
  const Mat3& E = et.E;
  const Mat3 Edot = et.dE[0] * in.theta_d.x() + et.dE[1] * in.theta_d.y();
  const Vec3 g_I(0.0, 0.0, -kGravity);
  const Vec3 w = E * in.theta_d;
  const Vec3 v = R.transpose() * in.r_d;
  BaseMotion b;
  b.V << w, v;
  b.A << E * in.theta_dd + Edot * in.theta_d, R.transpose() * in.r_dd - w.cross(v) - R.transpose() * g_I;
  if (!with_derivatives) return b;
  const Mat3 Rt = R.transpose();
  b.dV_r_d << Mat3::Zero(), Rt;
  b.dA_r_d << Mat3::Zero(), -Skew(w) * Rt;
  b.dA_r_dd << Mat3::Zero(), Rt;
  Mat3 dwd;
  for (int k = 0; k < 3; ++k) dwd.col(k) = et.dE[k] * in.theta_d;
  dwd += Edot;
  b.dV_theta_d << E, Mat3::Zero();
  b.dA_theta_d << dwd, Skew(v) * E;
  b.dA_theta_dd << E, Mat3::Zero();
  const Mat3 dEdot_thd = EdotThetadDerivative(et.cr, et.sr, et.cp, et.sp, in.theta_d);
  for (int k = 0; k < 3; ++k) {
    const Vec3 dw = et.dE[k] * in.theta_d;
    const Vec3 dv = et.dR[k].transpose() * in.r_d;
    b.dV_theta.col(k) << dw, dv;
    b.dA_theta.col(k) << et.dE[k] * in.theta_dd + dEdot_thd.col(k),
        et.dR[k].transpose() * in.r_dd - dw.cross(v) - w.cross(dv) - et.dR[k].transpose() * g_I;
  }
  return b;
}

Vec6 BaseAccelerationError(const DynamicsData& d, const Vec6& g_d) {
  // A_G base columns = Rbar X*_CB I_C; invert each factor.
  const Vec3& c = d.tree.com_total;
  const Vec3 gt = d.R_IB.transpose() * g_d.head<3>();
  const Vec3 gf = d.R_IB.transpose() * g_d.tail<3>();
  Vec6 D;
  D << gt + c.cross(gf), gf;
  return d.tree.I_sub[0].ldlt().solve(D);
}

}  // namespace vertebra

namespace vertebra {

Vec6 SolveBaseAcceleration(const RigidBodyTree& tree, const DynamicsInput& in_, DynamicsData* d,
                           Vec6* spatial_acceleration_B) {
  DynamicsInput in = in_;
  in.theta_dd.setZero();
  in.r_dd.setZero();
  const Vec6 g0 = CalcDynamicsResidual(tree, in, d, nullptr);
  const Mat3 E = EulerRateToOmegaBody(in.theta);
  const Mat3 Edot = EulerRateToOmegaBodyDot(in.theta, in.theta_d);
  const Vec3& w = d->omega_IB_B;
  const Vec3& v = d->v_IB_B;
  // g_d is affine in the base spatial acceleration with matrix A_G's base columns.
  const Vec6 delta = BaseAccelerationError(*d, g0);
  const Vec3 wd = Edot * in.theta_d - delta.head<3>();
  const Vec3 vd = -w.cross(v) - delta.tail<3>();
  if (spatial_acceleration_B) *spatial_acceleration_B << wd, vd;
  Vec6 out;
  out << E.lu().solve(wd - Edot * in.theta_d), d->R_IB * (vd + w.cross(v));
  return out;
}

}  // namespace vertebra
