// The per-sample IK calls do not allocate after construction. Every heap
// allocation of the test thread is counted while a window is open
// (test/support/allocation_counter.h).
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <vector>

#include <gtest/gtest.h>

#include "support/test_legs.h"
#include "vertebra/ik/differential_ik.h"
#include "vertebra/ik/leg_ik.h"
#include "vertebra/ik/robot_ik.h"
#include "vertebra/ik/plan_to_joints.h"
#include "support/plan_fixture.h"
#include "support/allocation_counter.h"

namespace vertebra {
namespace {

using test::AllocationCounter;

// The counter sees allocations (so the zero below means something).
TEST(NoAllocationTest, CounterSeesAllocations) {
  long n = 0;
  {
    AllocationCounter c;
    std::vector<double>* v = new std::vector<double>(100);
    Eigen::VectorXd x(50);
    x.setZero();
    n = c.count();
    delete v;
  }
  EXPECT_GE(n, 3);
}

TEST(NoAllocationTest, LegIkAndDifferentialIkDoNotAllocate) {
  std::vector<LegIk> iks;
  std::vector<LegDifferentialIk> diks;
  std::vector<test::TestLeg> legs = test::ClosedFormLegs();
  for (const test::TestLeg& leg : legs) {
    iks.push_back(*LegIk::Create(leg.chain, leg.nominal, leg.limits));
    diks.push_back(*LegDifferentialIk::Create(leg.chain));
  }
  std::mt19937 rng(31);
  std::vector<LegVector> samples;
  for (const test::TestLeg& leg : legs) {
    for (int k = 0; k < 50; ++k) samples.push_back(test::SampleInBox(leg, rng));
  }
  SegmentMotion seg;
  seg.X_IS.linear() = Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  seg.V_IS_S << 0.3, -0.2, 0.5, 0.4, 0.1, -0.2;
  seg.A_IS_S << 1.0, 0.5, -0.3, 0.2, -1.0, 0.4;

  LegVector q, qd, qdd;
  double sink = 0.0;
  long count = 0;
  {
    AllocationCounter c;
    for (size_t l = 0; l < legs.size(); ++l) {
      for (int k = 0; k < 50; ++k) {
        const LegVector& qs = samples[l * 50 + k];
        const Vec3 p = iks[l].kinematics().CalcFootPosition(qs);
        // Reachable, unreachable (far) and limit-clamped (near the hip) targets.
        for (const Vec3& target : {p, Vec3(p + Vec3(0.0, 0.0, -1.0)), Vec3(0.5 * p)}) {
          const LegIkResult r = iks[l].Solve(target, &q);
          sink += r.distance;
        }
        iks[l].Solve(p, &q);
        const DifferentialIkReport rep = diks[l].Calc(q, Vec3(0.1, 0.2, -0.3), Vec3(1, 0, 2), &qd, &qdd);
        const DifferentialIkReport rep2 = diks[l].CalcFromWorld(q, seg, seg.X_IS * p, Vec3(0.1, 0, 0),
                                                                 Vec3(0, 0, 1), &qd, &qdd);
        sink += rep.dls.manipulability + rep2.velocity_error + qdd.sum();
      }
    }
    count = c.count();
  }
  EXPECT_EQ(count, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(NoAllocationTest, RobotIkDoesNotAllocate) {
  std::array<RobotIkLeg, kNumFeet> legs;
  for (int f = 0; f < kNumFeet; ++f) {
    const test::TestLeg leg = test::SpotLikeLeg();
    legs[f].chain = leg.chain;
    legs[f].nominal = leg.nominal;
    legs[f].limits = leg.limits;
    legs[f].joint_indices = {3 * f, 3 * f + 1, 3 * f + 2};
    legs[f].segment = f / 2;
  }
  auto ik = RobotIk::Create(legs, 12);
  ASSERT_TRUE(ik.ok()) << ik.status().message();
  std::vector<Eigen::Isometry3d> X_BS(2, Eigen::Isometry3d::Identity());
  std::array<Vec3, kNumFeet> feet;
  for (int f = 0; f < kNumFeet; ++f) feet[f] = Vec3(0.3, 0.15, 0.0);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(12);
  std::array<LegIkResult, kNumFeet> results;
  long count = 0;
  {
    AllocationCounter c;
    for (int k = 0; k < 100; ++k) {
      const Status s = ik->CalcLegJointPositions(Vec3(0.01 * k, 0, 0.5), Vec3(0.0, 0.01 * k, 0.1),
                                                 X_BS, feet, &q, &results);
      EXPECT_TRUE(s.ok());
    }
    count = c.count();
  }
  EXPECT_EQ(count, 0);
}

// Plan -> joints per sample: converter, segment motions, torques and the CD /
// TRBD base accelerations, along a real plan (sample and workspace reused).
TEST(NoAllocationTest, PlanToJointsPerSample) {
  const PlanJobResult* job = testing_support::BoundPlan();
  ASSERT_NE(job, nullptr);
  const Trajectory& tr = job->problem->trajectory();
  auto conv = JointTrajectoryConverter::Create(testing_support::SpotArticulated());
  ASSERT_TRUE(conv.ok());
  TrajectorySample s;
  JointSample js = conv->MakeSample();
  tr.Sample(0.0, &s);  // sizes s.q once
  double sink = 0.0;
  long n = 0;
  auto pass = [&] {
    for (double t = 0.0; t < tr.duration(); t += 0.01) {
      tr.Sample(t, &s);
      if (!conv->Calc(s, &js).ok()) sink += 1e9;
      sink += conv->CdBaseAcceleration(s, js)[0] + conv->TrbdBaseAcceleration(s)[0] +
              JointTrajectoryConverter::PlanBaseAcceleration(s)[0];
    }
  };
  pass();  // warm-up: one-time static initialisation is not per-sample work
  {
    AllocationCounter c;
    pass();
    n = c.count();
  }
  EXPECT_EQ(n, 0) << sink;
}

}  // namespace
}  // namespace vertebra
