// Plans that hold between collocation points, checked from the output files.
//
// Each plan is solved through RunPlanJob (vertebra-solve's path), written to a
// temporary folder with trajectory.csv at 1 kHz, and the files are checked by
// code that shares nothing with the solver's evaluation:
//  - dynamics from the CSV columns with the full-body centroidal dynamics (CD,
//    centroidal_momentum.h on the full tree, legs locked at nominal), not the
//    TRBD residual the solver uses: h_G' = A_G a + Ad_G v must equal the
//    external wrench about the CoM (gravity and the CSV forces at the CSV feet);
//    the error in base-acceleration units, e = (A_G base columns)^-1 (h_G' - w),
//    must stay within the dense tolerances (0.5 m/s^2, 1 rad/s^2) at every row,
//    which at 1 kHz includes the rows on both sides of every knot and switch;
//  - the force of every foot is exactly zero at each of its touch-downs and
//    lift-offs, in plan.json (both one-sided limits) and in trajectory.csv.
// A problem that cannot be made densely feasible within its refinement limit
// exits 3 and names the family.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>

#include <gtest/gtest.h>

#include "vertebra/common/euler.h"
#include "vertebra/model/centroidal_momentum.h"
#include "vertebra/model/tree_kinematics.h"
#include "vertebra/io/plan_io.h"
#include "vertebra/job/plan_job.h"
#include "vertebra/io/trajectory_csv.h"

