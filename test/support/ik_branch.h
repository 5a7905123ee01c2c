// Geometric branch indicators of a leg posture, for IK tests.
#pragma once

#include <array>
#include <cmath>

#include "vertebra/model/leg_chain.h"

namespace vertebra {
namespace test {

// Geometric branch indicators at q, computed from the joint axes alone
// (independent of the solver): the side of the HAA plane the foot is on, and
// the side the knee bends to, with their magnitudes [m^2 or m] for margins.
struct Branch {
  double haa = 0.0;   // (r_F - p_HAA) . (a_HAA x a_HFE) [m]
  double knee = 0.0;  // ((p_KFE - p_HFE) x (r_F - p_KFE)) . a_HFE / (|.| |.|): sin of the knee bend
};

inline Branch BranchAt(const LegKinematics& kin, const LegVector& q) {
  std::array<Vec3, kMaxLegJoints> p, a;
  Vec3 r;
  kin.CalcJointAxes(q, &p, &a, &r);
  const int n = kin.num_joints();
  const int hfe = n - 2, kfe = n - 1;
  Branch b;
  if (n == 3) b.haa = (r - p[0]).dot(a[0].cross(a[1]));
  Vec3 u = p[kfe] - p[hfe], w = r - p[kfe];
  u -= u.dot(a[hfe]) * a[hfe];
  w -= w.dot(a[hfe]) * a[hfe];
  b.knee = u.cross(w).dot(a[hfe]) / (u.norm() * w.norm());
  return b;
}

// True when q is on the nominal branch with margins: HAA side 2 cm, knee bent
// at least asin(0.05) from straight.
inline bool OnNominalBranch(const LegKinematics& kin, const LegVector& q, const LegVector& nominal) {
  const Branch b = BranchAt(kin, q), b0 = BranchAt(kin, nominal);
  const bool haa_ok = kin.num_joints() == 2 || (b.haa * b0.haa > 0.0 && std::abs(b.haa) > 0.02);
  return haa_ok && b.knee * b0.knee > 0.0 && std::abs(b.knee) > 0.05;
}

}  // namespace test
}  // namespace vertebra
