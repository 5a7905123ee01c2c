// An independent reading of every shipped URDF: foot positions and leg
// Jacobians relative to the base link from Orocos KDL (kdl_parser) against
// Vertebra's own loader and kinematics.
//
// KDL conventions used here:
//  - KDL::Tree::getChain(base_link, foot_link) gives the chain from the base
//    link frame to the foot link frame. When the base link is not the URDF
//    root (sparc_spined_dog: root hind_body, base hind_spine), the chain first
//    goes *up* the URDF tree; KDL builds those segments reversed: pose
//    pose(0)^-1 and the joint axis re-expressed in the child frame and
//    negated (orocos_kdl 1.5.1, Tree::getChain), so the reversed segment at q
//    is X_child_parent(q) and a reversed KDL joint keeps the URDF meaning of
//    q, like Vertebra's sign = -1 tree joints. (Without the negation it would
//    read -q.) KdlReversedChainKeepsJointSign pins this down against a
//    construction with no reversal: composing the two forward chains from the
//    URDF root, (root -> base)^-1 (root -> foot).
//  - ChainJntToJacSolver: 6 rows (linear; angular), reference point the chain
//    tip (foot link origin), expressed in the chain base frame.
//  - kdl_parser drops the root link's inertia (it warns); irrelevant for
//    kinematics.
#include <gtest/gtest.h>

#ifdef VERTEBRA_HAVE_KDL

#include <array>
#include <cmath>
#include <random>
#include <set>
#include <string>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <yaml-cpp/yaml.h>

#include "robots.h"
#include "vertebra/model/kinematics.h"

namespace vertebra {
namespace {

Eigen::Isometry3d ToEigen(const KDL::Frame& f) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = f.M(r, c);
    X.translation()(r) = f.p(r);
  }
  return X;
}

// Is the chain segment traversed against its URDF direction? KDL names each
// chain segment after the link it ends in; a forward segment ends in the URDF
// child link of its joint, a reversed one in the URDF parent.
struct ChainJoint {
  std::string name;
  int q = -1;           // index in Vertebra's joint vector
  bool reversed = false;
};

// Movable joints of a KDL chain in order, with the URDF direction of each.
std::vector<ChainJoint> ChainJoints(const KDL::Chain& chain, const KDL::Tree& tree,
                                    const RobotModel& model) {
  std::vector<ChainJoint> out;
  for (unsigned i = 0; i < chain.getNrOfSegments(); ++i) {
    const KDL::Segment& seg = chain.getSegment(i);
    if (seg.getJoint().getType() == KDL::Joint::None) continue;
    ChainJoint cj;
    cj.name = seg.getJoint().getName();
    cj.q = model.FindJoint(cj.name);
    // In the tree, the segment named like this chain segment carries the same
    // joint only when the chain segment is forward.
    const auto it = tree.getSegments().find(seg.getName());
    cj.reversed = it == tree.getSegments().end() ||
                  GetTreeElementSegment(it->second).getJoint().getName() != cj.name;
    out.push_back(cj);
  }
  return out;
}

struct Sample {
  std::string label;
  Eigen::VectorXd q;
};

// Nominal posture plus 20 uniform samples within the joint limits (continuous
// joints: [-pi, pi]).
std::vector<Sample> Samples(const RobotModel& model, unsigned seed) {
  std::vector<Sample> out{{"nominal", model.nominal_joint_positions()}};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 20; ++k) {
    Eigen::VectorXd q(model.num_joints());
    for (int j = 0; j < model.num_joints(); ++j) {
      double lo = model.joint(j).limits.lower, hi = model.joint(j).limits.upper;
      if (!std::isfinite(lo)) lo = -M_PI;
      if (!std::isfinite(hi)) hi = M_PI;
      q[j] = lo + (hi - lo) * u(rng);
    }
    out.push_back({"random " + std::to_string(k), q});
  }
  return out;
}

// The role file read directly with yaml-cpp (not through Vertebra's parser):
// base link, and per foot the foot link and offset (default zero).
struct RoleFacts {
  std::string base_link;
  std::array<std::string, kNumFeet> foot_link;
  std::array<Vec3, kNumFeet> foot_offset;
};

RoleFacts ReadRoleFile(const std::string& path) {
  const YAML::Node root = YAML::LoadFile(path);
  RoleFacts f;
  f.base_link = root["base_link"].as<std::string>();
  for (int foot = 0; foot < kNumFeet; ++foot) {
    const YAML::Node n = root["legs"][FootName(foot)]["foot"];
    f.foot_link[foot] = n["link"].as<std::string>();
    f.foot_offset[foot].setZero();
    if (n["offset"])
      for (int i = 0; i < 3; ++i) f.foot_offset[foot][i] = n["offset"][i].as<double>();
  }
  return f;
}

class KdlCrossCheck : public ::testing::TestWithParam<std::string> {};