namespace vertebra {
namespace {

namespace fs = std::filesystem;

struct PlanCase {
  const char* name;
  const char* robot;  // id or path below test/data
  const char* gait;
  double distance;
  bool rigid;
  int max_inner_iterations = 0;  // 0: the default (solver.max_inner_iterations)
};

std::string RobotArg(const PlanCase& c) {
  const std::string r = c.robot;
  return r.find(".yaml") != std::string::npos ? std::string(VERTEBRA_TEST_DATA_DIR) + "/" + r : r;
}

struct CdError {
  double lin_max = 0.0, ang_max = 0.0, lin_rms = 0.0, ang_rms = 0.0;
  double worst_t = 0.0;
  int rows = 0;
};

// CD dynamics error of every row of trajectory.csv.
CdError CheckCsvDynamics(const RobotModel& m, const CsvTable& csv, bool rigid) {
  auto col = [&](const std::string& name) {
    const auto it = std::find(csv.header.begin(), csv.header.end(), name);
    EXPECT_NE(it, csv.header.end()) << "missing column " << name;
    return static_cast<int>(it - csv.header.begin());
  };
  auto vec3 = [&](const std::vector<double>& row, const char* a, const char* b, const char* c) {
    return Vec3(row[col(a)], row[col(b)], row[col(c)]);
  };
  const RigidBodyTree& tree = m.full_tree();
  const int nt = rigid ? 0 : m.num_torso_joints();
  const int nv = tree.nv();
  TreeData d(tree);
  Eigen::MatrixXd A(6, nv), Ad(6, nv);
  CdError out;
  double sl = 0.0, sa = 0.0;
  for (const std::vector<double>& row : csv.rows) {
    const Vec3 r = vec3(row, "x", "y", "z");
    const Vec3 theta = vec3(row, "roll", "pitch", "yaw");
    const Vec3 v_I = vec3(row, "vx_I", "vy_I", "vz_I");
    const Vec3 a_I = vec3(row, "ax_I", "ay_I", "az_I");
    const Vec3 w_I = vec3(row, "wx_I", "wy_I", "wz_I");
    const Vec3 dw_I = vec3(row, "dwx_I", "dwy_I", "dwz_I");
    const Mat3 R = RotationFromEulerZyx(theta);
    Eigen::VectorXd q = m.nominal_joint_positions();
    Eigen::VectorXd v = Eigen::VectorXd::Zero(nv), a = Eigen::VectorXd::Zero(nv);
    const Vec3 w_B = R.transpose() * w_I, v_B = R.transpose() * v_I;
    v.head<3>() = w_B;
    v.segment<3>(3) = v_B;
    a.head<3>() = R.transpose() * dw_I;
    a.segment<3>(3) = R.transpose() * a_I - w_B.cross(v_B);
    for (int j = 0; j < nt; ++j) {
      const std::string name = m.joint(j).name;
      q[j] = row[col(name)];
      v[6 + j] = row[col("d_" + name)];
      a[6 + j] = row[col("dd_" + name)];
    }
    CalcTreePositions(tree, q, &d);
    CalcTreeVelocities(tree, v.tail(tree.num_joints()), &d);
    CalcCentroidalMomentumMatrix(tree, &d, R, w_B, A, Ad);
    const Vec6 hd = A * a + Ad * v;
    const Vec3 com = r + R * d.com_total;
    Vec6 wrench = Vec6::Zero();
    wrench.tail<3>() = Vec3(0.0, 0.0, -9.81) * m.total_mass();  // g_I = (0, 0, -9.81) m/s^2 (notation.md)
    for (const char* foot : {"LF", "RF", "LH", "RH"}) {
      const std::string f = foot;
      if (row[col(f + "_contact")] == 0.0) continue;
      const Vec3 p(row[col(f + "_x")], row[col(f + "_y")], row[col(f + "_z")]);
      const Vec3 force(row[col(f + "_fx")], row[col(f + "_fy")], row[col(f + "_fz")]);
      wrench.head<3>() += (p - com).cross(force);
      wrench.tail<3>() += force;
    }
    const Vec6 e = A.leftCols<6>().partialPivLu().solve(hd - wrench);
    const double ang = e.head<3>().norm(), lin = e.tail<3>().norm();
    if (lin / 0.5 + ang > out.lin_max / 0.5 + out.ang_max) out.worst_t = row[col("t")];
    out.ang_max = std::max(out.ang_max, ang);
    out.lin_max = std::max(out.lin_max, lin);
    sl += lin * lin;
    sa += ang * ang;
    ++out.rows;
  }
  out.lin_rms = std::sqrt(sl / std::max(1, out.rows));
  out.ang_rms = std::sqrt(sa / std::max(1, out.rows));
  return out;
}

class DenseConsistency : public ::testing::TestWithParam<PlanCase> {};

TEST_P(DenseConsistency, TrajectoryCsvHoldsTheDynamicsAndForcesVanishAtSwitches) {
  const PlanCase c = GetParam();
  ProblemConfig config;
  config.robot = RobotArg(c);
  config.gait = c.gait;
  config.distance = c.distance;
  config.rigid = c.rigid;
  config.output_rate = 1000.0;
  config.max_time = 600.0;  // consistency is checked here, not speed (vertebra-bench measures that)
  if (c.max_inner_iterations > 0) config.max_inner_iterations = c.max_inner_iterations;
  auto model = LoadRobot(config.robot);
  ASSERT_TRUE(model.ok()) << model.status().message();
  PlanJobOptions o;
  o.model = *model;
  PlanJobResult job = RunPlanJob(config, o);
  ASSERT_EQ(job.exit_code, kExitSuccess) << c.name << ": " << job.message;
  EXPECT_TRUE(job.report["dense"]["passed"].get<bool>());

  const fs::path dir = fs::temp_directory_path() / ("vertebra_dense_" + std::string(c.name) + "_" +
                                                    std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::remove_all(dir);
  ASSERT_TRUE(WritePlanOutputs(job, dir.string()).ok());
  auto csv = ReadCsv((dir / "trajectory.csv").string());
  ASSERT_TRUE(csv.ok()) << csv.status().message();
  ASSERT_EQ(csv->num_rows(), 3001);

  const CdError e = CheckCsvDynamics(**model, *csv, c.rigid);
  std::cout << c.name << ": CD dynamics error over " << e.rows << " rows at 1 kHz: linear max " << e.lin_max
            << " (RMS " << e.lin_rms << ") m/s^2, angular max " << e.ang_max << " (RMS " << e.ang_rms
            << ") rad/s^2, worst at t = " << e.worst_t << " s; solve " << job.solve.solve_time_s << " s, "
            << job.solve.outer_iterations << "/" << job.solve.inner_iterations << " iterations, "
            << job.refinements.size() << " refinements\n";
  RecordProperty("linear_max", std::to_string(e.lin_max));
  RecordProperty("angular_max", std::to_string(e.ang_max));
  EXPECT_LE(e.lin_max, config.dense_tol_dynamics_linear) << "worst at t = " << e.worst_t;
  EXPECT_LE(e.ang_max, config.dense_tol_dynamics_angular) << "worst at t = " << e.worst_t;

  // Zero force at every touch-down and lift-off, in plan.json and trajectory.csv.
  auto plan = ReadPlanJson((dir / "plan.json").string(), model->get());
  ASSERT_TRUE(plan.ok()) << plan.status().message();
  const Trajectory& tr = *plan->trajectory;
  const double T = tr.duration();
  int checked_rows = 0;
  for (int i = 0; i < kNumFeet; ++i) {
    const ContactPhases& ph = tr.phases(i);
    for (int k = 1; k < ph.num_phases(); ++k) {
      const double t = ph.StartTime(k);
      if (!(t > 0.0 && t < T)) continue;
      for (Side side : {Side::kBefore, Side::kAfter}) {
        Vec3 f;
        tr.force(i).Evaluate(t, &f, nullptr, nullptr, side);
        EXPECT_EQ(f.norm(), 0.0) << FootName(i) << " at the switch t = " << t;
      }
      const long row = std::lround(t * 1000.0);
      if (std::abs(row / 1000.0 - t) > 1e-12) continue;  // not on the 1 kHz grid
      const std::string name = FootName(i);
      for (const char* axis : {"_fx", "_fy", "_fz"}) {
        const auto it = std::find(csv->header.begin(), csv->header.end(), name + axis);
        ASSERT_NE(it, csv->header.end());
        EXPECT_EQ(csv->rows[row][it - csv->header.begin()], 0.0) << name << axis << " at t = " << t;
      }
      ++checked_rows;
    }
  }
  EXPECT_GT(checked_rows, 0) << "no switch fell on a CSV row: the CSV check would not run";
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    Plans, DenseConsistency,
    ::testing::Values(PlanCase{"default_bound", "spot_articulated", "bound", 2.5, false},
                      // With the joint-space families on (their default) the headline needs
                      // longer inner solves (measured, threads 1: 30 inner iterations per outer
                      // end infeasible after 40/1200 outer/inner with leg_joint_torque 1.09 N m
                      // left; 60 succeed in 11/437).
                      PlanCase{"headline_bound", "spot_articulated", "bound", 4.0, false, 60},
                      PlanCase{"rigid_trot", "spot_rigid", "trot", 2.0, false},
                      PlanCase{"anymal_c_trot", "anymal_c", "trot", 2.0, false},
                      PlanCase{"prismatic_bound", "robots/spot_prismatic.yaml", "bound", 2.5, false}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

// A dense tolerance no plan can meet: the solve succeeds at its points, the mesh is
// refined up to the limit, and the job exits 3 naming the family, its value and time.
TEST(DenseSuccess, UnreachableDenseToleranceExitsThreeNamingTheFamily) {
  ProblemConfig config;
  config.gait = "trot";
  config.distance = 0.5;
  config.duration = 1.5;
  config.dense_tol_dynamics_angular = 1e-9;
  config.max_refinements = 1;
  PlanJobResult job = RunPlanJob(config);
  EXPECT_EQ(job.exit_code, kExitInfeasible) << job.message;
  EXPECT_NE(job.message.find("dense check: dynamics_angular = "), std::string::npos) << job.message;
  EXPECT_NE(job.message.find(" at t = "), std::string::npos) << job.message;
  EXPECT_EQ(job.report["status"], "infeasible");
  EXPECT_FALSE(job.report["dense"]["passed"].get<bool>());
  EXPECT_EQ(job.report["refinement"]["rounds"], 1);
  ASSERT_TRUE(job.problem);  // the best plan is kept and written
}

}  // namespace
}  // namespace vertebra
