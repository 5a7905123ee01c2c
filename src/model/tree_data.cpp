#include "vertebra/model/tree_data.h"

namespace vertebra {

TreeData::TreeData(const RigidBodyTree& tree) {
  const std::size_t n = static_cast<std::size_t>(tree.num_bodies());
  R_BS.assign(n, Mat3::Identity());
  r_BS.assign(n, Vec3::Zero());
  S.assign(n, Vec6::Zero());
  I.assign(n, Mat6::Zero());
  I_sub.assign(n, Mat6::Zero());
  com.assign(n, Vec3::Zero());
  mc_sub.assign(n, Vec3::Zero());
  m_sub.assign(n, 0.0);
  V_rel.assign(n, Vec6::Zero());
  S_dot.assign(n, Vec6::Zero());
  V.assign(n, Vec6::Zero());
  A.assign(n, Vec6::Zero());
  IV.assign(n, Vec6::Zero());
  I_dot_sub.assign(n, Mat6::Zero());
}

}  // namespace vertebra
