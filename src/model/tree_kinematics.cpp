#include "vertebra/model/tree_kinematics.h"

#include <Eigen/Geometry>

namespace vertebra {
namespace {

// Motion of a joint by q: rotation about (or translation along) axis.
inline void JointMotion(const TreeJoint& j, double q, Mat3* R, Vec3* p) {
  if (j.type == JointType::kRevolute) {
    *R = Eigen::AngleAxisd(j.sign * q, j.axis).toRotationMatrix();
    p->setZero();
  } else {
    R->setIdentity();
    *p = j.sign * q * j.axis;
  }
}

// CalcJointFrame for body > 0, inlined into CalcTreePositions.
[[gnu::always_inline]] inline void JointFrame(const RigidBodyTree& tree, const TreeData& data, int body,
                                              double q, Mat3* R_BJ, Vec3* r_BJ) {
  const TreeBody& b = tree.body(body);
  const int p = b.parent;
  Mat3 Rm;
  Vec3 pm;
  JointMotion(b.joint, q, &Rm, &pm);
  const Mat3 R_Bpre = data.R_BS[p] * b.joint.X_parent_pre.linear();
  const Vec3 r_Bpre = data.r_BS[p] + data.R_BS[p] * b.joint.X_parent_pre.translation();
  *R_BJ = R_Bpre * Rm;
  *r_BJ = r_Bpre + R_Bpre * pm;
}

}  // namespace

void CalcJointFrame(const RigidBodyTree& tree, const TreeData& data, int body, double q,
                    Mat3* R_BJ, Vec3* r_BJ) {
  if (body == 0) {
    R_BJ->setIdentity();
    r_BJ->setZero();
    return;
  }
  JointFrame(tree, data, body, q, R_BJ, r_BJ);
}

void CalcTreeFrames(const RigidBodyTree& tree, const Eigen::Ref<const Eigen::VectorXd>& q, TreeData* d) {
  const int n = tree.num_bodies();
  d->R_BS[0].setIdentity();
  d->r_BS[0].setZero();
  d->S[0].setZero();
  for (int s = 1; s < n; ++s) {
    const TreeBody& b = tree.body(s);
    Mat3 R_BJ;
    Vec3 r_BJ;
    JointFrame(tree, *d, s, q[b.joint.q_index], &R_BJ, &r_BJ);
    const Vec3 a_B = R_BJ * (b.joint.sign * b.joint.axis);
    if (b.joint.type == JointType::kRevolute) {
      d->S[s] << a_B, r_BJ.cross(a_B);
    } else {
      d->S[s] << Vec3::Zero(), a_B;
    }
    d->R_BS[s] = R_BJ * b.joint.X_post_child.linear();
    d->r_BS[s] = r_BJ + R_BJ * b.joint.X_post_child.translation();
  }
}

void CalcTreePositions(const RigidBodyTree& tree, const Eigen::Ref<const Eigen::VectorXd>& q,
                       TreeData* d) {
  CalcTreeFrames(tree, q, d);
  const int n = tree.num_bodies();
  d->mass = 0.0;
  for (int s = 0; s < n; ++s) {
    const TreeBody& b = tree.body(s);
    // Equals TransformInertia(R_BS, r_BS, b.spatial_inertia): the body's
    // inertia about B's origin from its CoM and rotated inertia, with 3x3
    // products instead of two 6x6 ones.
    const Mat3& R = d->R_BS[s];
    d->com[s] = d->r_BS[s] + R * b.com;
    d->I[s] = SpatialInertia(b.mass, d->com[s], R * b.inertia_com * R.transpose());
    d->I_sub[s] = d->I[s];
    d->mc_sub[s] = b.mass * d->com[s];
    d->m_sub[s] = b.mass;
    d->mass += b.mass;
  }
  for (int s = n - 1; s > 0; --s) {
    const int p = tree.body(s).parent;
    d->I_sub[p] += d->I_sub[s];
    d->mc_sub[p] += d->mc_sub[s];
    d->m_sub[p] += d->m_sub[s];
  }
  d->com_total = d->mass > 0.0 ? Vec3(d->mc_sub[0] / d->mass) : Vec3::Zero();
}

void CalcTreeFrameVelocities(const RigidBodyTree& tree, const Eigen::Ref<const Eigen::VectorXd>& qd, TreeData* d) {
  const int n = tree.num_bodies();
  d->V_rel[0].setZero();
  d->S_dot[0].setZero();
  for (int s = 1; s < n; ++s) {
    const TreeBody& b = tree.body(s);
    const Vec6& Vp = d->V_rel[b.parent];
    d->S_dot[s] = CrossMotionTimes(Vp, d->S[s]);
    d->V_rel[s] = Vp + d->S[s] * qd[b.joint.q_index];
  }
}

void CalcTreeVelocities(const RigidBodyTree& tree, const Eigen::Ref<const Eigen::VectorXd>& qd,
                        TreeData* d) {
  CalcTreeFrameVelocities(tree, qd, d);
  const int n = tree.num_bodies();
  Vec3 mcd = Vec3::Zero();
  for (int s = 0; s < n; ++s) {
    const Vec6& V = d->V_rel[s];
    mcd += tree.body(s).mass * (V.tail<3>() + V.head<3>().cross(d->com[s]));
  }
  d->com_total_dot = d->mass > 0.0 ? Vec3(mcd / d->mass) : Vec3::Zero();
}

void CalcPointJacobianInBase(const RigidBodyTree& tree, const TreeData& d, int body,
                             const Vec3& r_BP_B, Eigen::Ref<Eigen::MatrixXd> J) {
  J.setZero();
  for (int s = body; s > 0; s = tree.body(s).parent) {
    const Vec6& S = d.S[s];
    J.col(tree.body(s).joint.q_index) = S.tail<3>() + S.head<3>().cross(r_BP_B);
  }
}

}  // namespace vertebra
