#include "vertebra/model/base_wrench.h"

namespace vertebra {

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
    d->A[s] = d->A[b.parent] + d->S[s] * qdd[q] + CrossMotionTimes(d->V[s], Sqd);
  }
  Vec6 G = Vec6::Zero();
  for (int s = 0; s < n; ++s) {
    d->IV[s] = d->I[s] * d->V[s];
    G += d->I[s] * d->A[s] + CrossForceTimes(d->V[s], d->IV[s]);
  }
  if (out == nullptr) return G;

  out->d_A = d->I_sub[0];
  out->d_V.setZero();
  for (int s = 0; s < n; ++s) {
    const Vec6 V_rel = d->V[s] - V_B;
    out->d_V += -d->I[s] * CrossMotion(V_rel) + CrossForce(d->V[s]) * d->I[s] +
                CrossForceJacobianWrtMotion(d->IV[s]);
  }

  for (int j = 0; j < tree.num_joints(); ++j) {
    const int cj = tree.body_of_joint(j);
    const Vec6& D = d->S[cj];
    const Vec6& Vc = d->V[cj];
    const Vec6& Ac = d->A[cj];
    const Vec6 DxVc = CrossMotionTimes(D, Vc);
    out->d_qdd.col(j) = d->I_sub[cj] * D;
    Vec6 dq = Vec6::Zero(), dqd = Vec6::Zero();
    for (int s = cj; s < n; ++s) {
      if (!tree.IsAncestorOrSelf(cj, s)) continue;
      const Mat6& I = d->I[s];
      const Vec6& V = d->V[s];
      const Vec6& A = d->A[s];
      const Vec6& IV = d->IV[s];
      // d/dqd_j: dV = D, dA = D x V - 2 D x Vc.
      const Vec6 dA_qd = CrossMotionTimes(D, V) - 2.0 * DxVc;
      dqd += I * dA_qd + CrossForceTimes(D, IV) + CrossForceTimes(V, I * D);
      // d/dq_j: the subtree turns about the screw D.
      const Vec6 dV = CrossMotionTimes(D, V - Vc);
      const Vec6 dA = CrossMotionTimes(D, A - Ac) - CrossMotionTimes(DxVc, V - Vc);
      const Vec6 dI_A = CrossForceTimes(D, I * A) - I * CrossMotionTimes(D, A);
      const Vec6 dI_V = CrossForceTimes(D, IV) - I * CrossMotionTimes(D, V);
      dq += dI_A + I * dA + CrossForceTimes(dV, IV) + CrossForceTimes(V, dI_V + I * dV);
    }
    out->d_q.col(j) = dq;
    out->d_qd.col(j) = dqd;
  }
  return G;
}

}  // namespace vertebra
