// The full-body inverse dynamics used by vertebra-ik (CalcInverseDynamics on
// model.full_tree()) against Orocos KDL, which reads the URDF on its own
// (kdl_parser) and runs its own recursive Newton-Euler in segment frames:
//  - whole tree, floating base: KDL's TreeIdSolver_RNE on a tree made of six
//    virtual joints (x, y, z translations, then z, y, x rotations, all at 0)
//    carrying the URDF tree; the virtual joints' rates and accelerations give
//    the base twist and acceleration, a random gravity direction stands for
//    the base orientation. Every torso and leg joint is compared.
//  - per leg, base fixed: KDL's ChainIdSolver_RNE on the chain base -> foot
//    (leg joints compared; the chain's torso joints carry only the chain's
//    bodies in KDL, so they are not).
// Random states: joints uniform inside their limits, rates and accelerations,
// foot forces (external forces at the feet) and base motion.
//
// KDL conventions used: a segment's joint torque is S^T (I a + v x* I v -
// f_ext) with f_ext the external wrench on the segment, in the segment frame
// about its origin; the root's acceleration is -grav; kdl_parser drops the
// root link's inertia (it cannot move any joint torque here).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "support/plan_fixture.h"
#include "vertebra/model/base_wrench.h"
#include "vertebra/model/inverse_dynamics.h"
#include "vertebra/model/tree_kinematics.h"

#ifdef VERTEBRA_HAVE_KDL
#include <kdl/chain.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <yaml-cpp/yaml.h>
#endif

