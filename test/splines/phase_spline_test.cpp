#include "vertebra/splines/phase_spline.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "splines/jacobian_check.h"

namespace vertebra {
namespace {

ContactPhases StanceFirst() { return ContactPhases{true, {0.4, 0.3, 0.5, 0.2}}; }
ContactPhases SwingFirst() { return ContactPhases{false, {0.25, 0.35, 0.3, 0.4, 0.2}}; }

void Randomize(PhaseSpline& s, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < s.num_blocks(); ++i)
    for (int c = 0; c < s.block_info(i).size; ++c) s.block(i)[c] = u(gen);
}

PhaseSpline Foot(const ContactPhases& p, int n = 2) {
  auto s = PhaseSpline::FootPosition(p, n);
  EXPECT_TRUE(s.ok()) << s.status().message();
  return std::move(s).value();
}
PhaseSpline Force(const ContactPhases& p, int n = 3) {
  auto s = PhaseSpline::ContactForce(p, n);
  EXPECT_TRUE(s.ok()) << s.status().message();
  return std::move(s).value();
}

// --- Independent reference: rebuild the node list from the documented layout. ---
struct RefNode {
  double t;
  Vec3 x, xd;
};
struct RefPiece {
  RefNode a, b;
  bool zero;
};

std::vector<RefPiece> ReferencePieces(const PhaseSpline& s, int n_swing_or_stance) {
  std::vector<RefPiece> out;
  const ContactPhases& ph = s.phases();
  int blk = 0;
  auto take6 = [&](double t) {
    const double* b = s.block(blk++);
    return RefNode{t, Vec3(b[0], b[1], b[2]), Vec3(b[3], b[4], b[5])};
  };
  double t = 0.0;
  if (s.kind() == PhaseSpline::Kind::kFootPosition) {
    Vec3 last_stance = Vec3::Zero();
    for (int i = 0; i < ph.num_phases(); ++i) {
      const double d = ph.durations[i];
      if (ph.InContact(i)) {
        const double* b = s.block(blk++);
        last_stance = Vec3(b[0], b[1], b[2]);
        out.push_back({{t, last_stance, Vec3::Zero()}, {t + d, last_stance, Vec3::Zero()}, false});
      } else {
        const int n = n_swing_or_stance;
        std::vector<RefNode> nodes;
        nodes.push_back(i == 0 ? take6(t) : RefNode{t, last_stance, Vec3::Zero()});
        for (int j = 1; j < n; ++j) nodes.push_back(take6(t + j * d / n));
        if (i + 1 == ph.num_phases()) {
          nodes.push_back(take6(t + d));
        } else {
          const double* b = s.block(blk);  // next stance block
          nodes.push_back({t + d, Vec3(b[0], b[1], b[2]), Vec3::Zero()});
        }
        for (int j = 0; j < n; ++j) out.push_back({nodes[j], nodes[j + 1], false});
      }
      t += d;
    }
  } else {
    for (int i = 0; i < ph.num_phases(); ++i) {
      const double d = ph.durations[i];
      if (ph.InContact(i)) {
        const int n = n_swing_or_stance;
        RefNode prev = take6(t);
        for (int j = 1; j <= n; ++j) {
          RefNode next = take6(t + j * d / n);
          out.push_back({prev, next, false});
          prev = next;
        }
      } else {
        out.push_back({{t, Vec3::Zero(), Vec3::Zero()}, {t + d, Vec3::Zero(), Vec3::Zero()}, true});
      }
      t += d;
    }
  }
  return out;
}

// Monomial evaluation of the reference piece containing t (order 0, 1, 2).
Vec3 ReferenceEval(const std::vector<RefPiece>& pieces, double t, int order) {
  size_t k = 0;
  while (k + 1 < pieces.size() && t >= pieces[k + 1].a.t) ++k;
  const RefPiece& p = pieces[k];
  if (p.zero) return Vec3::Zero();
  const double dt = p.b.t - p.a.t, tau = t - p.a.t;
  const Vec3 a2 = (3.0 * (p.b.x - p.a.x) / dt - 2.0 * p.a.xd - p.b.xd) / dt;
  const Vec3 a3 = (2.0 * (p.a.x - p.b.x) / dt + p.a.xd + p.b.xd) / (dt * dt);
  if (order == 0) return p.a.x + tau * p.a.xd + tau * tau * a2 + tau * tau * tau * a3;
  if (order == 1) return p.a.xd + 2.0 * tau * a2 + 3.0 * tau * tau * a3;
  return 2.0 * a2 + 6.0 * tau * a3;
}

TEST(PhaseSpline, FootBlockLayout) {
  const PhaseSpline s = Foot(StanceFirst());
  // stance(3) | swing interior(6) | stance(3) | swing interior(6), free end(6)
  ASSERT_EQ(s.num_blocks(), 5);
  const int sizes[] = {3, 6, 3, 6, 6};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(s.block_info(i).size, sizes[i]) << i;
  EXPECT_EQ(s.num_parameters(), 24);
  EXPECT_NEAR(s.block_info(1).t_begin, 0.55, 1e-12);  // middle of the first swing
  EXPECT_NEAR(s.block_info(2).t_begin, 0.7, 1e-12);
  EXPECT_NEAR(s.block_info(2).t_end, 1.2, 1e-12);
  EXPECT_NEAR(s.block_info(4).t_begin, 1.4, 1e-12);
  EXPECT_NEAR(s.total_duration(), 1.4, 1e-15);

  const PhaseSpline w = Foot(SwingFirst(), 3);
  // free start(6), 2 interior(6) | stance(3) | 2 interior(6) | stance(3) | 2 interior(6) | stance
  ASSERT_EQ(w.num_blocks(), 1 + 2 + 1 + 2 + 1 + 2 + 1);
  EXPECT_EQ(w.block_info(0).size, 6);
  EXPECT_EQ(w.block_info(0).t_begin, 0.0);
  EXPECT_EQ(w.block_info(3).size, 3);
}

TEST(PhaseSpline, ForceBlockLayout) {
  const PhaseSpline s = Force(StanceFirst());
  ASSERT_EQ(s.num_blocks(), 8);  // two stances x (3 pieces + 1) nodes
  for (int i = 0; i < 8; ++i) EXPECT_EQ(s.block_info(i).size, 6);
  EXPECT_EQ(s.block_info(0).t_begin, 0.0);
  EXPECT_NEAR(s.block_info(3).t_begin, 0.4, 1e-12);
  EXPECT_NEAR(s.block_info(4).t_begin, 0.7, 1e-12);
  EXPECT_EQ(s.block_info(4).phase, 2);
}

TEST(PhaseSpline, ValuesAndDerivativesMatchReference) {
  for (bool foot : {true, false}) {
    for (const ContactPhases& ph : {StanceFirst(), SwingFirst()}) {
      const int n = foot ? 2 : 3;
      PhaseSpline s = foot ? Foot(ph, n) : Force(ph, n);
      Randomize(s, 11);
      const auto ref = ReferencePieces(s, n);
      Vec3 x, xd, xdd;
      // Sample off the piece boundaries (where the force may jump and x'' does).
      for (int i = 0; i < 300; ++i) {
        const double t = s.total_duration() * (i + 0.37) / 300.0;
        s.Evaluate(t, &x, &xd, &xdd);
        EXPECT_LT((x - ReferenceEval(ref, t, 0)).norm(), 1e-11) << "t=" << t << " foot=" << foot;
        EXPECT_LT((xd - ReferenceEval(ref, t, 1)).norm(), 1e-9) << "t=" << t;
        EXPECT_LT((xdd - ReferenceEval(ref, t, 2)).norm(), 1e-7) << "t=" << t;
      }
    }
  }
}

TEST(PhaseSpline, DerivativesMatchFiniteDifferencesInTime) {
  for (bool foot : {true, false}) {
    PhaseSpline s = foot ? Foot(SwingFirst()) : Force(SwingFirst());
    Randomize(s, 12);
    const double h = 1e-6;
    Vec3 x, xd, xdd, xp, xdp, xm, xdm;
    for (double t : {0.03, 0.11, 0.2, 0.41, 0.52, 0.66, 0.8, 0.97, 1.12, 1.35, 1.43}) {
      s.Evaluate(t, &x, &xd, &xdd);
      s.Evaluate(t + h, &xp, &xdp, nullptr);
      s.Evaluate(t - h, &xm, &xdm, nullptr);
      EXPECT_LT((xd - (xp - xm) / (2 * h)).norm(), 1e-6 * (1.0 + xd.norm())) << "t=" << t;
      EXPECT_LT((xdd - (xdp - xdm) / (2 * h)).norm(), 1e-4 * (1.0 + xdd.norm())) << "t=" << t;
    }
  }
}

TEST(PhaseSpline, FootIsC1EverywhereAndStillInStance) {
  PhaseSpline s = Foot(StanceFirst());
  Randomize(s, 13);
  const double eps = 1e-9;
  Vec3 xl, xdl, xr, xdr;
  // Every piece boundary: phase changes at 0.4, 0.7, 1.2 and swing midpoints 0.55, 1.3.
  for (double tb : {0.4, 0.55, 0.7, 1.2, 1.3}) {
    s.Evaluate(tb - eps, &xl, &xdl, nullptr);
    s.Evaluate(tb + eps, &xr, &xdr, nullptr);
    EXPECT_LT((xl - xr).norm(), 1e-7) << tb;
    EXPECT_LT((xdl - xdr).norm(), 1e-6) << tb;
  }
  Vec3 x, xd, xdd;
  for (double t : {0.0, 0.2, 0.399, 0.7, 0.9, 1.19}) {
    s.Evaluate(t, &x, &xd, &xdd);
    const PhaseSplineSample sm = s.Locate(t);
    EXPECT_TRUE(sm.contact) << t;
    EXPECT_EQ(xd, Vec3::Zero());
    EXPECT_EQ(xdd, Vec3::Zero());
    EXPECT_EQ(x, Eigen::Map<const Vec3>(s.block(sm.blocks[0])));
  }
}

TEST(PhaseSpline, ForceIsZeroInSwingAndC1InStance) {
  PhaseSpline s = Force(StanceFirst());
  Randomize(s, 14);
  Vec3 x, xd, xdd;
  for (double t : {0.4, 0.5, 0.69, 1.2, 1.3, 1.4}) {
    s.Evaluate(t, &x, &xd, &xdd);
    EXPECT_FALSE(s.Locate(t).contact) << t;
    EXPECT_EQ(s.Locate(t).num_blocks, 0);
    EXPECT_EQ(x, Vec3::Zero());
    EXPECT_EQ(xd, Vec3::Zero());
    EXPECT_EQ(xdd, Vec3::Zero());
  }
  const double eps = 1e-9;
  Vec3 xl, xdl, xr, xdr;
  for (double tb : {0.4 / 3, 0.8 / 3, 0.7 + 0.5 / 3, 0.7 + 1.0 / 3}) {
    s.Evaluate(tb - eps, &xl, &xdl, nullptr);
    s.Evaluate(tb + eps, &xr, &xdr, nullptr);
    EXPECT_LT((xl - xr).norm(), 1e-7) << tb;
    EXPECT_LT((xdl - xdr).norm(), 1e-5) << tb;
  }
}

// Analytic Jacobian of y = [x; xd; xdd] (9) wrt every block, from Locate().
std::vector<Eigen::MatrixXd> Analytic(const PhaseSpline& s, double t, int corrupt_term = -1) {
  std::vector<Eigen::MatrixXd> J;
  for (int i = 0; i < s.num_blocks(); ++i) J.push_back(Eigen::MatrixXd::Zero(9, s.block_info(i).size));
  const PhaseSplineSample sm = s.Locate(t);
  for (int k = 0; k < sm.num_terms; ++k) {
    const PhaseSplineTerm& term = sm.terms[k];
    const double bug = (k == corrupt_term) ? 1.02 : 1.0;  // deliberate 2 % error
    Eigen::MatrixXd& Jb = J[sm.blocks[term.slot]];
    Jb.block<3, 3>(0, term.offset) += term.value * bug * Mat3::Identity();
    Jb.block<3, 3>(3, term.offset) += term.first * bug * Mat3::Identity();
    Jb.block<3, 3>(6, term.offset) += term.second * bug * Mat3::Identity();
  }
  return J;
}

test::BlockJacobianCheck Check(PhaseSpline& s, double t, int corrupt_term = -1) {
  std::vector<double*> blocks;
  std::vector<int> sizes;
  for (int i = 0; i < s.num_blocks(); ++i) {
    blocks.push_back(s.block(i));
    sizes.push_back(s.block_info(i).size);
  }
  auto eval = [&]() {
    Vec3 x, xd, xdd;
    s.Evaluate(t, &x, &xd, &xdd);
    Eigen::VectorXd y(9);
    y << x, xd, xdd;
    return y;
  };
  return test::CheckBlockJacobians(eval, blocks, sizes, Analytic(s, t, corrupt_term));
}

TEST(PhaseSpline, NodeJacobiansMatchFiniteDifferences) {
  for (bool foot : {true, false}) {
    for (const ContactPhases& ph : {StanceFirst(), SwingFirst()}) {
      PhaseSpline s = foot ? Foot(ph) : Force(ph);
      Randomize(s, 15);
      for (int i = 0; i <= 40; ++i) {
        const double t = s.total_duration() * i / 40.0;
        const auto r = Check(s, t);
        EXPECT_LT(r.max_relative_error, 1e-6) << "t=" << t << " block " << r.worst_block;
      }
    }
  }
}

TEST(PhaseSpline, JacobianCheckCatchesWrongCoefficient) {
  PhaseSpline s = Foot(StanceFirst());
  Randomize(s, 16);
  const double t = 0.5;  // first swing piece: stance end node + interior node
  const PhaseSplineSample sm = s.Locate(t);
  ASSERT_EQ(sm.num_terms, 3);
  const auto r = Check(s, t, /*corrupt_term=*/1);
  EXPECT_GT(r.max_relative_error, 1e-3);
  EXPECT_EQ(r.worst_block, sm.blocks[sm.terms[1].slot]);
}

TEST(PhaseSpline, LocateReportsBlocksAndPhase) {
  const PhaseSpline s = Foot(StanceFirst());
  PhaseSplineSample sm = s.Locate(0.5);
  EXPECT_EQ(sm.phase, 1);
  EXPECT_FALSE(sm.contact);
  ASSERT_EQ(sm.num_blocks, 2);
  EXPECT_EQ(sm.blocks[0], 0);  // stance position: no rate term
  EXPECT_EQ(sm.blocks[1], 1);
  sm = s.Locate(1.4);  // t == T: last swing piece, interior node + free end block
  EXPECT_EQ(sm.phase, 3);
  EXPECT_EQ(sm.num_terms, 4);
  EXPECT_EQ(sm.blocks[1], 4);
  sm = s.Locate(0.4);  // a boundary belongs to the later phase
  EXPECT_EQ(sm.phase, 1);
  sm = s.Locate(-3.0);
  EXPECT_EQ(sm.t, 0.0);
  EXPECT_EQ(sm.phase, 0);
}

TEST(PhaseSpline, EvaluateFromBlocksMatchesEvaluate) {
  PhaseSpline s = Force(SwingFirst());
  Randomize(s, 17);
  for (double t : {0.1, 0.3, 0.5, 0.9, 1.2}) {
    const PhaseSplineSample sm = s.Locate(t);
    const double* b[2] = {nullptr, nullptr};
    for (int j = 0; j < sm.num_blocks; ++j) b[j] = s.block(sm.blocks[j]);
    Vec3 x1, x2, d1, d2;
    PhaseSpline::EvaluateFromBlocks(sm, b, &x1, &d1, nullptr);
    s.Evaluate(t, &x2, &d2, nullptr);
    EXPECT_EQ(x1, x2);
    EXPECT_EQ(d1, d2);
  }
}

TEST(PhaseSpline, InitialGuess) {
  PhaseSpline s = Foot(StanceFirst());
  s.SetConstant(Vec3(0.3, 0.2, 0.0));
  Vec3 x, xd;
  s.Evaluate(0.55, &x, &xd, nullptr);
  EXPECT_LT((x - Vec3(0.3, 0.2, 0.0)).norm(), 1e-14);
  EXPECT_LT(xd.norm(), 1e-14);
  s.SetFromFunction([](double t, Vec3* v, Vec3* r) {
    *v = Vec3(t, 0.0, 0.0);
    *r = Vec3(1.0, 0.0, 0.0);
  });
  EXPECT_NEAR(s.block(0)[0], 0.2, 1e-12);   // stance [0, 0.4]: midpoint
  EXPECT_NEAR(s.block(1)[0], 0.55, 1e-12);  // swing node
  EXPECT_NEAR(s.block(1)[3], 1.0, 1e-12);   // its rate
}

TEST(PhaseSpline, BadInputIsRejected) {
  auto a = PhaseSpline::FootPosition(ContactPhases{true, {0.4, 0.0, 0.3}});
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.status().message().find("durations[1]"), std::string::npos) << a.status().message();
  auto b = PhaseSpline::ContactForce(ContactPhases{true, {std::nan("")}});
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.status().message().find("durations[0]"), std::string::npos);
  auto c = PhaseSpline::FootPosition(ContactPhases{true, {}});
  EXPECT_FALSE(c.ok());
  auto d = PhaseSpline::ContactForce(StanceFirst(), 0);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.status().message().find("pieces_per_stance"), std::string::npos);
}

TEST(ContactPhases, PhaseAtAndTimes) {
  const ContactPhases p = StanceFirst();
  EXPECT_EQ(p.PhaseAt(-1.0), 0);
  EXPECT_EQ(p.PhaseAt(0.4), 1);
  EXPECT_EQ(p.PhaseAt(1.4), 3);
  EXPECT_EQ(p.PhaseAt(9.0), 3);
  EXPECT_NEAR(p.StartTime(2), 0.7, 1e-15);
  EXPECT_NEAR(p.TotalDuration(), 1.4, 1e-15);
  EXPECT_TRUE(p.InContact(2));
  EXPECT_FALSE(p.InContact(3));
}

}  // namespace
}  // namespace vertebra