TEST_P(KdlCrossCheck, FootPositionsAndLegJacobiansMatchKdl) {
  const RobotModelPtr model = testing::Load(GetParam());
  ASSERT_TRUE(model);
  KDL::Tree tree;
  ASSERT_TRUE(kdl_parser::treeFromFile(model->urdf_path(), tree)) << model->urdf_path();
  const RoleFacts role = ReadRoleFile(model->role_path());
  ASSERT_EQ(role.base_link, model->base_link());

  struct Leg {
    KDL::Chain chain;
    std::vector<ChainJoint> joints;
  };
  std::vector<Leg> legs(kNumFeet);
  for (int foot = 0; foot < kNumFeet; ++foot) {
    Leg& leg = legs[foot];
    ASSERT_TRUE(tree.getChain(role.base_link, role.foot_link[foot], leg.chain))
        << FootName(foot) << ": " << role.base_link << " -> " << role.foot_link[foot];
    leg.joints = ChainJoints(leg.chain, tree, *model);
    ASSERT_EQ(leg.joints.size(), leg.chain.getNrOfJoints());
    // Every joint KDL sees on the chain must be one of ours, a torso joint or
    // a joint of this very leg.
    std::set<int> own(model->leg(foot).joints.begin(), model->leg(foot).joints.end());
    for (const ChainJoint& cj : leg.joints) {
      ASSERT_GE(cj.q, 0) << FootName(foot) << ": KDL chain joint '" << cj.name << "' is unknown to Vertebra";
      EXPECT_TRUE(cj.q < model->num_torso_joints() || own.count(cj.q))
          << FootName(foot) << ": chain joint '" << cj.name << "' is another leg's joint";
    }
    // And every joint of this leg is on the chain.
    for (int j : model->leg(foot).joints) {
      bool found = false;
      for (const ChainJoint& cj : leg.joints) found = found || cj.q == j;
      EXPECT_TRUE(found) << FootName(foot) << ": leg joint '" << model->joint(j).name << "' not on KDL chain";
    }
    // A reversed (upward) segment may only be a torso joint: legs hang from the torso.
    for (const ChainJoint& cj : leg.joints)
      if (cj.reversed) {
        EXPECT_LT(cj.q, model->num_torso_joints()) << cj.name;
      }
  }

  KinematicsData data(*model);
  Eigen::MatrixXd J(6, model->nv());
  double worst_p = 0.0, worst_J = 0.0;
  int reversed_seen = 0;
  for (const Sample& s : Samples(*model, 1234)) {
    CalcForwardKinematics(*model, Vec3::Zero(), Vec3::Zero(), s.q, &data);
    for (int foot = 0; foot < kNumFeet; ++foot) {
      const Leg& leg = legs[foot];
      KDL::JntArray qk(leg.chain.getNrOfJoints());
      for (std::size_t k = 0; k < leg.joints.size(); ++k) {
        // Reversed KDL segments keep the URDF sign (see the header comment).
        qk(k) = s.q[leg.joints[k].q];
        reversed_seen += leg.joints[k].reversed;
      }
      KDL::ChainFkSolverPos_recursive fk(leg.chain);
      KDL::Frame X;
      ASSERT_GE(fk.JntToCart(qk, X), 0);
      const Eigen::Isometry3d X_BF = ToEigen(X);
      const Vec3 p_kdl = X_BF * role.foot_offset[foot];
      const Vec3 p_ours = FootPositionInBase(*model, data, foot);
      const double ep = (p_kdl - p_ours).norm();
      worst_p = std::max(worst_p, ep);
      EXPECT_LT(ep, 1e-12) << GetParam() << " " << FootName(foot) << " " << s.label << "\n kdl "
                           << p_kdl.transpose() << "\n ours " << p_ours.transpose();

      KDL::ChainJntToJacSolver jac_solver(leg.chain);
      KDL::Jacobian jk(leg.chain.getNrOfJoints());
      ASSERT_GE(jac_solver.JntToJac(qk, jk), 0);
      CalcFootJacobian(*model, data, foot, J);
      const Vec3 d = X_BF.linear() * role.foot_offset[foot];  // tip -> foot point, in B
      std::vector<char> on_chain(model->num_joints(), 0);
      for (std::size_t k = 0; k < leg.joints.size(); ++k) {
        Vec3 v, w;
        for (int r = 0; r < 3; ++r) {
          v[r] = jk(r, k);
          w[r] = jk(3 + r, k);
        }
        Vec6 col_kdl;
        col_kdl << w, v + w.cross(d);
        const int c = 6 + leg.joints[k].q;
        on_chain[leg.joints[k].q] = 1;
        const double e = (col_kdl - J.col(c)).norm();
        worst_J = std::max(worst_J, e);
        EXPECT_LT(e, 1e-12) << GetParam() << " " << FootName(foot) << " " << s.label << " joint "
                            << leg.joints[k].name << "\n kdl  " << col_kdl.transpose() << "\n ours "
                            << J.col(c).transpose();
      }
      // Joints off the chain do not move the foot.
      for (int j = 0; j < model->num_joints(); ++j)
        if (!on_chain[j]) {
          EXPECT_EQ(J.col(6 + j).norm(), 0.0) << FootName(foot) << " joint " << model->joint(j).name;
        }
    }
  }
  if (GetParam() == "sparc_spined_dog") {
    EXPECT_GT(reversed_seen, 0) << "expected reversed segments";
  }
  RecordProperty("worst_foot_position_error_m", std::to_string(worst_p));
  RecordProperty("worst_jacobian_error", std::to_string(worst_J));
  std::printf("[ kdl ] %-18s worst |dp| = %.3g m, worst |dJ| = %.3g\n", GetParam().c_str(), worst_p, worst_J);
}

