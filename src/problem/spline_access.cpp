#include "vertebra/problem/spline_access.h"

#include <algorithm>

namespace vertebra {

int ParameterList::Add(double* block, int size) {
  for (int i = 0; i < static_cast<int>(blocks_.size()); ++i)
    if (blocks_[i] == block) return i;
  blocks_.push_back(block);
  sizes_.push_back(size);
  return static_cast<int>(blocks_.size()) - 1;
}

NodeSample NodeSample::Make(NodeSpline& spline, double t, ParameterList* params, Side side) {
  NodeSample s;
  s.loc = spline.Locate(t, side);
  s.dim = spline.dim();
  s.index_a = params->Add(spline.node_block(s.loc.piece), spline.block_size());
  s.index_b = params->Add(spline.node_block(s.loc.piece + 1), spline.block_size());
  return s;
}

void NodeSample::Eval(double const* const* p, double* x, double* xd, double* xdd) const {
  const double* a = p[index_a];
  const double* b = p[index_b];
  const auto& w = loc.basis;
  for (int i = 0; i < dim; ++i) {
    const double x0 = a[i], v0 = a[dim + i], x1 = b[i], v1 = b[dim + i];
    if (x) x[i] = w.value[0] * x0 + w.value[1] * v0 + w.value[2] * x1 + w.value[3] * v1;
    if (xd) xd[i] = w.first[0] * x0 + w.first[1] * v0 + w.first[2] * x1 + w.first[3] * v1;
    if (xdd) xdd[i] = w.second[0] * x0 + w.second[1] * v0 + w.second[2] * x1 + w.second[3] * v1;
  }
}

PhaseSample PhaseSample::Make(PhaseSpline& spline, double t, ParameterList* params, Side side) {
  PhaseSample s;
  s.sample = spline.Locate(t, side);
  for (int j = 0; j < s.sample.num_blocks; ++j) {
    const int b = s.sample.blocks[j];
    s.index[j] = params->Add(spline.block(b), spline.block_info(b).size);
    s.block_size[j] = spline.block_info(b).size;
  }
  return s;
}

void PhaseSample::Eval(double const* const* p, Vec3* x, Vec3* xd, Vec3* xdd) const {
  const double* blocks[2] = {nullptr, nullptr};
  for (int j = 0; j < sample.num_blocks; ++j) blocks[j] = p[index[j]];
  PhaseSpline::EvaluateFromBlocks(sample, blocks, x, xd, xdd);
}

namespace {

// J[:, col0 .. col0+dim) += wx * dc_dx + wd * dc_dxd + wdd * dc_dxdd.
void AddWeighted(int rows, int dim, int block_size, int col0, double wx, double wd, double wdd,
                 const double* dc_dx, const double* dc_dxd, const double* dc_dxdd, double* J) {
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < dim; ++c) {
      double v = 0.0;
      if (dc_dx) v += wx * dc_dx[r * dim + c];
      if (dc_dxd) v += wd * dc_dxd[r * dim + c];
      if (dc_dxdd) v += wdd * dc_dxdd[r * dim + c];
      J[r * block_size + col0 + c] += v;
    }
}

}  // namespace

void AddNodeJacobian(const NodeSample& s, int rows, const double* dc_dx, const double* dc_dxd,
                     const double* dc_dxdd, double** jacobians) {
  if (jacobians == nullptr) return;
  const auto& w = s.loc.basis;
  const int bs = 2 * s.dim;
  if (double* Ja = jacobians[s.index_a]) {
    AddWeighted(rows, s.dim, bs, 0, w.value[0], w.first[0], w.second[0], dc_dx, dc_dxd, dc_dxdd, Ja);
    AddWeighted(rows, s.dim, bs, s.dim, w.value[1], w.first[1], w.second[1], dc_dx, dc_dxd, dc_dxdd, Ja);
  }
  if (double* Jb = jacobians[s.index_b]) {
    AddWeighted(rows, s.dim, bs, 0, w.value[2], w.first[2], w.second[2], dc_dx, dc_dxd, dc_dxdd, Jb);
    AddWeighted(rows, s.dim, bs, s.dim, w.value[3], w.first[3], w.second[3], dc_dx, dc_dxd, dc_dxdd, Jb);
  }
}

void AddPhaseJacobian(const PhaseSample& s, int rows, const double* dc_dx, const double* dc_dxd,
                      const double* dc_dxdd, double** jacobians) {
  if (jacobians == nullptr) return;
  for (int k = 0; k < s.sample.num_terms; ++k) {
    const PhaseSplineTerm& term = s.sample.terms[k];
    double* J = jacobians[s.index[term.slot]];
    if (J == nullptr) continue;
    const int block_size = s.block_size[term.slot];
    AddWeighted(rows, 3, block_size, term.offset, term.value, term.first, term.second, dc_dx, dc_dxd,
                dc_dxdd, J);
  }
}

void ZeroJacobians(int rows, const std::vector<int>& sizes, double** jacobians) {
  if (jacobians == nullptr) return;
  for (std::size_t i = 0; i < sizes.size(); ++i)
    if (jacobians[i]) std::fill(jacobians[i], jacobians[i] + rows * sizes[i], 0.0);
}

}  // namespace vertebra
