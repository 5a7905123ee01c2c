// Plan -> joint trajectory on a real plan: rates against finite differences
// of the IK positions, finiteness and summary, the massless-leg CD == TRBD
// check and the quasi-static torques against virtual work.
#include "vertebra/ik/plan_to_joints.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "support/plan_fixture.h"
#include "vertebra/model/kinematics.h"
#include "vertebra/model/tree_kinematics.h"
#include "vertebra/io/trajectory_csv.h"

namespace vertebra {
namespace {

using testing_support::BoundPlan;
using testing_support::SpotArticulated;

// Joint positions at time t from the converter.
Eigen::VectorXd PositionsAt(JointTrajectoryConverter* conv, const Trajectory& tr, double t,
                            JointSample* js) {
  TrajectorySample s;
  tr.Sample(t, &s);
  EXPECT_TRUE(conv->Calc(s, js).ok());
  return js->q;
}

// Distance [s] from t to the nearest contact switch of any foot.
double DistanceToSwitch(const Trajectory& tr, double t) {
  double d = std::numeric_limits<double>::infinity();
  for (int f = 0; f < kNumFeet; ++f) {
    const auto& durations = tr.phases(f).durations;
    double acc = 0.0;
    for (double dur : durations) {
      acc += dur;
      d = std::min(d, std::abs(t - acc));
    }
  }
  return d;
}

TEST(PlanToJointsTest, RatesMatchFiniteDifferencesOfPositions) {
  const PlanJobResult* job = BoundPlan();
  ASSERT_NE(job, nullptr);
  const Trajectory& tr = job->problem->trajectory();
  auto conv = JointTrajectoryConverter::Create(SpotArticulated());
  ASSERT_TRUE(conv.ok()) << conv.status().message();
  JointSample js = conv->MakeSample(), jp = conv->MakeSample(), jm = conv->MakeSample();
  const double h = 2e-5;
  double max_qd = 0, max_qdd = 0, max_qd_scale = 0;
  int n = 0, skipped = 0;
  for (double t = 0.013; t < tr.duration() - 0.01; t += 0.01) {
    // Away from spline nodes (0.1 s: base/torso accelerations jump) and switches.
    const double node = std::abs(t / 0.1 - std::round(t / 0.1)) * 0.1;
    if (node < 3 * h || DistanceToSwitch(tr, t) < 3 * h) {
      ++skipped;
      continue;
    }
    TrajectorySample s;
    tr.Sample(t, &s);
    ASSERT_TRUE(conv->Calc(s, &js).ok());
    bool singular = false, flagged = false;
    for (int f = 0; f < kNumFeet; ++f) {
      singular |= js.rates[f].dls.sigma_min < conv->ik().leg_rates(f).options().epsilon;
      flagged |= !js.ik[f].reached();
    }
    if (singular || flagged) {
      ++skipped;
      continue;
    }
    const Eigen::VectorXd q0 = js.q, qd = js.qd, qdd = js.qdd;
    const Eigen::VectorXd qp = PositionsAt(&*conv, tr, t + h, &jp);
    const Eigen::VectorXd qm = PositionsAt(&*conv, tr, t - h, &jm);
    const Eigen::VectorXd qd_fd = (qp - qm) / (2 * h);
    const Eigen::VectorXd qdd_fd = (qp - 2 * q0 + qm) / (h * h);
    max_qd = std::max(max_qd, (qd - qd_fd).cwiseAbs().maxCoeff());
    max_qdd = std::max(max_qdd, (qdd - qdd_fd).cwiseAbs().maxCoeff());
    max_qd_scale = std::max(max_qd_scale, qd.cwiseAbs().maxCoeff());
    ++n;
  }
  std::printf("IK rates vs FD of IK positions, %d samples (%d skipped): max |qd - fd| %.2e rad/s "
              "(max |qd| %.2f), max |qdd - fd| %.2e rad/s^2\n",
              n, skipped, max_qd, max_qd_scale, max_qdd);
  EXPECT_GT(n, 100);
  EXPECT_LT(max_qd, 1e-5);
  EXPECT_LT(max_qdd, 1e-2);
}

TEST(PlanToJointsTest, ConversionIsFiniteWithSummary) {
  const PlanJobResult* job = BoundPlan();
  ASSERT_NE(job, nullptr);
  PlanToJointsOptions opt;
  opt.rate_hz = 500;
  auto jt = PlanToJoints(SpotArticulated(), job->problem->trajectory(), opt);
  ASSERT_TRUE(jt.ok()) << jt.status().message();
  EXPECT_EQ(jt->num_samples(), 1001);
  EXPECT_EQ(jt->t.back(), job->problem->trajectory().duration());
  EXPECT_TRUE(jt->q.allFinite());
  EXPECT_TRUE(jt->qd.allFinite());
  EXPECT_TRUE(jt->qdd.allFinite());
  EXPECT_TRUE(jt->tau.allFinite());
  const nlohmann::json& s = jt->summary;
  for (const char* k : {"max_joint_velocity", "position_limits", "velocity_limits", "singular",
                        "torque", "ik", "model_accuracy"})
    EXPECT_TRUE(s.contains(k)) << k;
  EXPECT_EQ(s["joints"].size(), 14u);
  // joint_limits: the worst full-body torque ratio, recomputed here from jt->tau.
  {
    const RobotModelPtr m = SpotArticulated();
    ASSERT_TRUE(s.contains("joint_limits"));
    const nlohmann::json& b = s["joint_limits"];
    double worst = 0.0;
    int worst_j = -1, worst_k = -1, exceeded = 0;
    for (int j = 0; j < m->num_joints(); ++j)
      for (int k = 0; k < jt->num_samples(); ++k) {
        const double r = std::abs(jt->tau(j, k)) / m->joint(j).limits.effort;
        exceeded += r > 1.0;
        if (r > worst) worst = r, worst_j = j, worst_k = k;
      }
    ASSERT_GE(worst_j, 0);
    EXPECT_EQ(b["torque"]["joint"], m->joint(worst_j).name);
    EXPECT_EQ(b["torque"]["t"].get<double>(), jt->t[worst_k]);
    EXPECT_DOUBLE_EQ(b["torque"]["ratio"].get<double>(), worst);
    EXPECT_EQ(b["torque"]["exceeded_samples"].get<int>(), exceeded);
    EXPECT_EQ(b["torque"]["limit"].get<double>(), m->joint(worst_j).limits.effort);
    // Torso joints get a torque (the spine carries the segments and the legs).
    for (int j = 0; j < m->num_torso_joints(); ++j) EXPECT_GT(jt->tau.row(j).cwiseAbs().maxCoeff(), 1.0);
    const JointLimitVerdict v = JointLimitVerdictOf(s);
    EXPECT_EQ(v.within, v.message.empty());
    if (exceeded > 0) {
      EXPECT_FALSE(v.within);
      EXPECT_NE(v.message.find("joint limit exceeded: "), std::string::npos) << v.message;
    }
    std::printf("joint_limits: %s\n", b.dump().c_str());
  }
  EXPECT_EQ(s["model_accuracy"]["at_collocation"]["count"].get<int>(), 21);
  EXPECT_EQ(s["model_accuracy"]["between"]["count"].get<int>(), 1001 - 21);
  std::printf("summary: %s\n", s["model_accuracy"].dump().c_str());
  std::printf("max joint velocity %s, torque worst ratio %.3f, singular samples %d\n",
              s["max_joint_velocity"]["overall"].dump().c_str(),
              s["torque"]["worst_ratio"].get<double>(), s["singular"]["samples"].get<int>());

  // The same plan through trajectory.csv gives the same joints.
  const std::string dir = ::testing::TempDir() + "/plan_to_joints_test";
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(WriteTrajectoryCsv(dir + "/trajectory.csv", job->problem->trajectory(),
                                 {"torso_hind_pitch", "torso_front_pitch"}, 500)
                  .ok());
  auto table = ReadCsv(dir + "/trajectory.csv");
  ASSERT_TRUE(table.ok());
  auto samples = SamplesFromCsv(*table, *SpotArticulated());
  ASSERT_TRUE(samples.ok()) << samples.status().message();
  auto jt2 = SamplesToJoints(SpotArticulated(), *samples, opt);
  ASSERT_TRUE(jt2.ok());
  ASSERT_EQ(jt2->num_samples(), jt->num_samples());
  EXPECT_LT((jt2->q - jt->q).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((jt2->qdd - jt->qdd).cwiseAbs().maxCoeff(), 1e-9);
  ASSERT_TRUE(WriteJointsCsv(dir + "/joints.csv", *jt).ok());
  auto joints = ReadCsv(dir + "/joints.csv");
  ASSERT_TRUE(joints.ok()) << joints.status().message();
  EXPECT_EQ(joints->num_rows(), 1001);
  EXPECT_EQ(joints->num_columns(), 1 + 4 * 14 + 4);  // q, d_, dd_, tau_ (every joint), contacts
  auto col = joints->Column("dd_lf_kfe");
  ASSERT_TRUE(col.ok());
  EXPECT_EQ((*col)[500], jt->qdd(SpotArticulated()->FindJoint("lf_kfe"), 500));
}

// The conversion splits the samples into fixed chunks: one thread and three
// threads give the same joints and the same summary, bit for bit.
TEST(PlanToJointsTest, ThreadCountDoesNotChangeTheResult) {
  const PlanJobResult* job = BoundPlan();
  ASSERT_NE(job, nullptr);
  PlanToJointsOptions opt;
  opt.rate_hz = 1000;
  opt.threads = 1;
  auto one = PlanToJoints(SpotArticulated(), job->problem->trajectory(), opt);
  opt.threads = 3;
  auto three = PlanToJoints(SpotArticulated(), job->problem->trajectory(), opt);
  ASSERT_TRUE(one.ok() && three.ok());
  ASSERT_GT(one->num_samples(), 1000);  // several chunks
  EXPECT_EQ(one->q, three->q);
  EXPECT_EQ(one->qd, three->qd);
  EXPECT_EQ(one->qdd, three->qdd);
  EXPECT_EQ(one->tau, three->tau);
  EXPECT_EQ(one->summary.dump(), three->summary.dump());
  // The statistics cover every sample once.
  EXPECT_EQ(one->summary["model_accuracy"]["between"]["count"].get<int>() +
                one->summary["model_accuracy"]["at_collocation"]["count"].get<int>(),
            one->num_samples());
}

// trajectory.csv rows resampled (quintic Hermite) at a higher rate agree with
// the plan sampled at that rate, keep the rows exactly, and keep position,
// rate and acceleration consistent.
TEST(PlanToJointsTest, ResampledCsvMatchesThePlan) {
  const PlanJobResult* job = BoundPlan();
  ASSERT_NE(job, nullptr);
  const Trajectory& tr = job->problem->trajectory();
  const std::string dir = ::testing::TempDir() + "/resample_test";
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(WriteTrajectoryCsv(dir + "/trajectory.csv", tr,
                                 {"torso_hind_pitch", "torso_front_pitch"}, 200).ok());
  auto table = ReadCsv(dir + "/trajectory.csv");
  ASSERT_TRUE(table.ok());
  auto rows = SamplesFromCsv(*table, *SpotArticulated());
  ASSERT_TRUE(rows.ok());
  auto fine = ResampleSamples(*rows, 1000.0);
  ASSERT_TRUE(fine.ok()) << fine.status().message();
  ASSERT_EQ(fine->size(), OutputSampleTimes(tr.duration(), 1000.0).size());
  double max_p = 0.0, max_theta = 0.0, max_q = 0.0;
  TrajectorySample s;
  for (size_t k = 0; k < fine->size(); ++k) {
    const TrajectorySample& o = (*fine)[k];
    tr.Sample(o.t, &s);
    max_theta = std::max(max_theta, (o.theta - s.theta).norm());
    max_q = std::max(max_q, (o.q - s.q).lpNorm<Eigen::Infinity>());
    for (int f = 0; f < kNumFeet; ++f) max_p = std::max(max_p, (o.p[f] - s.p[f]).norm());
    if (k % 5 == 0) {  // a CSV row (200 Hz): reproduced exactly
      const TrajectorySample& row = (*rows)[k / 5];
      EXPECT_EQ(o.t, row.t);
      EXPECT_EQ(o.r, row.r);
      EXPECT_EQ(o.p[2], row.p[2]);
    }
  }
  std::printf("[ measured ] 200 Hz CSV -> 1 kHz vs plan: feet %.2e m, euler %.2e rad, torso %.2e rad\n",
              max_p, max_theta, max_q);
  // Feet: the quintic through 200 Hz rows cannot follow the swing foot's acceleration
  // jump at lift-off and touch-down between two rows (0.14 mm measured on the default bound).
  EXPECT_LT(max_p, 3e-4);
  EXPECT_LT(max_theta, 1e-4);
  EXPECT_LT(max_q, 1e-4);
  // Rates and accelerations are those of the interpolated positions.
  double max_vel_err = 0.0;
  for (size_t k = 1; k + 1 < fine->size(); ++k) {
    const double h = 1e-3;
    if ((k % 5) == 0) continue;  // central difference across a row mixes two polynomials
    const Vec3 fd = ((*fine)[k + 1].r - (*fine)[k - 1].r) / (2 * h);
    if ((k + 1) % 5 == 0 || (k - 1) % 5 == 0) continue;
    max_vel_err = std::max(max_vel_err, (fd - (*fine)[k].r_d).norm());
  }
  EXPECT_LT(max_vel_err, 1e-3);
  EXPECT_FALSE(ResampleSamples(*rows, -1.0).ok());
  EXPECT_FALSE(ResampleSamples({}, 100.0).ok());
}

TEST(PlanToJointsTest, MasslessLegsCdEqualsTrbd) {
  const PlanJobResult* job = BoundPlan();
  ASSERT_NE(job, nullptr);
  RobotModelPtr massless =
      testing_support::LoadTestRobot(std::string(VERTEBRA_TEST_DATA_DIR) + "/ik/spot_massless_legs.yaml");
  ASSERT_NE(massless, nullptr);
  // Only the three torso segments keep their mass.
  ASSERT_LT(std::abs(massless->total_mass() - (8.961818182 + 2 * 11.94909091)), 1e-6);
  PlanToJointsOptions opt;
  opt.rate_hz = 200;
  auto jt = PlanToJoints(massless, job->problem->trajectory(), opt);
  ASSERT_TRUE(jt.ok()) << jt.status().message();
  const nlohmann::json& a = jt->summary["model_accuracy"];
  double worst = 0;
  for (const char* where : {"at_collocation", "between"})
    for (const char* k : {"linear_max", "angular_max"})
      worst = std::max(worst, a[where]["cd_vs_trbd"][k].get<double>());
  std::printf("massless legs: max |CD - TRBD| base acceleration %.3e\n", worst);
  EXPECT_LT(worst, 1e-9);
  // Massless legs: the full-body inverse dynamics leg torques are the
  // quasi-static ones, -J^T f (no leg inertia), at every sample.
  double worst_tau = 0.0, largest = 0.0;
  for (int j = massless->num_torso_joints(); j < massless->num_joints(); ++j)
    for (int k = 0; k < jt->num_samples(); ++k) {
      worst_tau = std::max(worst_tau, std::abs(jt->tau(j, k) - jt->tau_qs(j, k)));
      largest = std::max(largest, std::abs(jt->tau_qs(j, k)));
    }
  std::printf("massless legs: max |tau_full_body - tau_quasi_static| %.3e N m (largest %.1f N m)\n", worst_tau,
              largest);
  EXPECT_LT(worst_tau, 1e-9 * std::max(1.0, largest));
  EXPECT_GT(largest, 10.0);
  // The shipped robot's legs have mass: there CD and TRBD differ.
  auto jt_real = PlanToJoints(SpotArticulated(), job->problem->trajectory(), opt);
  ASSERT_TRUE(jt_real.ok());
  EXPECT_GT(jt_real->summary["model_accuracy"]["between"]["cd_vs_trbd"]["linear_max"].get<double>(),
            1e-3);
}

TEST(PlanToJointsTest, TorqueMatchesVirtualWork) {
  const PlanJobResult* job = BoundPlan();
  ASSERT_NE(job, nullptr);
  const RobotModelPtr model = SpotArticulated();
  auto conv = JointTrajectoryConverter::Create(model);
  ASSERT_TRUE(conv.ok());
  const Trajectory& tr = job->problem->trajectory();
  int checked = 0;
  double worst = 0;
  KinematicsData kin(*model);
  for (double t = 0.05; t < tr.duration(); t += 0.1) {
    TrajectorySample s;
    tr.Sample(t, &s);
    JointSample js = conv->MakeSample();
    ASSERT_TRUE(conv->Calc(s, &js).ok());
    for (int f = 0; f < kNumFeet; ++f) {
      if (!s.contact[f] || s.f[f].norm() < 1.0) continue;
      // tau . dq = -f . dp for a small leg-joint motion dq (base and torso fixed).
      const std::vector<int>& idx = model->leg(f).joints;
      Eigen::VectorXd dq = Eigen::VectorXd::Zero(model->num_joints());
      for (size_t k = 0; k < idx.size(); ++k) dq[idx[k]] = 1e-6 * (1.0 + 0.7 * k) * (k % 2 ? -1 : 1);
      CalcForwardKinematics(*model, s.theta, s.r, js.q + dq, &kin);
      const Vec3 pp = FootPosition(*model, kin, f);
      CalcForwardKinematics(*model, s.theta, s.r, js.q - dq, &kin);
      const Vec3 pm = FootPosition(*model, kin, f);
      const double work_tau = js.tau_qs.dot(2 * dq);  // only leg f's entries of dq are nonzero
      const double work_f = -s.f[f].dot(pp - pm);
      const double scale = s.f[f].norm() * 2e-6;
      worst = std::max(worst, std::abs(work_tau - work_f) / scale);
      ++checked;
    }
  }
  std::printf("virtual work: %d stance checks, worst |tau.dq + f.dp| / (|f| |dq|) = %.2e\n",
              checked, worst);
  EXPECT_GT(checked, 10);
  EXPECT_LT(worst, 1e-6);
}

// The full-body inverse dynamics of the converter against the CD base
// acceleration (SolveBaseAcceleration on the full tree, dynamics_residual.h, a
// separate code path with its own force and gravity handling): the base
// residual is linear in the base acceleration and zero at the CD one, so
// F_0 = I_c (A_plan - A_cd) with I_c the whole tree's composite inertia in B.
TEST(PlanToJointsTest, FullBodyBaseResidualMatchesTheCdBaseAcceleration) {
  const PlanJobResult* job = BoundPlan();
  ASSERT_NE(job, nullptr);
  const RobotModelPtr model = SpotArticulated();
  auto conv = JointTrajectoryConverter::Create(model);
  ASSERT_TRUE(conv.ok());
  const Trajectory& tr = job->problem->trajectory();
  TreeData td(model->full_tree());
  double worst = 0.0, largest = 0.0;
  int n = 0;
  for (double t = 0.0; t <= tr.duration(); t += 0.037) {
    TrajectorySample s;
    tr.Sample(t, &s);
    JointSample js = conv->MakeSample();
    ASSERT_TRUE(conv->Calc(s, &js).ok());
    const Vec6 a_plan = JointTrajectoryConverter::PlanBaseAcceleration(s);
    const Vec6 a_cd = conv->CdBaseAcceleration(s, js);
    CalcTreePositions(model->full_tree(), js.q, &td);
    const Vec6 expected = td.I_sub[0] * (a_plan - a_cd);
    worst = std::max(worst, (js.base_residual - expected).norm());
    largest = std::max(largest, js.base_residual.norm());
    ++n;
  }
  std::printf("base residual vs I_c (A_plan - A_cd): %d samples, worst %.3e (largest residual %.1f)\n", n, worst,
              largest);
  EXPECT_GT(largest, 1.0);
  EXPECT_LT(worst, 1e-8 * std::max(1.0, largest));
}

}  // namespace
}  // namespace vertebra