INSTANTIATE_TEST_SUITE_P(Robots, KdlCrossCheck, ::testing::ValuesIn(testing::AllRobots()),
                         [](const auto& param_info) { return param_info.param; });

// KDL's reversed segments: the foot pose from getChain(base, foot) with the
// reversed joint at +q must agree with the composition of the two forward
// chains (root -> base)^-1 (root -> foot), and differ from it at -q. The
// forward chains involve no reversal, so this pins down KDL's sign convention
// independently of Vertebra.
TEST(KdlCrossCheck, KdlReversedChainKeepsJointSign) {
  const RobotModelPtr model = testing::Load("sparc_spined_dog");
  ASSERT_TRUE(model);
  KDL::Tree tree;
  ASSERT_TRUE(kdl_parser::treeFromFile(model->urdf_path(), tree));
  const std::string root = GetTreeElementSegment(tree.getRootSegment()->second).getName();
  ASSERT_NE(root, model->base_link()) << "the test needs a base link that is not the URDF root";
  const int foot = kLH;  // hangs from the root, hind_body
  KDL::Chain up_down, root_base, root_foot;
  ASSERT_TRUE(tree.getChain(model->base_link(), model->leg(foot).foot_link, up_down));
  ASSERT_TRUE(tree.getChain(root, model->base_link(), root_base));
  ASSERT_TRUE(tree.getChain(root, model->leg(foot).foot_link, root_foot));
  const auto j_ud = ChainJoints(up_down, tree, *model);
  const auto j_rb = ChainJoints(root_base, tree, *model);
  const auto j_rf = ChainJoints(root_foot, tree, *model);
  for (const auto* js : {&j_rb, &j_rf})
    for (const ChainJoint& cj : *js) ASSERT_FALSE(cj.reversed) << cj.name;
  int n_rev = 0;
  for (const ChainJoint& cj : j_ud) n_rev += cj.reversed;
  ASSERT_EQ(n_rev, 1);  // joint_hind_spine
  // The mechanism: joint_hind_spine has rpy 0 and axis +y in the URDF; the
  // reversed KDL segment carries axis -y.
  for (unsigned i = 0; i < up_down.getNrOfSegments(); ++i) {
    const KDL::Joint& jt = up_down.getSegment(i).getJoint();
    if (jt.getName() != "joint_hind_spine") continue;
    const KDL::Vector a = jt.JointAxis();
    EXPECT_NEAR(a.x(), 0.0, 1e-15);
    EXPECT_NEAR(a.y(), -1.0, 1e-15);
    EXPECT_NEAR(a.z(), 0.0, 1e-15);
  }

  KinematicsData data(*model);
  for (const Sample& s : Samples(*model, 99)) {
    auto fk = [&](const KDL::Chain& chain, const std::vector<ChainJoint>& js, double reversed_sign) {
      KDL::JntArray qk(chain.getNrOfJoints());
      for (std::size_t k = 0; k < js.size(); ++k) qk(k) = (js[k].reversed ? reversed_sign : 1.0) * s.q[js[k].q];
      KDL::Frame X;
      KDL::ChainFkSolverPos_recursive(chain).JntToCart(qk, X);
      return ToEigen(X);
    };
    const Eigen::Isometry3d X_BF_composed = fk(root_base, j_rb, 1.0).inverse() * fk(root_foot, j_rf, 1.0);
    const Eigen::Isometry3d X_BF_minus = fk(up_down, j_ud, -1.0);
    const Eigen::Isometry3d X_BF_plus = fk(up_down, j_ud, 1.0);
    EXPECT_LT((X_BF_plus.matrix() - X_BF_composed.matrix()).norm(), 1e-12) << s.label;
    const double q_spine = s.q[model->FindJoint("joint_hind_spine")];
    if (std::abs(q_spine) > 1e-3) {
      EXPECT_GT((X_BF_minus.matrix() - X_BF_composed.matrix()).norm(), 1e-6) << s.label;
    }
    // And Vertebra (which keeps the URDF meaning on reversed joints) agrees with
    // the composition directly.
    CalcForwardKinematics(*model, Vec3::Zero(), Vec3::Zero(), s.q, &data);
    EXPECT_LT((X_BF_composed * model->leg(foot).foot_offset - FootPositionInBase(*model, data, foot)).norm(), 1e-12)
        << s.label;
  }
}

}  // namespace
}  // namespace vertebra

#else
// Built without orocos-kdl / kdl_parser: say so in the test report instead of passing silently.
TEST(KdlCrossCheck, KdlNotAvailable) {
  GTEST_SKIP() << "built without KDL (orocos-kdl and kdl_parser not found): the URDF cross-check did not run";
}
#endif  // VERTEBRA_HAVE_KDL
