// Hand-built leg chains with realistic geometry for kinematics and IK tests.
// Each comes with joint limits, a nominal posture and a sampling box inside
// the limits. All positions [m] and angles [rad]; chains start in the frame
// of the torso segment S.
#pragma once

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "vertebra/model/leg_chain.h"
#include "vertebra/model/robot_model.h"

namespace vertebra {
namespace test {

struct TestLeg {
  std::string name;
  LegChain chain;
  Eigen::VectorXd nominal;
  std::vector<JointLimits> limits;
  Eigen::VectorXd sample_lower, sample_upper;  // sampling box, inside the limits
};

inline Eigen::Isometry3d Translation(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Vec3(x, y, z);
  return X;
}

// URDF-style origin: translation xyz, then fixed-axis roll-pitch-yaw.
inline Eigen::Isometry3d Origin(double x, double y, double z, double roll, double pitch,
                                double yaw) {
  Eigen::Isometry3d X = Translation(x, y, z);
  X.linear() = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
                Eigen::AngleAxisd(roll, Vec3::UnitX()))
                   .toRotationMatrix();
  return X;
}

inline LegChainJoint Revolute(const Eigen::Isometry3d& X_prev, const Vec3& axis) {
  LegChainJoint j;
  j.X_prev_joint = X_prev;
  j.axis = axis;
  j.type = JointType::kRevolute;
  return j;
}

inline JointLimits Limits(double lo, double hi) {
  JointLimits l;
  l.lower = lo;
  l.upper = hi;
  l.velocity = 12.0;
  return l;
}

inline Eigen::VectorXd Vec(std::initializer_list<double> v) {
  Eigen::VectorXd x(static_cast<int>(v.size()));
  int i = 0;
  for (double d : v) x[i++] = d;
  return x;
}

// Spot-like left-front leg: HAA about x, HFE/KFE about y, lateral hip-roll
// offset 0.110945 m, knee at (0.025, 0, -0.3205) from HFE, foot 0.35 m below the knee.
inline TestLeg SpotLikeLeg() {
  TestLeg leg;
  leg.name = "spot_like_LF";
  leg.chain.joints = {Revolute(Translation(0.29785, 0.055, 0.0), Vec3::UnitX()),
                      Revolute(Translation(0.0, 0.110945, 0.0), Vec3::UnitY()),
                      Revolute(Translation(0.025, 0.0, -0.3205), Vec3::UnitY())};
  leg.chain.r_last_foot = Vec3(0.0, 0.0, -0.35);
  leg.nominal = Vec({0.0, 0.8, -1.6});
  leg.limits = {Limits(-0.785, 0.785), Limits(-0.898, 2.295), Limits(-2.793, -0.255)};
  leg.sample_lower = Vec({-0.7, -0.6, -2.7});
  leg.sample_upper = Vec({0.7, 1.6, -0.3});
  return leg;
}

// The Spot-like right-front leg: the left one mirrored in the xz plane, with
// the HAA axis along -x (as some URDFs define it), which flips the HAA root.
inline TestLeg SpotLikeRightLeg() {
  TestLeg leg = SpotLikeLeg();
  leg.name = "spot_like_RF";
  leg.chain.joints[0].X_prev_joint = Translation(0.29785, -0.055, 0.0);
  leg.chain.joints[1].X_prev_joint = Translation(0.0, -0.110945, 0.0);
  leg.chain.joints[0].axis = -Vec3::UnitX();
  return leg;
}

// ANYmal-like left-front leg: offsets along x and y at every joint, the foot
// not straight below the knee.
inline TestLeg AnymalLikeLeg() {
  TestLeg leg;
  leg.name = "anymal_like_LF";
  leg.chain.joints = {Revolute(Translation(0.2999, 0.104, 0.0), Vec3::UnitX()),
                      Revolute(Translation(0.0599, 0.08381, 0.0), Vec3::UnitY()),
                      Revolute(Translation(0.0, 0.1003, -0.285), Vec3::UnitY())};
  leg.chain.r_last_foot = Vec3(0.08795, -0.01305, -0.33797);
  leg.nominal = Vec({0.0, 0.6, -1.0});
  leg.limits = {Limits(-0.72, 0.49), Limits(-9.42, 9.42), Limits(-9.42, 9.42)};
  leg.sample_lower = Vec({-0.6, -0.5, -2.4});
  leg.sample_upper = Vec({0.45, 1.4, -0.45});
  return leg;
}

// HyQ-like left-hind leg with URDF-style rotated joint frames: every joint
// turns about its local z axis; the KFE axis points along -y of S, and the
// knee bends the other way from the Spot-like leg (knee forward).
inline TestLeg HyqLikeHindLeg() {
  TestLeg leg;
  leg.name = "hyq_like_LH";
  // HAA frame: local z = x of S.
  const Eigen::Isometry3d X_haa = Origin(-0.3735, 0.207, 0.0, 0.0, M_PI / 2, 0.0);
  // HFE frame (in HAA frame): local z = +y of S, local x = -z of S; 0.08 m lateral.
  Eigen::Isometry3d X_hfe = Origin(0.0, 0.08, 0.0, -M_PI / 2, 0.0, 0.0);
  // KFE frame (in HFE frame): 0.35 m along the thigh (local x), flipped about x
  // so that local z = -y of S.
  const Eigen::Isometry3d X_kfe = Origin(0.35, 0.0, 0.0, M_PI, 0.0, 0.0);
  leg.chain.joints = {Revolute(X_haa, Vec3::UnitZ()), Revolute(X_hfe, Vec3::UnitZ()),
                      Revolute(X_kfe, Vec3::UnitZ())};
  leg.chain.r_last_foot = Vec3(0.341, 0.0, 0.0);  // along the shank (local x)
  leg.nominal = Vec({0.0, -0.7, -1.4});
  leg.limits = {Limits(-1.22, 0.44), Limits(-1.22, 1.22), Limits(-2.44, -0.35)};
  leg.sample_lower = Vec({-1.0, -1.1, -2.3});
  leg.sample_upper = Vec({0.4, 0.8, -0.4});
  return leg;
}

// Two-joint planar leg (HFE, KFE about y), hip at (0.3, 0.15, 0).
inline TestLeg PlanarLeg() {
  TestLeg leg;
  leg.name = "planar_2dof";
  leg.chain.joints = {Revolute(Translation(0.3, 0.15, 0.0), Vec3::UnitY()),
                      Revolute(Translation(0.0, 0.0, -0.3), Vec3::UnitY())};
  leg.chain.r_last_foot = Vec3(0.0, 0.0, -0.3);
  leg.nominal = Vec({0.7, -1.4});
  leg.limits = {Limits(-1.5, 1.5), Limits(-2.6, -0.1)};
  leg.sample_lower = Vec({-1.4, -2.5});
  leg.sample_upper = Vec({1.4, -0.2});
  return leg;
}

// Spot-like leg whose knee axis is tilted 0.3 rad about x: HFE and KFE are not
// parallel, so the closed form does not apply (numeric fallback).
inline TestLeg SkewedKneeLeg() {
  TestLeg leg = SpotLikeLeg();
  leg.name = "skewed_knee";
  leg.chain.joints[2].axis = Vec3(0.0, std::cos(0.3), std::sin(0.3));
  leg.sample_lower = Vec({-0.5, 0.2, -2.2});
  leg.sample_upper = Vec({0.5, 1.3, -0.8});
  return leg;
}

inline std::vector<TestLeg> ClosedFormLegs() {
  return {SpotLikeLeg(), SpotLikeRightLeg(), AnymalLikeLeg(), HyqLikeHindLeg(), PlanarLeg()};
}

inline LegVector SampleInBox(const TestLeg& leg, std::mt19937& rng) {
  LegVector q(leg.nominal.size());
  for (int i = 0; i < q.size(); ++i) {
    std::uniform_real_distribution<double> u(leg.sample_lower[i], leg.sample_upper[i]);
    q[i] = u(rng);
  }
  return q;
}

}  // namespace test
}  // namespace vertebra
