// Test helper: compares analytic Jacobians of a function of several parameter blocks
// against central finite differences, block by block.
#pragma once

#include <algorithm>
#include <functional>
#include <vector>

#include <Eigen/Core>

namespace vertebra::test {

struct BlockJacobianCheck {
  double max_relative_error = 0.0;  // max over blocks of ||J_fd - J||_F / max(||J||_F, ||J_fd||_F)
  int worst_block = -1;
};

// `eval` returns y(current parameters); blocks[i] (size sizes[i]) is perturbed in place
// by +-h and restored. analytic[i] is dy/d block i (rows = y.size(), cols = sizes[i]).
// A block whose analytic and numeric Jacobians are both exactly zero has error 0.
inline BlockJacobianCheck CheckBlockJacobians(const std::function<Eigen::VectorXd()>& eval,
                                              const std::vector<double*>& blocks,
                                              const std::vector<int>& sizes,
                                              const std::vector<Eigen::MatrixXd>& analytic,
                                              double h = 1e-6) {
  BlockJacobianCheck result;
  const Eigen::Index m = eval().size();
  for (size_t i = 0; i < blocks.size(); ++i) {
    Eigen::MatrixXd J_fd(m, sizes[i]);
    for (int c = 0; c < sizes[i]; ++c) {
      const double saved = blocks[i][c];
      blocks[i][c] = saved + h;
      const Eigen::VectorXd yp = eval();
      blocks[i][c] = saved - h;
      const Eigen::VectorXd ym = eval();
      blocks[i][c] = saved;
      J_fd.col(c) = (yp - ym) / (2.0 * h);
    }
    const double scale = std::max(analytic[i].norm(), J_fd.norm());
    const double err = scale > 0.0 ? (J_fd - analytic[i]).norm() / scale : 0.0;
    if (err > result.max_relative_error || result.worst_block < 0) {
      result.max_relative_error = std::max(err, result.max_relative_error);
      result.worst_block = static_cast<int>(i);
    }
  }
  return result;
}

}  // namespace vertebra::test
