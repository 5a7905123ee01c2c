// How a residual reads spline quantities from the raw parameter blocks Ceres
// passes to it, and how it pushes derivatives back onto those blocks.
//
// A residual records, at construction, the location of its sample time in
// each spline (which blocks, which Hermite weights) and the index of each
// block in its own parameter list. At evaluation it reads values with Eval*
// and, given dc/dx, dc/dxd and dc/dxdd (row-major r x D), adds the chain rule
// into the requested Jacobians with Add*Jacobian. No allocation.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "vertebra/splines/node_spline.h"
#include "vertebra/splines/phase_spline.h"

namespace vertebra {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Collects the distinct parameter blocks of one residual.
class ParameterList {
 public:
  // Index of `block` in the list, adding it if new.
  int Add(double* block, int size);
  const std::vector<double*>& blocks() const { return blocks_; }
  const std::vector<int>& sizes() const { return sizes_; }
  int size() const { return static_cast<int>(blocks_.size()); }

 private:
  std::vector<double*> blocks_;
  std::vector<int> sizes_;
};

// A NodeSpline quantity at one time.
struct NodeSample {
  NodeSplineLocation loc;
  int dim = 0;
  int index_a = -1, index_b = -1;  // positions of the two node blocks in the ParameterList

  static NodeSample Make(NodeSpline& spline, double t, ParameterList* params, Side side = Side::kAfter);
  // x, xd, xdd (each of size dim) from the residual's parameters.
  void Eval(double const* const* parameters, double* x, double* xd, double* xdd) const;
};

// A PhaseSpline 3-vector at one time.
struct PhaseSample {
  PhaseSplineSample sample;
  std::array<int, 2> index{{-1, -1}};  // ParameterList positions of sample.blocks
  std::array<int, 2> block_size{{0, 0}};

  static PhaseSample Make(PhaseSpline& spline, double t, ParameterList* params, Side side = Side::kAfter);
  void Eval(double const* const* parameters, Vec3* x, Vec3* xd, Vec3* xdd) const;
};

// Adds d c / d(node blocks) for a NodeSample to jacobians (row-major, r rows).
// dc_dx, dc_dxd, dc_dxdd: r x dim maps (any may be null).
void AddNodeJacobian(const NodeSample& s, int rows, const double* dc_dx, const double* dc_dxd,
                     const double* dc_dxdd, double** jacobians);

// Adds d c / d(blocks) for a PhaseSample (dim 3).
void AddPhaseJacobian(const PhaseSample& s, int rows, const double* dc_dx, const double* dc_dxd,
                      const double* dc_dxdd, double** jacobians);

// Zeroes every requested Jacobian of a residual with `rows` rows.
void ZeroJacobians(int rows, const std::vector<int>& sizes, double** jacobians);

}  // namespace vertebra
