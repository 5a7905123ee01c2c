// Foot Jacobians and their bias against central finite differences along
// motions of the floating base on SE(3), and the base-frame point Jacobian of
// tree_kinematics.h against finite differences in the joints.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "random_tree.h"
#include "robots.h"
#include "vertebra/common/euler.h"
#include "vertebra/model/kinematics.h"
#include "vertebra/model/tree_kinematics.h"

namespace vertebra {
namespace {

Mat3 ExpSO3(const Vec3& w) {
  const double a = w.norm();
  if (a < 1e-15) return Mat3::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

Vec3 LogSO3(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

// A configuration and a velocity qd = (omega_IB_B; v_IB_B; phid).
struct State {
  Mat3 R;
  Vec3 r;
  Eigen::VectorXd q, qd;
};

State RandomState(const RobotModel& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  State s;
  s.R = RotationFromEulerZyx(Vec3(0.6 * u(rng), 0.6 * u(rng), 3.0 * u(rng)));
  s.r = Vec3(u(rng), u(rng), u(rng));
  s.q.resize(model.num_joints());
  for (int j = 0; j < model.num_joints(); ++j) {
    double lo = model.joint(j).limits.lower, hi = model.joint(j).limits.upper;
    if (!std::isfinite(lo)) lo = -M_PI;
    if (!std::isfinite(hi)) hi = M_PI;
    s.q[j] = lo + (hi - lo) * u01(rng);
  }
  s.qd.resize(model.nv());
  for (int i = 0; i < model.nv(); ++i) s.qd[i] = 2.0 * u(rng);
  return s;
}

// The state after time t along the motion with constant qd: R Exp(omega_B t),
// r + R v_B t, q + phid t.
State Advance(const State& s, double t) {
  State o = s;
  o.R = s.R * ExpSO3(s.qd.head<3>() * t);
  o.r = s.r + s.R * s.qd.segment<3>(3) * t;
  o.q = s.q + s.qd.tail(s.q.size()) * t;
  return o;
}

void Fk(const RobotModel& model, const State& s, KinematicsData* data) {
  // Through the Euler angles, as a caller would.
  CalcForwardKinematics(model, EulerZyxFromRotation(s.R), s.r, s.q, data);
}

class FootJacobianTest : public ::testing::TestWithParam<std::string> {};

// Column i of J against the foot's velocity when only qd_i = 1: angular rows
// from log(R_IF(+h) R_IF(-h)^T) / 2h, linear rows from (p(+h) - p(-h)) / 2h.
TEST_P(FootJacobianTest, JacobianMatchesFiniteDifferences) {
  const RobotModelPtr model = testing::Load(GetParam());
  ASSERT_TRUE(model);
  KinematicsData data(*model);
  Eigen::MatrixXd J(6, model->nv());
  std::mt19937 rng(7);
  const double h = 1e-6;
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const State s0 = RandomState(*model, rng);
    Fk(*model, s0, &data);
    for (int foot = 0; foot < kNumFeet; ++foot) {
      CalcFootJacobian(*model, data, foot, J);
      Eigen::MatrixXd fd(6, model->nv());
      for (int i = 0; i < model->nv(); ++i) {
        State s = s0;
        s.qd.setZero();
        s.qd[i] = 1.0;
        Fk(*model, Advance(s, h), &data);
        const Mat3 Rp = BodyPose(data, model->foot_body(foot)).linear();
        const Vec3 pp = FootPosition(*model, data, foot);
        Fk(*model, Advance(s, -h), &data);
        const Mat3 Rm = BodyPose(data, model->foot_body(foot)).linear();
        const Vec3 pm = FootPosition(*model, data, foot);
        fd.col(i) << LogSO3(Rp * Rm.transpose()) / (2 * h), (pp - pm) / (2 * h);
      }
      Fk(*model, s0, &data);
      const double e = (fd - J).norm() / std::max(1.0, fd.norm());
      worst = std::max(worst, e);
      ASSERT_LT(e, 1e-6) << GetParam() << " " << FootName(foot) << " trial " << trial << "\nfd\n"
                         << fd << "\nJ\n" << J;
    }
  }
  std::printf("[ jac ] %-18s worst relative error %.3g\n", GetParam().c_str(), worst);
}

// Jdot qd against d/dt (J(q(t)) qd) along the motion with constant qd.
TEST_P(FootJacobianTest, BiasMatchesFiniteDifferenceAlongMotion) {
  const RobotModelPtr model = testing::Load(GetParam());
  ASSERT_TRUE(model);
  KinematicsData data(*model);
  Eigen::MatrixXd Jp(6, model->nv()), Jm(6, model->nv());
  std::mt19937 rng(8);
  const double h = 1e-6;
  double worst = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    const State s = RandomState(*model, rng);
    for (int foot = 0; foot < kNumFeet; ++foot) {
      Fk(*model, Advance(s, h), &data);
      CalcFootJacobian(*model, data, foot, Jp);
      Fk(*model, Advance(s, -h), &data);
      CalcFootJacobian(*model, data, foot, Jm);
      const Vec6 fd = (Jp - Jm) * s.qd / (2 * h);
      Fk(*model, s, &data);
      const Vec6 an = CalcFootJacobianDotTimesV(*model, &data, foot, s.qd);
      const double e = (fd - an).norm() / std::max(1.0, fd.norm());
      worst = std::max(worst, e);
      ASSERT_LT(e, 1e-6) << GetParam() << " " << FootName(foot) << " trial " << trial << "\nfd "
                         << fd.transpose() << "\nan " << an.transpose();
    }
  }
  std::printf("[ bias ] %-18s worst relative error %.3g\n", GetParam().c_str(), worst);
}

// The bias is the foot point's acceleration at qdd = 0: second central
// difference of the foot position along the motion whose body twist is
// constant (r integrated exactly: rd = R(t) v_B, so the base position is not
// the straight line of Advance; use the configuration's own kinematics).
TEST_P(FootJacobianTest, BiasIsFootAccelerationAtZeroQdd) {
  const RobotModelPtr model = testing::Load(GetParam());
  ASSERT_TRUE(model);
  KinematicsData data(*model);
  std::mt19937 rng(9);
  const double h = 1e-4;
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const State s = RandomState(*model, rng);
    // Base pose under a constant body twist (omega_B, v_B) is X(t) = X Exp(t V_B):
    // r(t) = r + R * integral_0^t Exp(omega s) v ds.
    auto at = [&](double t) {
      State o = s;
      const Vec3 w = s.qd.head<3>(), v = s.qd.segment<3>(3);
      o.R = s.R * ExpSO3(w * t);
      // Simpson integration of Exp(w s) v over [0, t], fine subdivision.
      const int n = 64;
      Vec3 acc = Vec3::Zero();
      for (int k = 0; k <= n; ++k) {
        const double wk = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
        acc += wk * (ExpSO3(w * (t * k / n)) * v);
      }
      o.r = s.r + s.R * acc * (t / n / 3.0);
      o.q = s.q + s.qd.tail(s.q.size()) * t;
      return o;
    };
    for (int foot = 0; foot < kNumFeet; ++foot) {
      Fk(*model, at(h), &data);
      const Vec3 pp = FootPosition(*model, data, foot);
      Fk(*model, at(-h), &data);
      const Vec3 pm = FootPosition(*model, data, foot);
      Fk(*model, at(0.0), &data);
      const Vec3 p0 = FootPosition(*model, data, foot);
      const Vec3 a_fd = (pp - 2 * p0 + pm) / (h * h);
      const Vec3 a = CalcFootJacobianDotTimesV(*model, &data, foot, s.qd).tail<3>();
      const double e = (a_fd - a).norm() / std::max(1.0, a_fd.norm());
      worst = std::max(worst, e);
      ASSERT_LT(e, 1e-5) << GetParam() << " " << FootName(foot) << " trial " << trial << "\nfd "
                         << a_fd.transpose() << "\nan " << a.transpose();
    }
  }
  std::printf("[ acc ] %-18s worst relative error %.3g\n", GetParam().c_str(), worst);
}

INSTANTIATE_TEST_SUITE_P(Robots, FootJacobianTest,
                         ::testing::Values("spot_articulated", "sparc_spined_dog", "a1", "mini_cheetah"),
                         [](const auto& param_info) { return param_info.param; });

// d r_BP_B / dq of a point fixed in a body, against central differences.
double CheckPointJacobian(const RigidBodyTree& tree, std::mt19937& rng, int trials) {
  TreeData d(tree);
  Eigen::MatrixXd J(3, tree.num_joints()), fd(3, tree.num_joints());
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> ub(0, tree.num_bodies() - 1);
  double worst = 0.0;
  for (int trial = 0; trial < trials; ++trial) {
    Eigen::VectorXd q(tree.num_joints());
    for (int j = 0; j < q.size(); ++j) q[j] = 1.5 * u(rng);
    const int body = ub(rng);
    const Vec3 p_S(0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng));
    auto point = [&](const Eigen::VectorXd& qq) {
      CalcTreePositions(tree, qq, &d);
      return Vec3(d.r_BS[body] + d.R_BS[body] * p_S);
    };
    const double h = 1e-6;
    for (int j = 0; j < q.size(); ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      fd.col(j) = (point(qp) - point(qm)) / (2 * h);
    }
    const Vec3 r_BP = point(q);
    CalcPointJacobianInBase(tree, d, body, r_BP, J);
    const double e = (fd - J).norm() / std::max(1.0, fd.norm());
    worst = std::max(worst, e);
    EXPECT_LT(e, 1e-6) << "trial " << trial << " body " << body << "\nfd\n" << fd << "\nJ\n" << J;
    if (e >= 1e-6) break;
  }
  return worst;
}

TEST(PointJacobianInBase, MatchesFiniteDifferencesOnRobots) {
  std::mt19937 rng(5);
  for (const char* id : {"spot_articulated", "sparc_spined_dog", "a1"}) {
    const RobotModelPtr model = testing::Load(id);
    ASSERT_TRUE(model);
    const double w = CheckPointJacobian(model->full_tree(), rng, 50);
    std::printf("[ point ] %-18s worst relative error %.3g\n", id, w);
  }
}

// Random trees cover prismatic joints and reversed joints (sign -1).
TEST(PointJacobianInBase, MatchesFiniteDifferencesOnRandomTrees) {
  std::mt19937 rng(6);
  double worst = 0.0;
  for (int k = 0; k < 30; ++k) {
    const RigidBodyTree tree = testing::RandomTree(rng, 8, 0x24u);
    worst = std::max(worst, CheckPointJacobian(tree, rng, 10));
  }
  std::printf("[ point ] random trees worst relative error %.3g\n", worst);
}

}  // namespace
}  // namespace vertebra