namespace vertebra {
namespace {

using testing_support::LoadTestRobot;

// A shipped robot (config/robots) or, for "spot_prismatic", the test robot
// with a prismatic torso joint (test/data/robots).
RobotModelPtr Robot(const std::string& id) {
  const std::string dir = id == "spot_prismatic" ? std::string(VERTEBRA_TEST_DATA_DIR) + "/robots/"
                                                 : std::string(VERTEBRA_CONFIG_DIR_FOR_TESTS) + "/robots/";
  return LoadTestRobot(dir + id + ".yaml");
}

struct State {
  Eigen::VectorXd q, qd, qdd;
  Vec6 V_virtual, A_virtual;       // virtual-joint rates and accelerations (x y z; rz ry rx)
  Vec3 g;                          // gravity [m/s^2] in the base frame
  std::array<Vec3, kNumFeet> f;    // [N] foot forces in the base frame
};

State RandomState(const RobotModel& model, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0), s(-1.0, 1.0);
  State x;
  const int n = model.num_joints();
  x.q.resize(n), x.qd.resize(n), x.qdd.resize(n);
  for (int j = 0; j < n; ++j) {
    double lo = model.joint(j).limits.lower, hi = model.joint(j).limits.upper;
    if (!std::isfinite(lo)) lo = -M_PI;
    if (!std::isfinite(hi)) hi = M_PI;
    x.q[j] = lo + (hi - lo) * u(*rng);
    x.qd[j] = 8.0 * s(*rng);
    x.qdd[j] = 80.0 * s(*rng);
  }
  for (int k = 0; k < 6; ++k) x.V_virtual[k] = 2.0 * s(*rng), x.A_virtual[k] = 20.0 * s(*rng);
  x.g = Vec3(s(*rng), s(*rng), s(*rng)).normalized() * 9.81;
  for (int f = 0; f < kNumFeet; ++f) x.f[f] = Vec3(200.0 * s(*rng), 200.0 * s(*rng), 600.0 * u(*rng));
  return x;
}

// Base twist and acceleration (B = the virtual chain's last frame, at the
// world origin with identity orientation at this instant) from the virtual
// joints' rates and accelerations, by the spatial recursion
// V_i = V_{i-1} + S_i qd_i, A_i = A_{i-1} + S_i qdd_i + V_i x S_i qd_i.
void VirtualBaseMotion(const State& x, Vec6* V, Vec6* A) {
  const Vec6 axes[6] = {(Vec6() << 0, 0, 0, 1, 0, 0).finished(), (Vec6() << 0, 0, 0, 0, 1, 0).finished(),
                        (Vec6() << 0, 0, 0, 0, 0, 1).finished(), (Vec6() << 0, 0, 1, 0, 0, 0).finished(),
                        (Vec6() << 0, 1, 0, 0, 0, 0).finished(), (Vec6() << 1, 0, 0, 0, 0, 0).finished()};
  V->setZero();
  A->setZero();
  for (int i = 0; i < 6; ++i) {
    const Vec6 Sqd = axes[i] * x.V_virtual[i];
    *V += Sqd;
    *A += axes[i] * x.A_virtual[i] + CrossMotionTimes(*V, Sqd);
  }
}

// Vertebra's torques for a state: all joints of the full tree.
Eigen::VectorXd OurTorques(const RobotModel& model, const State& x, bool fixed_base, Vec6* residual = nullptr) {
  const RigidBodyTree& tree = model.full_tree();
  InverseDynamicsData data(tree);
  CalcTreePositions(tree, x.q, &data.tree);
  Vec6 V = Vec6::Zero(), A = Vec6::Zero();
  if (!fixed_base) VirtualBaseMotion(x, &V, &A);
  A.tail<3>() -= x.g;
  std::array<PointForce, kNumFeet> forces;
  for (int f = 0; f < kNumFeet; ++f) {
    const int b = model.foot_body(f);
    forces[f].body = b;
    forces[f].r_BP_B = data.tree.r_BS[b] + data.tree.R_BS[b] * model.foot_in_body(f);
    forces[f].f_B = x.f[f];
  }
  Eigen::VectorXd tau(model.num_joints());
  const Vec6 F0 = CalcInverseDynamics(tree, &data, V, A, x.qd, x.qdd, forces.data(), kNumFeet, tau);
  if (residual != nullptr) *residual = F0;
  return tau;
}

TEST(InverseDynamicsTest, BaseResidualIsTheBaseWrenchLessTheContactWrench) {
  // F_0 + sum (r x f; f) equals CalcBaseWrench's G (base_wrench.h) for the same motion.
  for (const char* id : {"spot_articulated", "anymal_c"}) {
    const RobotModelPtr model = Robot(id);
    ASSERT_TRUE(model);
    std::mt19937 rng(7);
    for (int k = 0; k < 10; ++k) {
      const State x = RandomState(*model, &rng);
      Vec6 F0;
      OurTorques(*model, x, false, &F0);
      const RigidBodyTree& tree = model->full_tree();
      TreeData td(tree);
      CalcTreePositions(tree, x.q, &td);
      Vec6 V, A;
      VirtualBaseMotion(x, &V, &A);
      A.tail<3>() -= x.g;
      const Vec6 G = CalcBaseWrench(tree, &td, V, A, x.qd, x.qdd, nullptr);
      Vec6 ext = Vec6::Zero();
      for (int f = 0; f < kNumFeet; ++f) {
        const int b = model->foot_body(f);
        const Vec3 r = td.r_BS[b] + td.R_BS[b] * model->foot_in_body(f);
        ext.head<3>() += r.cross(x.f[f]);
        ext.tail<3>() += x.f[f];
      }
      EXPECT_LT((F0 + ext - G).norm(), 1e-9 * std::max(1.0, G.norm())) << id << " sample " << k;
    }
  }
}

TEST(InverseDynamicsTest, StandingStillNeedsOnlyGravityAndContactTorques) {
  // Zero motion, no forces: tau_j = S_j . (gravity wrench of the subtree below j),
  // i.e. the torque that holds the subtree's weight; flipping gravity flips tau.
  const RobotModelPtr model = Robot("spot_articulated");
  ASSERT_TRUE(model);
  std::mt19937 rng(3);
  State x = RandomState(*model, &rng);
  x.qd.setZero(), x.qdd.setZero(), x.V_virtual.setZero(), x.A_virtual.setZero();
  for (Vec3& f : x.f) f.setZero();
  const Eigen::VectorXd up = OurTorques(*model, x, false);
  x.g = -x.g;
  const Eigen::VectorXd down = OurTorques(*model, x, false);
  EXPECT_LT((up + down).norm(), 1e-9);
  EXPECT_GT(up.norm(), 1.0);
}

#ifdef VERTEBRA_HAVE_KDL

KDL::Vector Kdl(const Vec3& v) { return KDL::Vector(v.x(), v.y(), v.z()); }

// Foot links and offsets read from the role file with yaml-cpp.
struct Feet {
  std::array<std::string, kNumFeet> link;
  std::array<Vec3, kNumFeet> offset;
};
Feet ReadFeet(const std::string& role_path) {
  const YAML::Node root = YAML::LoadFile(role_path);
  Feet out;
  for (int f = 0; f < kNumFeet; ++f) {
    const YAML::Node n = root["legs"][FootName(f)]["foot"];
    out.link[f] = n["link"].as<std::string>();
    out.offset[f].setZero();
    if (n["offset"])
      for (int i = 0; i < 3; ++i) out.offset[f][i] = n["offset"][i].as<double>();
  }
  return out;
}

// KDL's joint index of every named joint of the tree.
std::map<std::string, int> JointIndices(const KDL::Tree& tree) {
  std::map<std::string, int> out;
  for (const auto& [name, el] : tree.getSegments()) {
    const KDL::Joint& j = GetTreeElementSegment(el).getJoint();
    if (j.getType() != KDL::Joint::None) out[j.getName()] = static_cast<int>(GetTreeElementQNr(el));
  }
  return out;
}

class KdlInverseDynamics : public ::testing::TestWithParam<std::string> {};

TEST_P(KdlInverseDynamics, WholeTreeFloatingBaseMatchesKdlTreeRne) {
  const RobotModelPtr model = Robot(GetParam());
  ASSERT_TRUE(model);
  KDL::Tree urdf;
  ASSERT_TRUE(kdl_parser::treeFromFile(model->urdf_path(), urdf)) << model->urdf_path();
  ASSERT_EQ(GetTreeElementSegment(urdf.getRootSegment()->second).getName(), model->base_link())
      << "the floating-base construction needs the base link as URDF root";
  KDL::Tree tree("world");
  const char* names[6] = {"v_tx", "v_ty", "v_tz", "v_rz", "v_ry", "v_rx"};
  const KDL::Joint::JointType types[6] = {KDL::Joint::TransX, KDL::Joint::TransY, KDL::Joint::TransZ,
                                          KDL::Joint::RotZ,   KDL::Joint::RotY,   KDL::Joint::RotX};
  std::string hook = "world";
  for (int i = 0; i < 6; ++i) {
    ASSERT_TRUE(tree.addSegment(KDL::Segment(names[i], KDL::Joint(names[i], types[i])), hook));
    hook = names[i];
  }
  ASSERT_TRUE(tree.addTree(urdf, hook));
  const std::map<std::string, int> idx = JointIndices(tree);
  ASSERT_EQ(static_cast<int>(idx.size()), 6 + model->num_joints());
  const Feet feet = ReadFeet(model->role_path());

  std::mt19937 rng(20261218);
  double worst = 0.0, scale = 0.0;
  for (int k = 0; k < 25; ++k) {
    const State x = RandomState(*model, &rng);
    KDL::JntArray q(tree.getNrOfJoints()), qd(tree.getNrOfJoints()), qdd(tree.getNrOfJoints()),
        tau(tree.getNrOfJoints());
    for (int i = 0; i < 6; ++i) {
      q(idx.at(names[i])) = 0.0;
      qd(idx.at(names[i])) = x.V_virtual[i];
      qdd(idx.at(names[i])) = x.A_virtual[i];
    }
    for (int j = 0; j < model->num_joints(); ++j) {
      const int i = idx.at(model->joint(j).name);
      q(i) = x.q[j], qd(i) = x.qd[j], qdd(i) = x.qdd[j];
    }
    KDL::TreeFkSolverPos_recursive fk(tree);
    KDL::WrenchMap f_ext;
    for (int f = 0; f < kNumFeet; ++f) {
      KDL::Frame X;
      ASSERT_GE(fk.JntToCart(q, X, feet.link[f]), 0) << feet.link[f];
      const KDL::Vector force = X.M.Inverse(Kdl(x.f[f]));
      const KDL::Vector point = Kdl(feet.offset[f]);
      KDL::Wrench& w = f_ext[feet.link[f]];
      w.force += force;
      w.torque += point * force;
    }
    KDL::TreeIdSolver_RNE solver(tree, Kdl(x.g));
    ASSERT_GE(solver.CartToJnt(q, qd, qdd, f_ext, tau), 0);
    const Eigen::VectorXd ours = OurTorques(*model, x, false);
    // The comparison can fail: without the foot forces, or with the base at
    // rest, our torques are far from KDL's.
    {
      State no_forces = x, base_still = x;
      for (Vec3& f : no_forces.f) f.setZero();
      base_still.V_virtual.setZero(), base_still.A_virtual.setZero();
      double d_forces = 0.0, d_base = 0.0;
      const Eigen::VectorXd a = OurTorques(*model, no_forces, false), b = OurTorques(*model, base_still, false);
      for (int j = 0; j < model->num_joints(); ++j) {
        const double kdl = tau(idx.at(model->joint(j).name));
        d_forces = std::max(d_forces, std::abs(kdl - a[j]));
        d_base = std::max(d_base, std::abs(kdl - b[j]));
      }
      EXPECT_GT(d_forces, 1e-3) << GetParam() << " sample " << k;
      EXPECT_GT(d_base, 1e-3) << GetParam() << " sample " << k;
    }
    for (int j = 0; j < model->num_joints(); ++j) {
      const double kdl = tau(idx.at(model->joint(j).name));
      const double e = std::abs(kdl - ours[j]);
      worst = std::max(worst, e);
      scale = std::max(scale, std::abs(kdl));
      EXPECT_LT(e, 1e-9) << GetParam() << " sample " << k << " joint " << model->joint(j).name << ": kdl " << kdl
                         << ", ours " << ours[j];
    }
  }
  EXPECT_GT(scale, 10.0);  // the comparison is not between zeros
  RecordProperty("worst_torque_error_Nm", std::to_string(worst));
  std::printf("[ kdl-id ] %-18s tree, floating base: worst |dtau| = %.3g N m (largest |tau| %.0f N m)\n",
              GetParam().c_str(), worst, scale);
}

TEST_P(KdlInverseDynamics, LegJointsWithFixedBaseMatchKdlChainRne) {
  const RobotModelPtr model = Robot(GetParam());
  ASSERT_TRUE(model);
  KDL::Tree tree;
  ASSERT_TRUE(kdl_parser::treeFromFile(model->urdf_path(), tree));
  const Feet feet = ReadFeet(model->role_path());
  std::mt19937 rng(42);
  double worst = 0.0, scale = 0.0;
  for (int foot = 0; foot < kNumFeet; ++foot) {
    KDL::Chain chain;
    ASSERT_TRUE(tree.getChain(model->base_link(), feet.link[foot], chain));
    std::vector<int> joint_of;  // chain joint -> our joint index
    for (unsigned i = 0; i < chain.getNrOfSegments(); ++i) {
      const KDL::Joint& jt = chain.getSegment(i).getJoint();
      if (jt.getType() != KDL::Joint::None) joint_of.push_back(model->FindJoint(jt.getName()));
    }
    ASSERT_EQ(joint_of.size(), chain.getNrOfJoints());
    for (int k = 0; k < 10; ++k) {
      State x = RandomState(*model, &rng);
      // Only this leg's foot pushes (the other legs are other branches).
      for (int f = 0; f < kNumFeet; ++f)
        if (f != foot) x.f[f].setZero();
      const unsigned nj = chain.getNrOfJoints();
      KDL::JntArray q(nj), qd(nj), qdd(nj), tau(nj);
      for (unsigned i = 0; i < nj; ++i) q(i) = x.q[joint_of[i]], qd(i) = x.qd[joint_of[i]], qdd(i) = x.qdd[joint_of[i]];
      // The foot force on the chain's last segment (the foot link), in its frame.
      KDL::Frame X = KDL::Frame::Identity();
      for (unsigned i = 0, qi = 0; i < chain.getNrOfSegments(); ++i) {
        const KDL::Segment& seg = chain.getSegment(i);
        X = X * seg.pose(seg.getJoint().getType() != KDL::Joint::None ? q(qi++) : 0.0);
      }
      KDL::Wrenches f_ext(chain.getNrOfSegments(), KDL::Wrench::Zero());
      const KDL::Vector force = X.M.Inverse(Kdl(x.f[foot]));
      f_ext.back() = KDL::Wrench(force, Kdl(feet.offset[foot]) * force);
      KDL::ChainIdSolver_RNE solver(chain, Kdl(x.g));
      ASSERT_GE(solver.CartToJnt(q, qd, qdd, f_ext, tau), 0);
      const Eigen::VectorXd ours = OurTorques(*model, x, /*fixed_base=*/true);
      for (unsigned i = 0; i < nj; ++i) {
        const int j = joint_of[i];
        if (j < model->num_torso_joints()) continue;
        const double e = std::abs(tau(i) - ours[j]);
        worst = std::max(worst, e);
        scale = std::max(scale, std::abs(tau(i)));
        EXPECT_LT(e, 1e-9) << GetParam() << " " << FootName(foot) << " sample " << k << " joint "
                           << model->joint(j).name << ": kdl " << tau(i) << ", ours " << ours[j];
      }
    }
  }
  EXPECT_GT(scale, 10.0);
  RecordProperty("worst_torque_error_Nm", std::to_string(worst));
  std::printf("[ kdl-id ] %-18s legs, fixed base: worst |dtau| = %.3g N m (largest |tau| %.0f N m)\n",
              GetParam().c_str(), worst, scale);
}

INSTANTIATE_TEST_SUITE_P(Robots, KdlInverseDynamics,
                         ::testing::Values("spot_articulated", "anymal_c", "spot_prismatic", "mini_cheetah", "solo12"),
                         [](const auto& param_info) { return param_info.param; });

#else
TEST(KdlInverseDynamics, KdlNotAvailable) {
  GTEST_SKIP() << "built without KDL (orocos-kdl and kdl_parser not found): the inverse-dynamics cross-check did not run";
}
#endif  // VERTEBRA_HAVE_KDL

}  // namespace
}  // namespace vertebra
