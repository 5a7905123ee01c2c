#include "vertebra/splines/phase_spline.h"

#include <algorithm>
#include <cassert>

namespace vertebra {

int PhaseSpline::AddBlock(int size, int phase, double t_begin, double t_end) {
  PhaseSplineBlockInfo info;
  info.size = size;
  info.phase = phase;
  info.t_begin = t_begin;
  info.t_end = t_end;
  blocks_.push_back(info);
  return static_cast<int>(blocks_.size()) - 1;
}

void PhaseSpline::AddPiece(double t_begin, double t_end, int phase, PieceType type, NodeRef a,
                           NodeRef b) {
  Piece p;
  p.dt = t_end - t_begin;
  p.phase = phase;
  p.type = type;
  p.a = a;
  p.b = b;
  pieces_.push_back(p);
  piece_start_.push_back(t_begin);
}

void PhaseSpline::Finish() {
  offsets_.resize(blocks_.size());
  int n = 0;
  for (size_t i = 0; i < blocks_.size(); ++i) {
    offsets_[i] = n;
    n += blocks_[i].size;
  }
  params_.assign(n, 0.0);
}

Result<PhaseSpline> PhaseSpline::FootPosition(const ContactPhases& phases, int pieces_per_swing) {
  VERTEBRA_RETURN_IF_ERROR(phases.Validate("foot position spline: phases"));
  if (pieces_per_swing < 1)
    return InvalidArgument("foot position spline: pieces_per_swing = " +
                           std::to_string(pieces_per_swing) + ", expected >= 1");
  PhaseSpline s(Kind::kFootPosition, phases);
  const int n_phases = phases.num_phases();
  double t = 0.0;
  int prev_stance_block = -1;
  for (int i = 0; i < n_phases; ++i) {
    const double t_end = phases.StartTime(i + 1);
    const double d = t_end - t;
    if (phases.InContact(i)) {
      const int blk = s.AddBlock(3, i, t, t_end);
      s.AddPiece(t, t_end, i, PieceType::kConstant, {blk, -1}, {blk, -1});
      prev_stance_block = blk;
    } else {
      const int n = pieces_per_swing;
      std::vector<NodeRef> nodes(n + 1);
      auto node_time = [&](int j) { return j == n ? t_end : CanonicalTime(t + j * (d / n)); };
      nodes[0] = (i == 0) ? NodeRef{s.AddBlock(6, i, t, t), 3} : NodeRef{prev_stance_block, -1};
      for (int j = 1; j < n; ++j) nodes[j] = NodeRef{s.AddBlock(6, i, node_time(j), node_time(j)), 3};
      if (i + 1 == n_phases) {
        nodes[n] = NodeRef{s.AddBlock(6, i, t_end, t_end), 3};
      } else {
        nodes[n] = NodeRef{s.num_blocks(), -1};  // the next stance's block, added next
      }
      for (int j = 0; j < n; ++j)
        s.AddPiece(node_time(j), node_time(j + 1), i, PieceType::kHermite, nodes[j], nodes[j + 1]);
    }
    t = t_end;
  }
  s.total_ = t;
  s.Finish();
  return s;
}

Result<PhaseSpline> PhaseSpline::ContactForce(const ContactPhases& phases, int pieces_per_stance) {
  VERTEBRA_RETURN_IF_ERROR(phases.Validate("contact force spline: phases"));
  if (pieces_per_stance < 1)
    return InvalidArgument("contact force spline: pieces_per_stance = " +
                           std::to_string(pieces_per_stance) + ", expected >= 1");
  PhaseSpline s(Kind::kContactForce, phases);
  const int n_phases = phases.num_phases();
  double t = 0.0;
  for (int i = 0; i < n_phases; ++i) {
    const double t_end = phases.StartTime(i + 1);
    const double d = t_end - t;
    if (phases.InContact(i)) {
      const int n = pieces_per_stance;
      auto node_time = [&](int j) { return j == n ? t_end : CanonicalTime(t + j * (d / n)); };
      int prev = s.AddBlock(6, i, t, t);
      for (int j = 0; j < n; ++j) {
        const int next = s.AddBlock(6, i, node_time(j + 1), node_time(j + 1));
        s.AddPiece(node_time(j), node_time(j + 1), i, PieceType::kHermite, {prev, 3}, {next, 3});
        prev = next;
      }
    } else {
      s.AddPiece(t, t_end, i, PieceType::kZero, {}, {});
    }
    t = t_end;
  }
  s.total_ = t;
  s.Finish();
  return s;
}

Result<PhaseSpline> PhaseSpline::LinearContactForce(const ContactPhases& phases, const std::vector<double>& knots) {
  VERTEBRA_RETURN_IF_ERROR(phases.Validate("contact force spline: phases"));
  PhaseSpline s(Kind::kContactForce, phases);
  const int n_phases = phases.num_phases();
  double t = 0.0;
  for (int i = 0; i < n_phases; ++i) {
    const double t_end = phases.StartTime(i + 1);
    if (phases.InContact(i)) {
      std::vector<double> nodes = {t};
      for (double k : knots)
        if (k > t && k < t_end) nodes.push_back(k);
      nodes.push_back(t_end);
      int prev = s.AddBlock(3, i, t, t);
      for (size_t j = 0; j + 1 < nodes.size(); ++j) {
        const int next = s.AddBlock(3, i, nodes[j + 1], nodes[j + 1]);
        s.AddPiece(nodes[j], nodes[j + 1], i, PieceType::kLinear, {prev, -1}, {next, -1});
        prev = next;
      }
    } else {
      s.AddPiece(t, t_end, i, PieceType::kZero, {}, {});
    }
    t = t_end;
  }
  s.total_ = t;
  s.Finish();
  return s;
}

void PhaseSpline::SetConstant(const Vec3& value) {
  for (int i = 0; i < num_blocks(); ++i) {
    double* b = block(i);
    Eigen::Map<Vec3> v(b);
    v = value;
    if (blocks_[i].size == 6) Eigen::Map<Vec3>(b + 3).setZero();
  }
}

void PhaseSpline::SetFromFunction(const std::function<void(double, Vec3*, Vec3*)>& f) {
  for (int i = 0; i < num_blocks(); ++i) {
    const PhaseSplineBlockInfo& info = blocks_[i];
    Vec3 value = Vec3::Zero(), rate = Vec3::Zero();
    f(0.5 * (info.t_begin + info.t_end), &value, &rate);
    double* b = block(i);
    Eigen::Map<Vec3> v(b);
    v = value;
    if (info.size == 6) Eigen::Map<Vec3>(b + 3) = rate;
  }
}

PhaseSplineSample PhaseSpline::Locate(double t, Side side) const {
  PhaseSplineSample out;
  out.t = std::min(std::max(t, 0.0), total_);
  const auto it = side == Side::kAfter ? std::upper_bound(piece_start_.begin(), piece_start_.end(), out.t)
                                       : std::lower_bound(piece_start_.begin(), piece_start_.end(), out.t);
  int k = static_cast<int>(it - piece_start_.begin()) - 1;
  k = std::min(std::max(k, 0), static_cast<int>(pieces_.size()) - 1);
  const Piece& p = pieces_[k];
  out.phase = p.phase;
  out.contact = phases_.InContact(p.phase);
  switch (p.type) {
    case PieceType::kZero:
      break;
    case PieceType::kConstant:
      out.num_blocks = 1;
      out.blocks[0] = p.a.block;
      out.num_terms = 1;
      out.terms[0] = PhaseSplineTerm{0, 0, 1.0, 0.0, 0.0};
      break;
    case PieceType::kLinear: {
      const double u = (out.t - piece_start_[k]) / p.dt;
      out.num_blocks = 2;
      out.blocks[0] = p.a.block;
      out.blocks[1] = p.b.block;
      out.num_terms = 2;
      out.terms[0] = PhaseSplineTerm{0, 0, 1.0 - u, -1.0 / p.dt, 0.0};
      out.terms[1] = PhaseSplineTerm{1, 0, u, 1.0 / p.dt, 0.0};
      break;
    }
    case PieceType::kHermite: {
      const HermiteBasis h = CalcHermiteBasis(p.dt, out.t - piece_start_[k]);
      out.num_blocks = 2;
      out.blocks[0] = p.a.block;
      out.blocks[1] = p.b.block;
      int n = 0;
      auto add = [&](int slot, int offset, int w) {
        out.terms[n++] = PhaseSplineTerm{slot, offset, h.value[w], h.first[w], h.second[w]};
      };
      add(0, 0, kHermiteX0);
      if (p.a.rate_offset >= 0) add(0, p.a.rate_offset, kHermiteXd0);
      add(1, 0, kHermiteX1);
      if (p.b.rate_offset >= 0) add(1, p.b.rate_offset, kHermiteXd1);
      out.num_terms = n;
      break;
    }
  }
  return out;
}

void PhaseSpline::EvaluateFromBlocks(const PhaseSplineSample& sample, const double* const* blocks,
                                     Vec3* x, Vec3* xd, Vec3* xdd) {
  if (x) x->setZero();
  if (xd) xd->setZero();
  if (xdd) xdd->setZero();
  for (int k = 0; k < sample.num_terms; ++k) {
    const PhaseSplineTerm& term = sample.terms[k];
    const Eigen::Map<const Vec3> v(blocks[term.slot] + term.offset);
    if (x) *x += term.value * v;
    if (xd) *xd += term.first * v;
    if (xdd) *xdd += term.second * v;
  }
}

void PhaseSpline::Evaluate(double t, Vec3* x, Vec3* xd, Vec3* xdd, Side side) const {
  const PhaseSplineSample sample = Locate(t, side);
  const double* b[2] = {nullptr, nullptr};
  for (int j = 0; j < sample.num_blocks; ++j) b[j] = block(sample.blocks[j]);
  EvaluateFromBlocks(sample, b, x, xd, xdd);
}

}  // namespace vertebra
