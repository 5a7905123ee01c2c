#include "vertebra/splines/node_spline.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <sstream>

namespace vertebra {
namespace {

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

NodeSpline::NodeSpline(int dim, std::vector<double> times)
    : dim_(dim), times_(std::move(times)), params_(times_.size() * 2 * dim, 0.0) {}

Result<NodeSpline> NodeSpline::Uniform(int dim, double t0, double tf, double dt) {
  if (dim < 1) return InvalidArgument("NodeSpline: dim = " + std::to_string(dim) + ", expected >= 1");
  if (!std::isfinite(t0)) return InvalidArgument("NodeSpline: t0 = " + Num(t0) + ", expected a finite time");
  if (!std::isfinite(tf) || !(tf > t0))
    return InvalidArgument("NodeSpline: tf = " + Num(tf) + ", expected finite and > t0 = " + Num(t0));
  if (!std::isfinite(dt) || !(dt > 0.0))
    return InvalidArgument("NodeSpline: dt = " + Num(dt) + ", expected finite and > 0");
  const double ratio = (tf - t0) / dt;
  const int pieces = std::max(1, static_cast<int>(std::ceil(ratio - 1e-9)));
  std::vector<double> times(pieces + 1);
  for (int k = 0; k < pieces; ++k) times[k] = CanonicalTime(t0 + k * dt);
  times[pieces] = CanonicalTime(tf);
  return NodeSpline(dim, std::move(times));
}

Result<NodeSpline> NodeSpline::FromNodeTimes(int dim, std::vector<double> node_times) {
  if (dim < 1) return InvalidArgument("NodeSpline: dim = " + std::to_string(dim) + ", expected >= 1");
  if (node_times.size() < 2)
    return InvalidArgument("NodeSpline: node_times has " + std::to_string(node_times.size()) +
                           " entries, expected at least 2");
  for (size_t k = 0; k < node_times.size(); ++k) {
    if (!std::isfinite(node_times[k]))
      return InvalidArgument("NodeSpline: node_times[" + std::to_string(k) + "] = " +
                             Num(node_times[k]) + ", expected finite");
    if (k > 0 && !(node_times[k] > node_times[k - 1]))
      return InvalidArgument("NodeSpline: node_times[" + std::to_string(k) + "] = " +
                             Num(node_times[k]) + ", expected > node_times[" +
                             std::to_string(k - 1) + "] = " + Num(node_times[k - 1]));
  }
  for (double& t : node_times) t = CanonicalTime(t);
  for (size_t k = 1; k < node_times.size(); ++k)
    if (!(node_times[k] > node_times[k - 1]))
      return InvalidArgument("NodeSpline: node_times[" + std::to_string(k) + "] = " + Num(node_times[k]) +
                             " is on the same " + Num(kTickSnap) + " s tick as node_times[" +
                             std::to_string(k - 1) + "]");
  return NodeSpline(dim, std::move(node_times));
}

void NodeSpline::SetNode(int k, const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& xd) {
  assert(k >= 0 && k < num_nodes() && x.size() == dim_ && xd.size() == dim_);
  Eigen::Map<Eigen::VectorXd> block(node_block(k), block_size());
  block.head(dim_) = x;
  block.tail(dim_) = xd;
}

void NodeSpline::SetLinear(const Eigen::Ref<const Eigen::VectorXd>& x_start,
                           const Eigen::Ref<const Eigen::VectorXd>& x_end) {
  assert(x_start.size() == dim_ && x_end.size() == dim_);
  const double T = tf() - t0();
  for (int k = 0; k < num_nodes(); ++k) {
    const double s = (times_[k] - t0()) / T;
    Eigen::Map<Eigen::VectorXd> block(node_block(k), block_size());
    block.head(dim_) = (1.0 - s) * x_start + s * x_end;
    block.tail(dim_) = (x_end - x_start) / T;
  }
}

NodeSplineLocation NodeSpline::Locate(double t, Side side) const {
  NodeSplineLocation loc;
  loc.t = std::min(std::max(t, t0()), tf());
  // kAfter: first node time strictly greater than t, the piece starts one before it;
  // kBefore: first node time >= t, so a node time ends the piece before it.
  const auto it = side == Side::kAfter ? std::upper_bound(times_.begin(), times_.end(), loc.t)
                                       : std::lower_bound(times_.begin(), times_.end(), loc.t);
  int piece = static_cast<int>(it - times_.begin()) - 1;
  piece = std::min(std::max(piece, 0), num_pieces() - 1);  // t == tf -> last piece
  loc.piece = piece;
  loc.dt = times_[piece + 1] - times_[piece];
  loc.tau = loc.t - times_[piece];
  loc.basis = CalcHermiteBasis(loc.dt, loc.tau);
  return loc;
}

void NodeSpline::EvaluateFromBlocks(const NodeSplineLocation& loc, int dim, const double* node_a,
                                    const double* node_b, Eigen::Ref<Eigen::VectorXd> x,
                                    Eigen::Ref<Eigen::VectorXd> xd,
                                    Eigen::Ref<Eigen::VectorXd> xdd) {
  assert(x.size() == dim && xd.size() == dim && xdd.size() == dim);
  using CMap = Eigen::Map<const Eigen::VectorXd>;
  const CMap x0(node_a, dim), xd0(node_a + dim, dim), x1(node_b, dim), xd1(node_b + dim, dim);
  const HermiteBasis& b = loc.basis;
  x = b.value[0] * x0 + b.value[1] * xd0 + b.value[2] * x1 + b.value[3] * xd1;
  xd = b.first[0] * x0 + b.first[1] * xd0 + b.first[2] * x1 + b.first[3] * xd1;
  xdd = b.second[0] * x0 + b.second[1] * xd0 + b.second[2] * x1 + b.second[3] * xd1;
}

void NodeSpline::Evaluate(double t, Eigen::Ref<Eigen::VectorXd> x, Eigen::Ref<Eigen::VectorXd> xd,
                          Eigen::Ref<Eigen::VectorXd> xdd, Side side) const {
  const NodeSplineLocation loc = Locate(t, side);
  EvaluateFromBlocks(loc, dim_, node_block(loc.piece), node_block(loc.piece + 1), x, xd, xdd);
}

void NodeSpline::EvaluateValue(double t, Eigen::Ref<Eigen::VectorXd> x) const {
  assert(x.size() == dim_);
  const NodeSplineLocation loc = Locate(t);
  using CMap = Eigen::Map<const Eigen::VectorXd>;
  const double* a = node_block(loc.piece);
  const double* b = node_block(loc.piece + 1);
  const auto& w = loc.basis.value;
  x = w[0] * CMap(a, dim_) + w[1] * CMap(a + dim_, dim_) + w[2] * CMap(b, dim_) +
      w[3] * CMap(b + dim_, dim_);
}

}  // namespace vertebra
