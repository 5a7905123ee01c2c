// Random states and a packed view of all inputs of g_d, for finite differences.
#pragma once

#include <random>
#include <vector>

#include <Eigen/Core>

#include "vertebra/model/dynamics_residual.h"
#include "random_tree.h"

namespace vertebra::testing {

// Packed inputs: theta, theta_d, theta_dd, r, r_d, r_dd (3 each), q, q_d, q_dd
// (n each), p (3 x 4), f (3 x 4).
struct PackedState {
  explicit PackedState(int num_q) : n(num_q), x(18 + 3 * num_q + 24) {}
  int n;
  Eigen::VectorXd x;
  int offset_q() const { return 18; }
  int size() const { return static_cast<int>(x.size()); }

  DynamicsInput Input() const {
    DynamicsInput in;
    in.theta = x.segment<3>(0);
    in.theta_d = x.segment<3>(3);
    in.theta_dd = x.segment<3>(6);
    in.r = x.segment<3>(9);
    in.r_d = x.segment<3>(12);
    in.r_dd = x.segment<3>(15);
    in.q = x.data() + 18;
    in.q_d = x.data() + 18 + n;
    in.q_dd = x.data() + 18 + 2 * n;
    for (int i = 0; i < 4; ++i) {
      in.p[i] = x.segment<3>(18 + 3 * n + 3 * i);
      in.f[i] = x.segment<3>(18 + 3 * n + 12 + 3 * i);
    }
    return in;
  }
};

inline PackedState RandomState(std::mt19937& rng, int n) {
  PackedState s(n);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < s.size(); ++i) s.x[i] = u(rng);
  s.x.segment<3>(0) = Vec3(0.6 * u(rng), 0.6 * u(rng), 3.0 * u(rng));  // stay away from pitch = pi/2
  for (int i = 0; i < 4; ++i) s.x.segment<3>(18 + 3 * n + 12 + 3 * i) *= 100.0;  // forces [N]
  return s;
}

// Analytic Jacobian of g_d packed like PackedState.
inline Eigen::MatrixXd PackJacobian(const DynamicsJacobians& J, int n) {
  Eigen::MatrixXd out(6, 18 + 3 * n + 24);
  out << J.d_theta, J.d_theta_d, J.d_theta_dd, J.d_r, J.d_r_d, J.d_r_dd, J.d_q, J.d_q_d, J.d_q_dd,
      J.d_p[0], J.d_p[1], J.d_p[2], J.d_p[3], J.d_f[0], J.d_f[1], J.d_f[2], J.d_f[3];
  return out;
}

struct BlockCheck {
  double worst = 0.0;  // worst per-block error ratio
  int worst_block = -1;
};

// Central differences of g_d; error per input block relative to
// max(1, ||block||_F).
inline BlockCheck CheckJacobian(const RigidBodyTree& tree, const PackedState& s,
                                const Eigen::MatrixXd& analytic, double h = 1e-6) {
  DynamicsData data(tree);
  const int n = s.n;
  Eigen::MatrixXd fd(6, s.size());
  for (int i = 0; i < s.size(); ++i) {
    PackedState a = s, b = s;
    a.x[i] += h;
    b.x[i] -= h;
    fd.col(i) = (CalcDynamicsResidual(tree, a.Input(), &data, nullptr) -
                 CalcDynamicsResidual(tree, b.Input(), &data, nullptr)) / (2 * h);
  }
  const std::vector<int> sizes = {3, 3, 3, 3, 3, 3, n, n, n, 3, 3, 3, 3, 3, 3, 3, 3};
  BlockCheck result;
  int col = 0;
  for (int b = 0; b < static_cast<int>(sizes.size()); ++b) {
    if (sizes[b] == 0) continue;
    const auto fdb = fd.middleCols(col, sizes[b]);
    const auto anb = analytic.middleCols(col, sizes[b]);
    const double err = (fdb - anb).norm() / std::max(1.0, fdb.norm());
    if (err > result.worst) {
      result.worst = err;
      result.worst_block = b;
    }
    col += sizes[b];
  }
  return result;
}

}  // namespace vertebra::testing
