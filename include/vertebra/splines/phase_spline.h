// Phase-based 3-D splines of one foot (TOWR's phase-based parameterization, thesis
// Sec. 2-5-1 and Fig. 2-7): foot position p_i(t) [m] and contact force f_i(t) [N],
// both in frame I, on the foot's contact schedule (contact_phases.h).
//
// Foot position (PhaseSpline::FootPosition):
//   - stance phase: p is constant; ONE parameter block of size 3 = [p (3)].
//   - swing phase: `pieces_per_swing` cubic Hermite pieces of equal duration (default 2).
//     Each interior swing node is a free block of size 6 = [p (3), pd (3) [m/s]]. A swing
//     endpoint takes the adjacent stance block's position with zero velocity; a swing
//     that starts at t = 0 or ends at t = T has its own free 6-block for that endpoint.
//   Hence p is C1 everywhere and pd = 0 in every stance.
// Contact force (PhaseSpline::ContactForce):
//   - stance phase (ContactForce): `pieces_per_stance` cubic pieces (default 3); every
//     node of the stance, both ends included, is a free 6-block = [f (3), fd (3) [N/s]].
//     LinearContactForce (the planner's): linear pieces on the base knots, 3-blocks [f].
//   - swing phase: f = 0 identically, no parameters.
//
// Blocks are numbered in time order; block(i) points into the spline's own buffer
// (allocated once, stable across moves). A Ceres residual at time t calls Locate(t) once
// (at setup) to learn which <= 2 blocks it touches and the scalar weights:
//     x(t)   = sum_k terms[k].value  * B[terms[k].slot][terms[k].offset .. +2]
//     xd(t)  = sum_k terms[k].first  * (same)      xdd(t) = sum_k terms[k].second * (same)
// so d x / d B_slot[offset .. +2] = weight * I3. Sampling at a phase boundary gives the
// later phase with Side::kAfter (the default; the force at the exact end of a stance is
// that of the following swing, i.e. zero), except t = T which lies in the last phase,
// and the earlier phase with Side::kBefore; t is clamped to [0, T]. Piece and phase
// boundaries are canonical times (common/time_grid.h), equal to ContactPhases::StartTime.
// No evaluation function allocates.
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "vertebra/common/spatial.h"
#include "vertebra/common/status.h"
#include "vertebra/splines/contact_phases.h"
#include "vertebra/splines/hermite.h"

namespace vertebra {

// One weighted 3-vector inside a parameter block.
struct PhaseSplineTerm {
  int slot = 0;       // which of PhaseSplineSample::blocks (0 or 1)
  int offset = 0;     // first of the three components inside that block (0 or 3)
  double value = 0.0; // weight in x(t)
  double first = 0.0; // weight in dx/dt   [1/s]
  double second = 0.0;// weight in d2x/dt2 [1/s^2]
};

// Result of PhaseSpline::Locate: everything a residual needs about time t.
struct PhaseSplineSample {
  double t = 0.0;                 // clamped time [s]
  int phase = 0;                  // phase index in the ContactPhases
  bool contact = false;           // phase is a stance phase
  int num_blocks = 0;             // 0 (force in swing), 1 (foot in stance) or 2
  std::array<int, 2> blocks{{-1, -1}};  // indices into the spline's block list
  int num_terms = 0;              // 0 .. 4
  std::array<PhaseSplineTerm, 4> terms{};
};

struct PhaseSplineBlockInfo {
  int size = 0;          // 3 (stance foot position, linear force node) or 6 ([value (3), rate (3)])
  int phase = 0;         // phase the block belongs to
  double t_begin = 0.0;  // stance position block: its stance [t_begin, t_end];
  double t_end = 0.0;    // node block: its node time (t_begin == t_end)
};

class PhaseSpline {
 public:
  enum class Kind { kFootPosition, kContactForce };

  // Errors name the argument: invalid phases (see ContactPhases::Validate), pieces < 1.
  static Result<PhaseSpline> FootPosition(const ContactPhases& phases, int pieces_per_swing = 2);
  // Piecewise-linear contact force (the planner's): in each stance, nodes at both ends
  // and at every knot inside it, each a free 3-block [f (3)]; linear in between, so a
  // force inside a convex cone at the nodes stays inside it, and a sum of such forces
  // is linear on every piece of a cubic base spline with the same knots.
  static Result<PhaseSpline> LinearContactForce(const ContactPhases& phases, const std::vector<double>& knots);
  // Cubic Hermite contact force, `pieces_per_stance` equal pieces per stance (round 1's
  // parameterization; the planner uses LinearContactForce).
  static Result<PhaseSpline> ContactForce(const ContactPhases& phases, int pieces_per_stance = 3);

  Kind kind() const { return kind_; }
  const ContactPhases& phases() const { return phases_; }
  double total_duration() const { return total_; }

  // Parameter blocks, for adding to Ceres and for initial guesses.
  int num_blocks() const { return static_cast<int>(blocks_.size()); }
  const PhaseSplineBlockInfo& block_info(int i) const { return blocks_[i]; }
  double* block(int i) { return params_.data() + offsets_[i]; }
  const double* block(int i) const { return params_.data() + offsets_[i]; }
  int num_parameters() const { return static_cast<int>(params_.size()); }

  // Initial guess: every value = `value`, every rate = 0.
  void SetConstant(const Vec3& value);
  // Initial guess from a trajectory: f(t, &value, &rate). A node block takes (value, rate)
  // at its node time; a stance position block takes the value at its stance's midpoint.
  void SetFromFunction(const std::function<void(double t, Vec3* value, Vec3* rate)>& f);

  // Blocks and weights at time t. No allocation.
  PhaseSplineSample Locate(double t, Side side = Side::kAfter) const;

  // x(t), dx/dt, d2x/dt2 from the spline's own parameters; any output may be null.
  void Evaluate(double t, Vec3* x, Vec3* xd, Vec3* xdd, Side side = Side::kAfter) const;

  // The same from raw blocks: blocks[j] is the parameter array of sample.blocks[j]
  // (e.g. the pointers Ceres hands to a residual). Any output may be null.
  static void EvaluateFromBlocks(const PhaseSplineSample& sample, const double* const* blocks,
                                 Vec3* x, Vec3* xd, Vec3* xdd);

 private:
  // How a piece end node reads its value and rate.
  struct NodeRef {
    int block = -1;
    int rate_offset = -1;  // -1: rate is zero (stance endpoint); else 3
  };
  enum class PieceType { kConstant, kHermite, kLinear, kZero };
  struct Piece {
    double dt = 0.0;
    int phase = 0;
    PieceType type = PieceType::kZero;
    NodeRef a, b;  // start and end node (kConstant: a only)
  };

  PhaseSpline(Kind kind, const ContactPhases& phases) : kind_(kind), phases_(phases) {}
  int AddBlock(int size, int phase, double t_begin, double t_end);
  void AddPiece(double t_begin, double t_end, int phase, PieceType type, NodeRef a, NodeRef b);
  void Finish();

  Kind kind_;
  ContactPhases phases_;
  double total_ = 0.0;
  std::vector<PhaseSplineBlockInfo> blocks_;
  std::vector<int> offsets_;         // start of block i in params_
  std::vector<double> params_;
  std::vector<Piece> pieces_;
  std::vector<double> piece_start_;  // [s], increasing, piece_start_[0] = 0
};

}  // namespace vertebra
