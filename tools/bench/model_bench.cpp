// Micro-benchmarks of the dynamics residual g_d (TRBD and CD trees) and the
// centroidal momentum matrix, on spot_articulated at a random state with a
// reused workspace (the solver's pattern: construct once, evaluate often).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <random>

#include <benchmark/benchmark.h>

#include "vertebra/common/euler.h"
#include "vertebra/model/centroidal_momentum.h"
#include "vertebra/model/dynamics_residual.h"
#include "vertebra/model/robot_model.h"
#include "vertebra/model/tree_kinematics.h"

namespace vertebra {
namespace {

// Repetition minimum next to Google Benchmark's mean/median/stddev: on a
// shared machine the minimum is the least disturbed estimate.
double Min(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }
#define VERTEBRA_BENCHMARK(fn) BENCHMARK(fn)->ComputeStatistics("min", Min)

const RobotModel& Spot() {
  static const RobotModelPtr model = [] {
    auto r = LoadRobot("spot_articulated");
    if (!r.ok()) {
      std::fprintf(stderr, "vertebra-bench: %s\n", r.status().message().c_str());
      std::exit(1);
    }
    return *r;
  }();
  return *model;
}

// A random state for `tree`, joint positions near the robot's nominal.
struct State {
  explicit State(const RigidBodyTree& tree, const RobotModel& model, unsigned seed = 1)
      : q(tree.num_joints()), qd(tree.num_joints()), qdd(tree.num_joints()) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    auto v3 = [&](double s) { return Vec3(s * u(rng), s * u(rng), s * u(rng)); };
    in.theta = Vec3(0.3 * u(rng), 0.3 * u(rng), 3.0 * u(rng));
    in.theta_d = v3(1.0);
    in.theta_dd = v3(5.0);
    in.r = Vec3(0.0, 0.0, 0.5) + v3(0.1);
    in.r_d = v3(1.0);
    in.r_dd = v3(3.0);
    for (int j = 0; j < tree.num_joints(); ++j) {
      q[j] = model.nominal_joint_positions()[j] + 0.2 * u(rng);
      qd[j] = 2.0 * u(rng);
      qdd[j] = 10.0 * u(rng);
    }
    in.q = q.data();
    in.q_d = qd.data();
    in.q_dd = qdd.data();
    for (int i = 0; i < kMaxFeet; ++i) {
      in.p[i] = Vec3((i < 2 ? 0.4 : -0.4), (i % 2 ? -0.17 : 0.17), 0.0) + v3(0.05);
      in.f[i] = Vec3(0.0, 0.0, 120.0) + v3(20.0);
    }
  }
  Eigen::VectorXd q, qd, qdd;
  DynamicsInput in;
};

// g_d (Eq. 4-8) with its full Jacobian on `tree`, one state.
void ResidualWithJacobian(benchmark::State& st, const RigidBodyTree& tree) {
  State s(tree, Spot());
  DynamicsData data(tree);
  DynamicsJacobians jac(tree.num_joints());
  for (auto _ : st) {
    Vec6 g = CalcDynamicsResidual(tree, s.in, &data, &jac);
    benchmark::DoNotOptimize(g);
    benchmark::DoNotOptimize(jac.d_q.data());
    benchmark::ClobberMemory();
  }
  st.counters["joints"] = tree.num_joints();
}

void BM_TrbdResidualWithJacobian(benchmark::State& st) { ResidualWithJacobian(st, Spot().trbd_tree()); }
VERTEBRA_BENCHMARK(BM_TrbdResidualWithJacobian);

void BM_TrbdResidualOnly(benchmark::State& st) {
  const RigidBodyTree& tree = Spot().trbd_tree();
  State s(tree, Spot());
  DynamicsData data(tree);
  for (auto _ : st) {
    Vec6 g = CalcDynamicsResidual(tree, s.in, &data, nullptr);
    benchmark::DoNotOptimize(g);
    benchmark::ClobberMemory();
  }
  st.counters["joints"] = tree.num_joints();
}
VERTEBRA_BENCHMARK(BM_TrbdResidualOnly);

// A_G and dA_G on the full tree: positions, velocities, then the matrix.
void BM_CdMomentumMatrix(benchmark::State& st) {
  const RigidBodyTree& tree = Spot().full_tree();
  State s(tree, Spot());
  TreeData data(tree);
  const Mat3 R = RotationFromEulerZyx(s.in.theta);
  const Vec3 w = EulerRateToOmegaBody(s.in.theta) * s.in.theta_d;
  Eigen::MatrixXd A(6, tree.nv()), Ad(6, tree.nv());
  for (auto _ : st) {
    CalcTreePositions(tree, s.q, &data);
    CalcTreeVelocities(tree, s.qd, &data);
    CalcCentroidalMomentumMatrix(tree, &data, R, w, A, Ad);
    benchmark::DoNotOptimize(A.data());
    benchmark::DoNotOptimize(Ad.data());
    benchmark::ClobberMemory();
  }
  st.counters["joints"] = tree.num_joints();
}
VERTEBRA_BENCHMARK(BM_CdMomentumMatrix);

void BM_CdResidualWithJacobian(benchmark::State& st) { ResidualWithJacobian(st, Spot().full_tree()); }
VERTEBRA_BENCHMARK(BM_CdResidualWithJacobian);

}  // namespace
}  // namespace vertebra
