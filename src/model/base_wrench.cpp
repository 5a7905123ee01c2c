#include "vertebra/model/base_wrench.h"

namespace vertebra {
namespace {

// CrossMotionTimes and CrossForceTimes (spatial.h), forced inline: in the
// loops below the compiler otherwise emits calls.
[[gnu::always_inline]] inline Vec6 Xm(const Vec6& m, const Vec6& n) {
  // (w; v) x (a; b) = (w x a; w x b + v x a)
  const double w0 = m[0], w1 = m[1], w2 = m[2], v0 = m[3], v1 = m[4], v2 = m[5];
  const double a0 = n[0], a1 = n[1], a2 = n[2], b0 = n[3], b1 = n[4], b2 = n[5];
  Vec6 r;
  r << w1 * a2 - w2 * a1, w2 * a0 - w0 * a2, w0 * a1 - w1 * a0,
       w1 * b2 - w2 * b1 + v1 * a2 - v2 * a1,
       w2 * b0 - w0 * b2 + v2 * a0 - v0 * a2,
       w0 * b1 - w1 * b0 + v0 * a1 - v1 * a0;
  return r;
}
[[gnu::always_inline]] inline Vec6 Xf(const Vec6& m, const Vec6& f) {
  // (w; v) x* (t; g) = (w x t + v x g; w x g)
  const double w0 = m[0], w1 = m[1], w2 = m[2], v0 = m[3], v1 = m[4], v2 = m[5];
  const double t0 = f[0], t1 = f[1], t2 = f[2], g0 = f[3], g1 = f[4], g2 = f[5];
  Vec6 r;
  r << w1 * t2 - w2 * t1 + v1 * g2 - v2 * g1,
       w2 * t0 - w0 * t2 + v2 * g0 - v0 * g2,
       w0 * t1 - w1 * t0 + v0 * g1 - v1 * g0,
       w1 * g2 - w2 * g1, w2 * g0 - w0 * g2, w0 * g1 - w1 * g0;
  return r;
}

// CrossForce(m) * M, column by column.
[[gnu::always_inline]] inline Mat6 CrossForceTimesMatrix(const Vec6& m, const Mat6& M) {
  Mat6 out;
  for (int k = 0; k < 6; ++k) out.col(k) = Xf(m, M.col(k));
  return out;
}

}  // namespace

Vec6 CalcBaseWrench(const RigidBodyTree& tree, TreeData* d, const Vec6& V_B, const Vec6& A0,
                    const Eigen::Ref<const Eigen::VectorXd>& qd,
                    const Eigen::Ref<const Eigen::VectorXd>& qdd,
                    BaseWrenchDerivatives* out) {
  const int n = tree.num_bodies();
  d->V[0] = V_B;
  d->A[0] = A0;
  for (int s = 1; s < n; ++s) {
    const TreeBody& b = tree.body(s);
    const int q = b.joint.q_index;
    const Vec6 Sqd = d->S[s] * qd[q];
    d->V[s] = d->V[b.parent] + Sqd;
    d->A[s] = d->A[b.parent] + d->S[s] * qdd[q] + Xm(d->V[s], Sqd);
  }
  Vec6 G = Vec6::Zero();
  for (int s = 0; s < n; ++s) {
    d->IV[s] = d->I[s] * d->V[s];
    G += d->I[s] * d->A[s] + Xf(d->V[s], d->IV[s]);
  }
  if (out == nullptr) return G;

  out->d_A = d->I_sub[0];
  // dG/dV_B = sum_S ( -I_S [V_rel_S]x + [V_S]x* I_S + dJ(I_S V_S) ), with
  // V_S = V_B + V_rel_S, regrouped (same value, fewer 6x6 products):
  //   [V_B]x* I_sub[0] + J(sum_S I_S V_S) + sum_{S>0} (M_S + M_S^T),
  // M_S = [V_rel_S]x* I_S, since -I [u]x = I [u]x*^T = ([u]x* I)^T.
  Vec6 IV_sum = Vec6::Zero();
  for (int s = 0; s < n; ++s) IV_sum += d->IV[s];
  out->d_V = CrossForceTimesMatrix(V_B, d->I_sub[0]) + CrossForceJacobianWrtMotion(IV_sum);
  for (int s = 1; s < n; ++s) {
    const Mat6 M = CrossForceTimesMatrix(d->V[s] - V_B, d->I[s]);
    out->d_V += M + M.transpose();
  }

  for (int j = 0; j < tree.num_joints(); ++j) {
    const int cj = tree.body_of_joint(j);
    const Vec6& D = d->S[cj];
    const Vec6& Vc = d->V[cj];
    const Vec6& Ac = d->A[cj];
    const Vec6 DxVc = Xm(D, Vc);
    out->d_qdd.col(j) = d->I_sub[cj] * D;
    Vec6 dq = Vec6::Zero(), dqd = Vec6::Zero();
    for (int s = cj; s < n; ++s) {
      if (!tree.IsAncestorOrSelf(cj, s)) continue;
      const Mat6& I = d->I[s];
      const Vec6& V = d->V[s];
      const Vec6& A = d->A[s];
      const Vec6& IV = d->IV[s];
      // d/dqd_j: dV = D, dA = D x V - 2 D x Vc.
      const Vec6 dA_qd = Xm(D, V) - 2.0 * DxVc;
      dqd += I * dA_qd + Xf(D, IV) + Xf(V, I * D);
      // d/dq_j: the subtree turns about the screw D, so
      //   dV = D x (V - Vc),  dA = D x (A - Ac) - (D x Vc) x (V - Vc),
      //   dI = D x* I - I D x,
      // and dG = dI A + I dA + dV x* IV + V x* (dI V + I dV). The I terms
      // combine: dI A + I dA = D x* (I A) + I (dA - D x A) with
      // dA - D x A = -D x Ac - (D x Vc) x (V - Vc), and dI V + I dV =
      // D x* IV - I (D x Vc).
      const Vec6 dV = Xm(D, V - Vc);
      const Vec6 dA_rot = -Xm(D, Ac) - Xm(DxVc, V - Vc);
      dq += Xf(D, I * A) + I * dA_rot + Xf(dV, IV) +
            Xf(V, Xf(D, IV) - I * DxVc);
    }
    out->d_q.col(j) = dq;
    out->d_qd.col(j) = dqd;
  }
  return G;
}

void CalcJointTorques(const RigidBodyTree& tree, const TreeData& d, const Vec6& V_B, const std::vector<Vec6>* W,
                      Eigen::Ref<Eigen::VectorXd> tau, JointTorqueDerivatives* out) {
  const int n = tree.num_bodies();
  const int nj = tree.num_joints();
  auto body_wrench = [&](int s) -> Vec6 {
    Vec6 G = d.I[s] * d.A[s] + Xf(d.V[s], d.IV[s]);
    if (W != nullptr) G -= (*W)[s];
    return G;
  };
  // W is given in B and does not depend on q (the contact points and forces
  // are fixed in I): only the inertial terms and S_j move with the joints.
  for (int j = 0; j < nj; ++j) {
    const int cj = tree.body_of_joint(j);
    Vec6 G = Vec6::Zero();
    for (int s = cj; s < n; ++s)
      if (tree.IsAncestorOrSelf(cj, s)) G += body_wrench(s);
    tau[j] = d.S[cj].dot(G);
    if (out == nullptr) continue;
    const Vec6& Sj = d.S[cj];
    out->d_A.row(j) = Sj.transpose() * d.I_sub[cj];
    Mat6 dV = Mat6::Zero();
    for (int s = cj; s < n; ++s) {
      if (!tree.IsAncestorOrSelf(cj, s)) continue;
      const Mat6& I = d.I[s];
      const Vec6 Vrel = d.V[s] - V_B;
      Mat6 M;
      for (int c = 0; c < 6; ++c) M.col(c) = -I * Xm(Vrel, Mat6::Identity().col(c));
      dV += M + CrossForceTimesMatrix(d.V[s], I) + CrossForceJacobianWrtMotion(d.IV[s]);
    }
    out->d_V.row(j) = Sj.transpose() * dV;
    for (int k = 0; k < nj; ++k) {
      const int ck = tree.body_of_joint(k);
      const Vec6& D = d.S[ck];
      const Vec6& Vc = d.V[ck];
      const Vec6& Ac = d.A[ck];
      const Vec6 DxVc = Xm(D, Vc);
      double dq = 0.0, dqd = 0.0, dqdd = 0.0;
      // Bodies moved by joint k among those joint j carries.
      const int top = tree.IsAncestorOrSelf(ck, cj) ? cj : (tree.IsAncestorOrSelf(cj, ck) ? ck : -1);
      if (top >= 0) {
        Vec6 gq = Vec6::Zero(), gqd = Vec6::Zero(), gqdd = Vec6::Zero();
        for (int s = top; s < n; ++s) {
          if (!tree.IsAncestorOrSelf(top, s)) continue;
          const Mat6& I = d.I[s];
          const Vec6& V = d.V[s];
          const Vec6& A = d.A[s];
          const Vec6& IV = d.IV[s];
          gqdd += I * D;
          gqd += I * (Xm(D, V) - 2.0 * DxVc) + Xf(D, IV) + Xf(V, I * D);
          const Vec6 dVs = Xm(D, V - Vc);
          const Vec6 dA_rot = -Xm(D, Ac) - Xm(DxVc, V - Vc);
          gq += Xf(D, I * A) + I * dA_rot + Xf(dVs, IV) + Xf(V, Xf(D, IV) - I * DxVc);
        }
        dq = Sj.dot(gq);
        dqd = Sj.dot(gqd);
        dqdd = Sj.dot(gqdd);
      }
      if (ck != cj && tree.IsAncestorOrSelf(ck, cj)) dq += Xm(D, Sj).dot(G);
      out->d_q(j, k) = dq;
      out->d_qd(j, k) = dqd;
      out->d_qdd(j, k) = dqdd;
    }
  }
}

}  // namespace vertebra
