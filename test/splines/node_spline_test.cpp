#include "vertebra/splines/node_spline.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "splines/jacobian_check.h"

namespace vertebra {
namespace {

NodeSpline RandomSpline(int dim, double t0, double tf, double dt, unsigned seed) {
  Result<NodeSpline> s = NodeSpline::Uniform(dim, t0, tf, dt);
  EXPECT_TRUE(s.ok()) << s.status().message();
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < s->num_nodes(); ++k)
    for (int c = 0; c < s->block_size(); ++c) s->node_block(k)[c] = u(gen);
  return std::move(s).value();
}

// Independent evaluation of component c at t: find the piece by linear search and use
// the monomial form of the cubic through the two nodes.
double ReferenceValue(const NodeSpline& s, int c, double t, int order) {
  int p = 0;
  while (p + 1 < s.num_pieces() && t >= s.node_time(p + 1)) ++p;
  const double dt = s.node_time(p + 1) - s.node_time(p), tau = t - s.node_time(p);
  const int D = s.dim();
  const double x0 = s.node_block(p)[c], xd0 = s.node_block(p)[D + c];
  const double x1 = s.node_block(p + 1)[c], xd1 = s.node_block(p + 1)[D + c];
  const double a2 = (3.0 * (x1 - x0) / dt - 2.0 * xd0 - xd1) / dt;
  const double a3 = (2.0 * (x0 - x1) / dt + xd0 + xd1) / (dt * dt);
  if (order == 0) return x0 + xd0 * tau + a2 * tau * tau + a3 * tau * tau * tau;
  if (order == 1) return xd0 + 2 * a2 * tau + 3 * a3 * tau * tau;
  return 2 * a2 + 6 * a3 * tau;
}

TEST(NodeSpline, UniformNodeTimesEndExactly) {
  auto a = NodeSpline::Uniform(3, 0.0, 1.0, 0.1);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->num_nodes(), 11);
  EXPECT_EQ(a->tf(), 1.0);
  auto b = NodeSpline::Uniform(2, 0.5, 1.5, 0.3);
  ASSERT_TRUE(b.ok());
  ASSERT_EQ(b->num_nodes(), 5);  // 0.5 0.8 1.1 1.4 1.5
  EXPECT_NEAR(b->node_time(3), 1.4, 1e-15);
  EXPECT_EQ(b->node_time(4), 1.5);
  auto c = NodeSpline::Uniform(1, 0.0, 0.05, 0.1);  // one short piece
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->num_pieces(), 1);
  EXPECT_EQ(c->block_size(), 2);
}

TEST(NodeSpline, BadArgumentsNameTheArgument) {
  auto e1 = NodeSpline::Uniform(0, 0.0, 1.0, 0.1);
  ASSERT_FALSE(e1.ok());
  EXPECT_NE(e1.status().message().find("dim"), std::string::npos);
  auto e2 = NodeSpline::Uniform(3, 0.0, 1.0, std::nan(""));
  ASSERT_FALSE(e2.ok());
  EXPECT_NE(e2.status().message().find("dt"), std::string::npos);
  auto e3 = NodeSpline::Uniform(3, 1.0, 1.0, 0.1);
  ASSERT_FALSE(e3.ok());
  EXPECT_NE(e3.status().message().find("tf"), std::string::npos);
  auto e4 = NodeSpline::FromNodeTimes(3, {0.0, 0.2, 0.2});
  ASSERT_FALSE(e4.ok());
  EXPECT_NE(e4.status().message().find("node_times[2]"), std::string::npos);
  EXPECT_EQ(e4.status().code(), StatusCode::kInvalidArgument);
}

TEST(NodeSpline, LocateClampsAndAssignsBoundaries) {
  auto s = NodeSpline::FromNodeTimes(1, {0.0, 0.2, 0.5, 0.6});
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->Locate(-1.0).piece, 0);
  EXPECT_EQ(s->Locate(-1.0).t, 0.0);
  EXPECT_EQ(s->Locate(0.2).piece, 1);  // node time starts the next piece
  EXPECT_EQ(s->Locate(0.6).piece, 2);  // t == tf is in the last piece
  EXPECT_NEAR(s->Locate(0.6).tau, 0.1, 1e-15);
  EXPECT_EQ(s->Locate(5.0).piece, 2);
  EXPECT_EQ(s->Locate(5.0).t, 0.6);
  EXPECT_NEAR(s->Locate(0.55).dt, 0.1, 1e-15);
}

TEST(NodeSpline, ValuesMatchMonomialReference) {
  const NodeSpline s = RandomSpline(3, 0.0, 1.0, 0.15, 1);
  Eigen::Vector3d x, xd, xdd;
  for (int i = 0; i <= 200; ++i) {
    const double t = i / 200.0;
    s.Evaluate(t, x, xd, xdd);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(x[c], ReferenceValue(s, c, t, 0), 1e-12) << "t=" << t;
      EXPECT_NEAR(xd[c], ReferenceValue(s, c, t, 1), 1e-10) << "t=" << t;
      EXPECT_NEAR(xdd[c], ReferenceValue(s, c, t, 2), 1e-8) << "t=" << t;
    }
  }
  Eigen::Vector3d v;
  s.EvaluateValue(0.33, v);
  s.Evaluate(0.33, x, xd, xdd);
  EXPECT_NEAR((v - x).norm(), 0.0, 1e-15);
}

