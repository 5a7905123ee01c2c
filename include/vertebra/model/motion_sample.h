// One instant of a whole-body motion in the planner's variables, and the
// interface of anything that can be sampled for it. The plan's splines
// (problem/trajectory.h, Trajectory) implement it; the IK layer
// (ik/plan_to_joints.h) converts any SampledMotion, so it needs only this
// header, not the problem layer.
#pragma once

#include <array>

#include <Eigen/Core>

#include "vertebra/common/spatial.h"
#include "vertebra/common/time_grid.h"
#include "vertebra/model/robot_model.h"

namespace vertebra {

// Everything at one time t.
struct TrajectorySample {
  double t = 0.0;
  Vec3 r, r_d, r_dd;              // base position r_IB [m], velocity, acceleration in I
  Vec3 theta, theta_d, theta_dd;  // Euler angles theta_IB [rad] and their rates
  Eigen::VectorXd q, q_d, q_dd;   // torso joints [rad or m] (size 0 in rigid mode)
  std::array<Vec3, kNumFeet> p, p_d, p_dd, f;  // feet p_i [m] in I, forces f_i [N] in I
  std::array<bool, kNumFeet> contact{};
};

// A motion over [0, duration()] that can be sampled at any time.
class SampledMotion {
 public:
  virtual ~SampledMotion() = default;
  virtual double duration() const = 0;         // [s]
  virtual int num_torso_joints() const = 0;    // 0 in rigid mode
  // Everything at t; at a switch (knot, phase boundary) `side` picks the piece.
  // Thread-safe for concurrent calls (const, no shared workspace).
  virtual void Sample(double t, TrajectorySample* out, Side side = Side::kAfter) const = 0;
};

}  // namespace vertebra
