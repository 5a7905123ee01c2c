// The swing-leg torque of problem/leg_swing_torque_constraint.h on real robots:
// (1) it equals the leg rows of vertebra-ik's full-body inverse dynamics
//     (JointTrajectoryConverter: its own leg IK, rates and accelerations, RNEA
//     over the full tree) for a swing foot, on random base, torso and foot motion;
// (2) its forward-mode derivatives (ceres::Jet) match central differences in
//     every input, with legs near their joint limits and near the straight leg.
// The chain onto the spline parameters is checked with every other family in
// problem/constraint_jacobian_test.cpp.
#include <gtest/gtest.h>

#include <random>

#include "vertebra/common/euler.h"
#include "vertebra/ik/plan_to_joints.h"
#include "vertebra/model/tree_kinematics.h"
#include "vertebra/problem/leg_swing_torque_constraint.h"
#include "support/plan_fixture.h"

namespace vertebra {
namespace {

using Jet = LegSwingDynamics::Jet;

struct SwingCase {
  TrajectorySample s;
  SwingTorqueInput<double> in;
};

// A random state: base attitude and motion, torso joints, and every foot placed
// by forward kinematics at joint positions q0 (foot `foot` moving, the others at
// rest); kind 0: q0 around nominal, 1: near the straight leg, 2: HAA or HFE
// 1 mrad inside a URDF limit.
SwingCase RandomState(const RobotModel& m, const LegJointModel& leg, const JointLimitConfig& cfg, int kind,
                  std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int nt = m.num_torso_joints();
  SwingCase x;
  TrajectorySample& s = x.s;
  s.theta = Vec3(0.3 * u(rng), 0.3 * u(rng), u(rng));
  s.theta_d = Vec3(u(rng), u(rng), u(rng));
  s.theta_dd = 10.0 * Vec3(u(rng), u(rng), u(rng));
  s.r = Vec3(u(rng), u(rng), 0.5);
  s.r_d = Vec3(2.0 * u(rng), u(rng), u(rng));
  s.r_dd = 10.0 * Vec3(u(rng), u(rng), u(rng));
  s.q = m.nominal_torso_positions();
  s.q_d = Eigen::VectorXd::Zero(nt);
  s.q_dd = Eigen::VectorXd::Zero(nt);
  for (int j = 0; j < nt; ++j) {
    s.q[j] += 0.1 * u(rng);
    s.q_d[j] = u(rng);
    s.q_dd[j] = 20.0 * u(rng);
  }
  TreeData seg(m.trbd_tree());
  CalcTreePositions(m.trbd_tree(), s.q, &seg);
  const Mat3 R = RotationFromEulerZyx(s.theta);
  for (int f = 0; f < kNumFeet; ++f) {
    const LegInfo& info = m.leg(f);
    Vec3 r_SF = info.r_SF_nominal;
    if (f == leg.foot) {
      LegVector q0(3);
      for (int i = 0; i < 3; ++i) q0[i] = leg.nominal[i] + 0.3 * u(rng);
      const LegClosedFormIk::PlanarGeometry& pg = leg.ik.planar();
      if (kind == 1) {
        const double beta = pg.branch * (cfg.min_knee_bend + 0.02 * (1.0 + u(rng)));
        q0[2] = pg.kfe_sign * (beta - pg.alpha0);
      } else if (kind == 2) {
        const int j = u(rng) > 0 ? 0 : 1;
        q0[j] = u(rng) > 0 ? leg.upper[j] - 1e-3 : leg.lower[j] + 1e-3;
        if (!std::isfinite(q0[j])) q0[j] = leg.nominal[j];
      }
      r_SF = leg.kin.CalcFootPosition(q0);
    }
    s.p[f] = s.r + R * (seg.R_BS[info.segment] * r_SF + seg.r_BS[info.segment]);
    s.p_d[f] = f == leg.foot ? Vec3(2.0 * u(rng), u(rng), u(rng)) : s.r_d;
    s.p_dd[f] = f == leg.foot ? Vec3(50.0 * u(rng), 20.0 * u(rng), 100.0 * u(rng)) : s.r_dd;
    s.f[f].setZero();
    s.contact[f] = f != leg.foot;
  }
  // The stance feet above move with the base only approximately; they carry no
  // force and the swing leg's torque does not depend on them.
  SwingTorqueInput<double>& in = x.in;
  in.theta = s.theta, in.theta_d = s.theta_d, in.theta_dd = s.theta_dd;
  in.d = s.p[leg.foot] - s.r;
  in.r_d = s.r_d, in.r_dd = s.r_dd;
  in.p_d = s.p_d[leg.foot], in.p_dd = s.p_dd[leg.foot];
  return x;
}

void FillPath(const LegSwingDynamics& dyn, const TrajectorySample& s, SwingTorqueInput<double>* in) {
  const std::vector<int>& path = dyn.path_joints();
  for (std::size_t k = 0; k < path.size(); ++k) {
    in->q[k] = s.q[path[k]];
    in->q_d[k] = s.q_d[path[k]];
    in->q_dd[k] = s.q_dd[path[k]];
  }
}

double* InputEntry(SwingTorqueInput<double>* in, int i) {
  Vec3* v[8] = {&in->theta, &in->theta_d, &in->theta_dd, &in->d, &in->r_d, &in->r_dd, &in->p_d, &in->p_dd};
  if (i < 24) return &(*v[i / 3])[i % 3];
  const int k = (i - 24) / 3;
  return (i - 24) % 3 == 0 ? &in->q[k] : (i - 24) % 3 == 1 ? &in->q_d[k] : &in->q_dd[k];
}

class LegSwingTorqueTest : public ::testing::TestWithParam<const char*> {};

TEST_P(LegSwingTorqueTest, EqualsFullBodyInverseDynamicsAndJetMatchesCentralDifferences) {
  RobotModelPtr model = testing_support::LoadTestRobot(std::string(VERTEBRA_CONFIG_DIR_FOR_TESTS) + "/robots/" +
                                                       GetParam() + ".yaml");
  ASSERT_TRUE(model);
  auto conv = JointTrajectoryConverter::Create(model);
  ASSERT_TRUE(conv.ok()) << conv.status().message();
  JointSample js = conv->MakeSample();
  JointLimitConfig cfg;
  std::mt19937 rng(11);
  for (int foot = 0; foot < kNumFeet; ++foot) {
    auto leg_model = LegJointModel::Make(*model, foot, cfg);
    ASSERT_TRUE(leg_model);
    auto leg = std::make_shared<const LegJointModel>(*leg_model);
    std::optional<LegSwingDynamics> dyn = LegSwingDynamics::Make(*model, leg);
    ASSERT_TRUE(dyn) << "foot " << foot;
    int compared = 0, differentiated = 0;
    for (int trial = 0; trial < 30; ++trial) {
      const int kind = trial % 3;
      SwingCase x = RandomState(*model, *leg, cfg, kind, rng);
      FillPath(*dyn, x.s, &x.in);
      LegJointModel::State state;
      const Vec3 tau = dyn->CalcFromSample(x.s, &state);
      if (!state.exact) continue;
      // (1) The full-body inverse dynamics of vertebra-ik.
      ASSERT_TRUE(conv->Calc(x.s, &js).ok());
      // Where vertebra-ik moves the leg the same way: its IK on the same branch
      // (near a limit it may pick another) and its rates undamped (near the
      // straight leg it damps them).
      const bool same_branch = (Vec3(js.q[leg->joint[0]], js.q[leg->joint[1]], js.q[leg->joint[2]]) -
                                Vec3(state.q.head<3>())).norm() < 1e-9;
      const bool undamped = js.rates[foot].dls.sigma_min >= conv->ik().leg_rates(foot).options().epsilon;
      if (js.ik[foot].reached() && same_branch && undamped) {
        ++compared;
        for (int i = 0; i < 3; ++i) {
          const double full = js.tau[leg->joint[i]];
          EXPECT_NEAR(tau[i], full, 1e-9 * std::max(1.0, std::abs(full)))
              << GetParam() << " foot " << foot << " joint " << i << " kind " << kind;
        }
      }
      // (2) Jet derivatives against central differences in every input.
      SwingTorqueInput<Jet> inj;
      const int nin = 24 + 3 * static_cast<int>(dyn->path_joints().size());
      for (int i = 0; i < nin; ++i) {
        SwingTorqueInput<double> tmp = x.in;
        const double value = *InputEntry(&tmp, i);
        Jet* e = i < 24 ? &(*std::array<Eigen::Matrix<Jet, 3, 1>*, 8>{&inj.theta, &inj.theta_d, &inj.theta_dd,
                                                                     &inj.d, &inj.r_d, &inj.r_dd, &inj.p_d,
                                                                     &inj.p_dd}[i / 3])[i % 3]
                        : ((i - 24) % 3 == 0 ? &inj.q[(i - 24) / 3]
                                             : (i - 24) % 3 == 1 ? &inj.q_d[(i - 24) / 3] : &inj.q_dd[(i - 24) / 3]);
        *e = Jet(value, i);
      }
      Eigen::Matrix<Jet, 3, 1> tj;
      dyn->Calc(inj, &state, &tj);
      Eigen::Matrix<double, 3, Eigen::Dynamic> fd(3, nin), an(3, nin);
      for (int i = 0; i < nin; ++i) {
        SwingTorqueInput<double> p = x.in, m = x.in;
        const double h = 1e-6 * std::max(1.0, std::abs(*InputEntry(&p, i)));
        *InputEntry(&p, i) += h;
        *InputEntry(&m, i) -= h;
        Vec3 tp, tm;
        LegJointModel::State sp, sm;
        dyn->Calc(p, &sp, &tp);
        dyn->Calc(m, &sm, &tm);
        fd.col(i) = (tp - tm) / (2 * h);
        for (int r = 0; r < 3; ++r) an(r, i) = tj[r].v[i];
      }
      for (int r = 0; r < 3; ++r) EXPECT_NEAR(tj[r].a, tau[r], 1e-9 * std::max(1.0, std::abs(tau[r])));
      EXPECT_LT((fd - an).norm(), 1e-6 * std::max(1.0, fd.norm()))
          << GetParam() << " foot " << foot << " kind " << kind << "\nfd\n" << fd << "\njet\n" << an;
      ++differentiated;
    }
    EXPECT_GT(compared, 10) << GetParam() << " foot " << foot;
    EXPECT_GT(differentiated, 15) << GetParam() << " foot " << foot;
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, LegSwingTorqueTest,
                         ::testing::Values("spot_articulated", "anymal_c", "../../test/data/robots/spot_prismatic"),
                         [](const auto& param_info) {
                           const std::string s = param_info.param;
                           return s.substr(s.find_last_of('/') + 1);
                         });

}  // namespace
}  // namespace vertebra