TEST(NodeSpline, DerivativesMatchFiniteDifferencesInTime) {
  const NodeSpline s = RandomSpline(2, 0.0, 1.0, 0.2, 2);
  const double h = 1e-6;
  Eigen::Vector2d x, xd, xdd, xp, xdp, xddp, xm, xdm, xddm;
  for (double t : {0.05, 0.13, 0.31, 0.5, 0.77, 0.95}) {
    s.Evaluate(t, x, xd, xdd);
    s.Evaluate(t + h, xp, xdp, xddp);
    s.Evaluate(t - h, xm, xdm, xddm);
    EXPECT_LT((xd - (xp - xm) / (2 * h)).norm(), 1e-6);
    EXPECT_LT((xdd - (xdp - xdm) / (2 * h)).norm(), 1e-5);
  }
}

TEST(NodeSpline, IsC1AtNodes) {
  const NodeSpline s = RandomSpline(3, 0.0, 1.0, 0.1, 3);
  const double eps = 1e-9;
  Eigen::Vector3d xl, xdl, xddl, xr, xdr, xddr;
  for (int k = 1; k < s.num_nodes() - 1; ++k) {
    s.Evaluate(s.node_time(k) - eps, xl, xdl, xddl);
    s.Evaluate(s.node_time(k) + eps, xr, xdr, xddr);
    EXPECT_LT((xl - xr).norm(), 1e-7);
    EXPECT_LT((xdl - xdr).norm(), 1e-5);
    // Exactly the node data at the node.
    s.Evaluate(s.node_time(k), xl, xdl, xddl);
    EXPECT_NEAR((xl - Eigen::Map<const Eigen::Vector3d>(s.node_block(k))).norm(), 0.0, 1e-12);
    EXPECT_NEAR((xdl - Eigen::Map<const Eigen::Vector3d>(s.node_block(k) + 3)).norm(), 0.0, 1e-12);
  }
}

// Analytic Jacobian of y = [x; xd; xdd] wrt every node block, from Locate().
std::vector<Eigen::MatrixXd> AnalyticJacobians(const NodeSpline& s, double t, double corrupt = 1.0) {
  const int D = s.dim();
  std::vector<Eigen::MatrixXd> J(s.num_nodes(), Eigen::MatrixXd::Zero(3 * D, 2 * D));
  const NodeSplineLocation loc = s.Locate(t);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(D, D);
  const std::array<const std::array<double, 4>*, 3> w{&loc.basis.value, &loc.basis.first,
                                                     &loc.basis.second};
  for (int r = 0; r < 3; ++r) {
    J[loc.piece].block(r * D, 0, D, D) = (*w[r])[0] * I;
    J[loc.piece].block(r * D, D, D, D) = (*w[r])[1] * I * corrupt;  // corrupt: deliberate bug
    J[loc.piece + 1].block(r * D, 0, D, D) = (*w[r])[2] * I;
    J[loc.piece + 1].block(r * D, D, D, D) = (*w[r])[3] * I;
  }
  return J;
}

test::BlockJacobianCheck CheckAt(NodeSpline& s, double t, double corrupt) {
  const int D = s.dim();
  std::vector<double*> blocks;
  std::vector<int> sizes;
  for (int k = 0; k < s.num_nodes(); ++k) {
    blocks.push_back(s.node_block(k));
    sizes.push_back(2 * D);
  }
  auto eval = [&]() {
    Eigen::VectorXd y(3 * D);
    s.Evaluate(t, y.segment(0, D), y.segment(D, D), y.segment(2 * D, D));
    return y;
  };
  return test::CheckBlockJacobians(eval, blocks, sizes, AnalyticJacobians(s, t, corrupt));
}

TEST(NodeSpline, NodeJacobiansMatchFiniteDifferences) {
  NodeSpline s = RandomSpline(3, 0.0, 0.9, 0.2, 4);
  for (double t : {0.0, 0.07, 0.2, 0.43, 0.81, 0.9}) {
    const auto r = CheckAt(s, t, 1.0);
    EXPECT_LT(r.max_relative_error, 1e-6) << "t=" << t << " worst block " << r.worst_block;
  }
}

TEST(NodeSpline, JacobianCheckCatchesWrongCoefficient) {
  NodeSpline s = RandomSpline(3, 0.0, 0.9, 0.2, 5);
  const auto r = CheckAt(s, 0.43, 1.05);  // derivative weight of the first node off by 5 %
  EXPECT_GT(r.max_relative_error, 1e-3);
  EXPECT_EQ(r.worst_block, s.Locate(0.43).piece);
}

TEST(NodeSpline, EvaluateFromBlocksAcceptsMappedOutputs) {
  const NodeSpline s = RandomSpline(3, 0.0, 1.0, 0.25, 6);
  double out[9];
  const NodeSplineLocation loc = s.Locate(0.6);
  Eigen::Map<Eigen::Vector3d> x(out), xd(out + 3), xdd(out + 6);
  NodeSpline::EvaluateFromBlocks(loc, 3, s.node_block(loc.piece), s.node_block(loc.piece + 1), x,
                                 xd, xdd);
  Eigen::Vector3d x2, xd2, xdd2;
  s.Evaluate(0.6, x2, xd2, xdd2);
  EXPECT_EQ(x, x2);
  EXPECT_EQ(xd, xd2);
  EXPECT_EQ(xdd, xdd2);
}

TEST(NodeSpline, SetLinearIsAStraightLine) {
  auto s = NodeSpline::Uniform(2, 1.0, 2.0, 0.3);
  ASSERT_TRUE(s.ok());
  s->SetLinear(Eigen::Vector2d(0.0, 1.0), Eigen::Vector2d(2.0, -1.0));
  Eigen::Vector2d x, xd, xdd;
  s->Evaluate(1.45, x, xd, xdd);
  EXPECT_NEAR(x[0], 0.9, 1e-12);
  EXPECT_NEAR(x[1], 0.1, 1e-12);
  EXPECT_NEAR(xd[0], 2.0, 1e-12);
  EXPECT_NEAR(xdd.norm(), 0.0, 1e-9);
}

}  // namespace
}  // namespace vertebra
