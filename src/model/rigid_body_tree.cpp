#include "vertebra/model/rigid_body_tree.h"

#include <sstream>

namespace vertebra {

void RigidBodyTree::AddBody(TreeBody body) {
  body.spatial_inertia = SpatialInertia(body.mass, body.com, body.inertia_com);
  total_mass_ += body.mass;
  const int index = static_cast<int>(bodies_.size());
  if (index > 0 && body.joint.q_index >= 0) {
    if (body.joint.q_index >= static_cast<int>(joint_body_.size())) {
      joint_body_.resize(body.joint.q_index + 1, -1);
    }
    joint_body_[body.joint.q_index] = index;
    num_joints_ = static_cast<int>(joint_body_.size());
  }
  bodies_.push_back(std::move(body));
  const std::size_t n = bodies_.size();
  std::vector<char> anc(n * n, 0);
  for (std::size_t a = 0; a + 1 < n; ++a)
    for (std::size_t b = 0; b + 1 < n; ++b) anc[a * n + b] = ancestor_[a * (n - 1) + b];
  const int me = static_cast<int>(n) - 1;
  for (int a = me; a >= 0; a = bodies_[a].parent) anc[a * n + me] = 1;
  ancestor_ = std::move(anc);
}

std::string RigidBodyTree::Validate() const {
  std::ostringstream err;
  if (bodies_.empty()) return "tree has no bodies";
  if (bodies_[0].parent != -1) return "body 0 must be the base (parent -1)";
  for (int i = 1; i < num_bodies(); ++i) {
    const TreeBody& b = bodies_[i];
    if (b.parent < 0 || b.parent >= i) {
      err << "body '" << b.name << "' has parent index " << b.parent << ", expected 0.." << i - 1;
      return err.str();
    }
    if (b.joint.q_index < 0) {
      err << "body '" << b.name << "' has no joint index";
      return err.str();
    }
  }
  for (int q = 0; q < num_joints_; ++q)
    if (joint_body_[q] < 0) {
      err << "joint index " << q << " is not used by any body";
      return err.str();
    }
  return {};
}

int RigidBodyTree::FindBody(const std::string& name) const {
  for (int i = 0; i < num_bodies(); ++i)
    if (bodies_[i].name == name) return i;
  return -1;
}

}  // namespace vertebra
