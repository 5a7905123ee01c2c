#include "vertebra/model/inverse_dynamics.h"

namespace vertebra {

Vec6 CalcInverseDynamics(const RigidBodyTree& tree, InverseDynamicsData* data, const Vec6& V_B,
                         const Vec6& A0, const Eigen::Ref<const Eigen::VectorXd>& qd,
                         const Eigen::Ref<const Eigen::VectorXd>& qdd, const PointForce* forces,
                         int count, Eigen::Ref<Eigen::VectorXd> tau) {
  TreeData& d = data->tree;
  std::vector<Vec6>& F = data->F;
  const int n = tree.num_bodies();
  d.V[0] = V_B;
  d.A[0] = A0;
  for (int s = 1; s < n; ++s) {
    const TreeBody& b = tree.body(s);
    const int q = b.joint.q_index;
    const Vec6 Sqd = d.S[s] * qd[q];
    d.V[s] = d.V[b.parent] + Sqd;
    d.A[s] = d.A[b.parent] + d.S[s] * qdd[q] + CrossMotionTimes(d.V[s], Sqd);
  }
  for (int s = 0; s < n; ++s) F[s] = d.I[s] * d.A[s] + CrossForceTimes(d.V[s], d.I[s] * d.V[s]);
  for (int k = 0; k < count; ++k) {
    // The force f at point r, as a wrench about B's origin: (r x f; f).
    const PointForce& p = forces[k];
    F[p.body].head<3>() -= p.r_BP_B.cross(p.f_B);
    F[p.body].tail<3>() -= p.f_B;
  }
  for (int s = n - 1; s > 0; --s) {
    const TreeBody& b = tree.body(s);
    tau[b.joint.q_index] = d.S[s].dot(F[s]);
    F[b.parent] += F[s];
  }
  return F[0];
}

}  // namespace vertebra
