// Random kinematic trees and states for derivative and invariant tests.
#pragma once

#include <random>

#include "vertebra/model/rigid_body_tree.h"

namespace vertebra::testing {

inline Mat3 RandomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}

inline Vec3 RandomVec(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return Vec3(u(rng), u(rng), u(rng));
}

inline Mat3 RandomInertia(std::mt19937& rng, double mass) {
  std::uniform_real_distribution<double> u(0.2, 1.0);
  const Vec3 d(u(rng), u(rng), u(rng));
  // Principal moments of a box with sides d: satisfy the triangle inequality.
  const Vec3 I = mass / 12.0 * Vec3(d.y() * d.y() + d.z() * d.z(), d.x() * d.x() + d.z() * d.z(),
                                    d.x() * d.x() + d.y() * d.y());
  const Mat3 R = RandomRotation(rng);
  return R * I.asDiagonal() * R.transpose();
}

// A tree of 1 + num_joints bodies; joint k hangs body k+1 from a random
// earlier body. `prismatic_mask` bit k makes joint k prismatic; bit 30 makes
// every other joint reversed (sign -1 with swapped transforms).
inline RigidBodyTree RandomTree(std::mt19937& rng, int num_joints, unsigned prismatic_mask = 0,
                                bool chain = false) {
  RigidBodyTree tree;
  std::uniform_real_distribution<double> um(0.5, 5.0);
  TreeBody base;
  base.name = "base";
  base.mass = um(rng) * 4;
  base.com = RandomVec(rng, 0.1);
  base.inertia_com = RandomInertia(rng, base.mass);
  tree.AddBody(base);
  for (int k = 0; k < num_joints; ++k) {
    TreeBody b;
    b.name = "body" + std::to_string(k + 1);
    b.parent = chain ? k : std::uniform_int_distribution<int>(0, k)(rng);
    b.mass = um(rng);
    b.com = RandomVec(rng, 0.2);
    b.inertia_com = RandomInertia(rng, b.mass);
    b.joint.name = "joint" + std::to_string(k);
    b.joint.type = (prismatic_mask >> k) & 1u ? JointType::kPrismatic : JointType::kRevolute;
    b.joint.axis = RandomVec(rng, 1.0).normalized();
    b.joint.X_parent_pre.linear() = RandomRotation(rng);
    b.joint.X_parent_pre.translation() = RandomVec(rng, 0.4);
    b.joint.sign = (k % 2 == 1) ? -1.0 : 1.0;
    b.joint.X_post_child.linear() = RandomRotation(rng);
    b.joint.X_post_child.translation() = RandomVec(rng, 0.2);
    b.joint.q_index = k;
    tree.AddBody(b);
  }
  return tree;
}

}  // namespace vertebra::testing
