// Checks that a plan starts at the state it was asked to start from (issue 14: every
// pinned quantity to 1e-9), recomputed from the plan's own splines at t = 0.
#pragma once

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "vertebra/model/robot_model.h"
#include "vertebra/problem/initial_state.h"
#include "vertebra/problem/trajectory.h"

namespace vertebra {
namespace testing_support {

// Base pose and rates, torso joints and rates (resolved against `model`), each foot's
// position and contact, and a swing foot's velocity when the state gives one.
inline void ExpectPlanStartsAt(const Trajectory& tr, const InitialState& s, const RobotModel& model) {
  TrajectorySample x;
  tr.Sample(0.0, &x);
  EXPECT_LE((x.r - s.position).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LE((x.r_d - s.velocity).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LE((x.theta - s.euler).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LE((x.theta_d - s.euler_rates).cwiseAbs().maxCoeff(), 1e-9);
  Eigen::VectorXd q, qd;
  ASSERT_TRUE(ResolveTorso(s, model, &q, &qd).ok());
  ASSERT_EQ(x.q.size(), q.size());
  for (int j = 0; j < x.q.size(); ++j) {
    EXPECT_NEAR(x.q[j], q[j], 1e-9);
    EXPECT_NEAR(x.q_d[j], qd[j], 1e-9);
  }
  for (int i = 0; i < kNumFeet; ++i) {
    EXPECT_LE((x.p[i] - s.feet[i].position).cwiseAbs().maxCoeff(), 1e-9) << FootName(i);
    EXPECT_EQ(x.contact[i], s.feet[i].in_contact) << FootName(i);
    if (s.feet[i].has_velocity) {
      EXPECT_LE((x.p_d[i] - s.feet[i].velocity).cwiseAbs().maxCoeff(), 1e-9) << FootName(i);
    }
  }
}

}  // namespace testing_support
}  // namespace vertebra
