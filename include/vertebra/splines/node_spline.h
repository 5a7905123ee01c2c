// NodeSpline: a D-dimensional C1 cubic Hermite spline through nodes at given times
// (base position r_IB [m], Euler angles theta_IB [rad], torso joints phi_t [rad], ...).
//
// Node k at time t_k has value x_k and derivative xd_k [unit / s]. Its parameter block
// (the Ceres decision variable) is one contiguous array of size 2D laid out as
//   [ x_k (D) , xd_k (D) ].
// Piece p spans [t_p, t_{p+1}] and is the Hermite cubic of nodes p and p+1
// (see hermite.h). Evaluation time t is clamped to [t0, tf]; t == tf lies in the last
// piece, and a node time t_k (0 < k < N) starts piece k (Side::kAfter, the default) or
// ends piece k - 1 (Side::kBefore): values and first derivatives agree there, second
// derivatives jump. Node times are canonical times (common/time_grid.h).
//
// Storage: the spline owns its parameters in one buffer allocated at construction and
// never resized, so node_block(k) pointers stay valid for the life of the object (and
// across moves; a copy has its own buffer). Evaluation functions never allocate.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "vertebra/common/status.h"
#include "vertebra/common/time_grid.h"
#include "vertebra/splines/hermite.h"

namespace vertebra {

// Where time t falls: the piece, its nodes (piece, piece + 1) and the Hermite weights
// of (x_piece, xd_piece, x_piece+1, xd_piece+1). d x(t) / d x_piece = basis.value[0] * I,
// d x(t) / d xd_piece = basis.value[1] * I, and so on for the derivatives.
struct NodeSplineLocation {
  int piece = 0;       // piece index; its nodes are `piece` and `piece + 1`
  double t = 0.0;      // clamped evaluation time [s]
  double dt = 0.0;     // piece duration [s]
  double tau = 0.0;    // local time t - t_piece [s], in [0, dt]
  HermiteBasis basis;  // weights of (x0, xd0, x1, xd1) for value, first, second derivative
};

class NodeSpline {
 public:
  // Nodes at t0, t0 + dt, t0 + 2 dt, ... and tf; the last piece is shorter than dt when
  // (tf - t0) / dt is not an integer (a remainder below 1e-9 dt is absorbed, so
  // tf = 1.0, dt = 0.1 gives exactly 10 pieces). Errors name the argument:
  // dim >= 1, finite t0 < tf, finite dt > 0.
  static Result<NodeSpline> Uniform(int dim, double t0, double tf, double dt);

  // Nodes at the given strictly increasing, finite times (at least two), canonicalized.
  static Result<NodeSpline> FromNodeTimes(int dim, std::vector<double> node_times);

  int dim() const { return dim_; }
  int num_nodes() const { return static_cast<int>(times_.size()); }
  int num_pieces() const { return num_nodes() - 1; }
  int block_size() const { return 2 * dim_; }   // parameters per node
  double t0() const { return times_.front(); }
  double tf() const { return times_.back(); }
  double node_time(int k) const { return times_[k]; }
  const std::vector<double>& node_times() const { return times_; }

  // Parameter block of node k: [x_k (D), xd_k (D)].  @pre 0 <= k < num_nodes().
  double* node_block(int k) { return params_.data() + k * block_size(); }
  const double* node_block(int k) const { return params_.data() + k * block_size(); }

  // Sets node k's value and derivative (sizes must be dim()).
  void SetNode(int k, const Eigen::Ref<const Eigen::VectorXd>& x,
               const Eigen::Ref<const Eigen::VectorXd>& xd);
  // Initial guess: straight line from x_start at t0 to x_end at tf (constant derivative).
  void SetLinear(const Eigen::Ref<const Eigen::VectorXd>& x_start,
                 const Eigen::Ref<const Eigen::VectorXd>& x_end);

  // Piece and Hermite weights at time t (clamped to [t0, tf]). No allocation.
  NodeSplineLocation Locate(double t, Side side = Side::kAfter) const;

  // Value x(t), derivative xd(t) [unit/s] and second derivative xdd(t) [unit/s^2] from
  // the spline's own parameters. Outputs are caller storage of size dim() (fixed-size
  // vectors, maps, segments). No allocation.
  void Evaluate(double t, Eigen::Ref<Eigen::VectorXd> x, Eigen::Ref<Eigen::VectorXd> xd,
                Eigen::Ref<Eigen::VectorXd> xdd, Side side = Side::kAfter) const;
  void EvaluateValue(double t, Eigen::Ref<Eigen::VectorXd> x) const;

  // The same evaluation from raw parameter blocks (e.g. the pointers Ceres passes to a
  // residual): node_a is block `loc.piece`, node_b block `loc.piece + 1`, each 2 * dim.
  static void EvaluateFromBlocks(const NodeSplineLocation& loc, int dim, const double* node_a,
                                 const double* node_b, Eigen::Ref<Eigen::VectorXd> x,
                                 Eigen::Ref<Eigen::VectorXd> xd, Eigen::Ref<Eigen::VectorXd> xdd);

 private:
  NodeSpline(int dim, std::vector<double> times);

  int dim_ = 0;
  std::vector<double> times_;   // node times [s], strictly increasing
  std::vector<double> params_;  // num_nodes * 2 * dim, node-major
};

}  // namespace vertebra
