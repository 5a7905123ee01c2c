#include "vertebra/io/plan_io.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "model/robots.h"
#include "vertebra/common/euler.h"
#include "vertebra/io/trajectory_csv.h"

namespace vertebra {
namespace {

using json = nlohmann::json;

constexpr double kT = 1.7;  // [s], not a multiple of every rate used below

std::string TempPath(const std::string& name) { return ::testing::TempDir() + "plan_io_test_" + name; }

uint64_t Bits(double v) {
  uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

bool FileExists(const std::string& path) { return std::ifstream(path).good(); }

// Bound-like schedule: front pair and hind pair alternate; RH starts and ends in
// swing so the foot spline has free endpoint blocks at t = 0 and t = T.
std::array<ContactPhases, kNumFeet> BoundPhases() {
  std::array<ContactPhases, kNumFeet> p;
  p[kLF] = {true, {0.35, 0.25, 0.3, 0.25, 0.55}};
  p[kRF] = {true, {0.35, 0.25, 0.3, 0.25, 0.55}};
  p[kLH] = {true, {0.2, 0.3, 0.3, 0.25, 0.65}};
  p[kRH] = {false, {0.15, 0.4, 0.3, 0.5, 0.35}};
  return p;
}

// A trajectory whose every parameter is random (full 53-bit mantissas, mixed magnitudes).
std::unique_ptr<Trajectory> RandomTrajectory(int num_torso_joints, uint64_t seed) {
  TrajectoryLayout layout;
  layout.duration = kT;
  layout.base_node_dt = 0.1;
  layout.num_torso_joints = num_torso_joints;
  layout.swing_pieces = 2;
  layout.stance_force_pieces = 3;
  auto t = Trajectory::Create(layout, BoundPhases());
  EXPECT_TRUE(t.ok()) << t.status().message();
  std::unique_ptr<Trajectory> traj = std::move(t).value();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> e(-4, 3);
  auto fill = [&](double* p, int n) {
    for (int i = 0; i < n; ++i) p[i] = u(rng) * std::pow(10.0, e(rng));
  };
  auto fill_nodes = [&](NodeSpline& s) {
    for (int k = 0; k < s.num_nodes(); ++k) fill(s.node_block(k), s.block_size());
  };
  fill_nodes(traj->base_position());
  fill_nodes(traj->base_euler());
  if (traj->torso()) fill_nodes(*traj->torso());
  for (int i = 0; i < kNumFeet; ++i) {
    for (PhaseSpline* s : {&traj->foot(i), &traj->force(i)})
      for (int b = 0; b < s->num_blocks(); ++b) fill(s->block(b), s->block_info(b).size);
  }
  return traj;
}

// Times to compare at: 0, T, every node time and phase boundary, and random times.
std::vector<double> ProbeTimes(const Trajectory& traj) {
  std::vector<double> ts = {0.0, traj.duration()};
  for (double t : traj.base_position().node_times()) ts.push_back(t);
  for (int i = 0; i < kNumFeet; ++i)
    for (int ph = 0; ph < traj.phases(i).num_phases(); ++ph) ts.push_back(traj.phases(i).StartTime(ph));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, traj.duration());
  for (int i = 0; i < 2000; ++i) ts.push_back(u(rng));
  return ts;
}

void ExpectVecBitEqual(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (int i = 0; i < a.size(); ++i) EXPECT_EQ(Bits(a[i]), Bits(b[i])) << what << "[" << i << "]";
}

void ExpectSamplesBitEqual(const Trajectory& a, const Trajectory& b) {
  TrajectorySample sa, sb;
  for (double t : ProbeTimes(a)) {
    SCOPED_TRACE("t = " + std::to_string(t));
    a.Sample(t, &sa);
    b.Sample(t, &sb);
    ExpectVecBitEqual(sa.r, sb.r, "r");
    ExpectVecBitEqual(sa.r_d, sb.r_d, "r_d");
    ExpectVecBitEqual(sa.r_dd, sb.r_dd, "r_dd");
    ExpectVecBitEqual(sa.theta, sb.theta, "theta");
    ExpectVecBitEqual(sa.theta_d, sb.theta_d, "theta_d");
    ExpectVecBitEqual(sa.theta_dd, sb.theta_dd, "theta_dd");
    ExpectVecBitEqual(sa.q, sb.q, "q");
    ExpectVecBitEqual(sa.q_d, sb.q_d, "q_d");
    ExpectVecBitEqual(sa.q_dd, sb.q_dd, "q_dd");
    for (int i = 0; i < kNumFeet; ++i) {
      ExpectVecBitEqual(sa.p[i], sb.p[i], std::string("p ") + FootName(i));
      ExpectVecBitEqual(sa.p_d[i], sb.p_d[i], std::string("p_d ") + FootName(i));
      ExpectVecBitEqual(sa.p_dd[i], sb.p_dd[i], std::string("p_dd ") + FootName(i));
      ExpectVecBitEqual(sa.f[i], sb.f[i], std::string("f ") + FootName(i));
      EXPECT_EQ(sa.contact[i], sb.contact[i]);
    }
    if (::testing::Test::HasFailure()) return;
  }
}

const json kProblem = {{"robot", "spot_articulated"}, {"gait", "bound"}, {"duration", kT},
                       {"distance", 2.5}, {"terrain", {{"type", "flat"}}}, {"tolerance", 1e-4}};

TEST(PlanSerialization, JsonDoublesRoundTripBitForBit) {
  std::vector<double> values = {0.0, -0.0, 0.1, 1.0 / 3.0, 2.0 / 3.0, 1e-300, -1e300,
                                std::numeric_limits<double>::denorm_min(),
                                std::numeric_limits<double>::min(), std::numeric_limits<double>::max(),
                                std::numeric_limits<double>::lowest(), std::nextafter(1.0, 2.0),
                                9007199254740993.0, 123456789012345678.0};
  std::mt19937_64 rng(42);
  while (values.size() < 200000) {
    const uint64_t b = rng();
    double v;
    std::memcpy(&v, &b, sizeof v);
    if (std::isfinite(v)) values.push_back(v);
  }
  const json parsed = json::parse(json(values).dump());
  ASSERT_EQ(parsed.size(), values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    ASSERT_TRUE(parsed[i].is_number()) << i;
    ASSERT_EQ(Bits(parsed[i].get<double>()), Bits(values[i])) << "value " << values[i];
  }
}

TEST(PlanSerialization, FileRoundTripReproducesTheTrajectoryExactly) {
  RobotModelPtr model = testing::Load("spot_articulated");
  ASSERT_TRUE(model);
  ASSERT_GT(model->num_torso_joints(), 0);
  auto traj = RandomTrajectory(model->num_torso_joints(), 1);
  const std::string path = TempPath("articulated.json");
  Status w = WritePlanJson(path, *traj, *model, false, kProblem, "best_iterate");
  ASSERT_TRUE(w.ok()) << w.message();
  EXPECT_FALSE(FileExists(path + ".tmp"));

  auto loaded = ReadPlanJson(path, model.get());
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  const LoadedPlan& plan = *loaded;
  EXPECT_EQ(plan.robot_id, model->id());
  EXPECT_EQ(plan.model_hash, model->hash());
  EXPECT_EQ(plan.status, "best_iterate");
  EXPECT_FALSE(plan.rigid);
  EXPECT_EQ(plan.problem, kProblem);
  ASSERT_EQ(static_cast<int>(plan.torso_joint_names.size()), model->num_torso_joints());
  for (int i = 0; i < model->num_torso_joints(); ++i) EXPECT_EQ(plan.torso_joint_names[i], model->joint(i).name);

  const Trajectory& back = *plan.trajectory;
  EXPECT_EQ(Bits(back.layout().duration), Bits(traj->layout().duration));
  EXPECT_EQ(Bits(back.layout().base_node_dt), Bits(traj->layout().base_node_dt));
  EXPECT_EQ(back.layout().num_torso_joints, traj->layout().num_torso_joints);
  EXPECT_EQ(back.layout().swing_pieces, traj->layout().swing_pieces);
  EXPECT_EQ(back.layout().stance_force_pieces, traj->layout().stance_force_pieces);
  ASSERT_EQ(back.num_parameters(), traj->num_parameters());
  for (int i = 0; i < kNumFeet; ++i) {
    EXPECT_EQ(back.phases(i).first_in_contact, traj->phases(i).first_in_contact);
    ASSERT_EQ(back.phases(i).durations.size(), traj->phases(i).durations.size());
    for (size_t k = 0; k < back.phases(i).durations.size(); ++k)
      EXPECT_EQ(Bits(back.phases(i).durations[k]), Bits(traj->phases(i).durations[k]));
    for (int b = 0; b < traj->force(i).num_blocks(); ++b)
      EXPECT_EQ(std::memcmp(back.force(i).block(b), traj->force(i).block(b),
                            sizeof(double) * traj->force(i).block_info(b).size), 0);
  }
  ExpectSamplesBitEqual(*traj, back);

  // In memory, without a file, and without a model check.
  auto direct = PlanFromJson(PlanToJson(*traj, *model, false, kProblem, "success"), nullptr);
  ASSERT_TRUE(direct.ok()) << direct.status().message();
  EXPECT_EQ(direct->status, "success");
  ExpectSamplesBitEqual(*traj, *direct->trajectory);
}

TEST(PlanSerialization, RigidPlansHaveNoTorsoSpline) {
  for (const char* id : {"spot_rigid", "spot_articulated"}) {
    SCOPED_TRACE(id);
    RobotModelPtr model = testing::Load(id);
    ASSERT_TRUE(model);
    auto traj = RandomTrajectory(0, 2);
    const json j = PlanToJson(*traj, *model, true, kProblem, "success");
    EXPECT_FALSE(j.contains("torso"));
    EXPECT_TRUE(j["robot"]["torso_joint_names"].empty());
    auto loaded = PlanFromJson(j, model.get());
    ASSERT_TRUE(loaded.ok()) << loaded.status().message();
    EXPECT_TRUE(loaded->rigid);
    EXPECT_EQ(loaded->trajectory->torso(), nullptr);
    ExpectSamplesBitEqual(*traj, *loaded->trajectory);
  }
}

TEST(PlanSerialization, RejectsAPlanMadeForAnotherModel) {
  RobotModelPtr articulated = testing::Load("spot_articulated");
  RobotModelPtr rigid = testing::Load("spot_rigid");
  ASSERT_TRUE(articulated && rigid);
  ASSERT_NE(articulated->hash(), rigid->hash());
  auto traj = RandomTrajectory(articulated->num_torso_joints(), 3);
  const std::string path = TempPath("other_model.json");
  ASSERT_TRUE(WritePlanJson(path, *traj, *articulated, false, kProblem, "success").ok());

  auto loaded = ReadPlanJson(path, rigid.get());
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.status().code(), StatusCode::kFailedPrecondition);
  const std::string& m = loaded.status().message();
  EXPECT_NE(m.find(path), std::string::npos) << m;
  EXPECT_NE(m.find(articulated->hash()), std::string::npos) << m;
  EXPECT_NE(m.find(rigid->hash()), std::string::npos) << m;
  EXPECT_NE(m.find("'spot_articulated'"), std::string::npos) << m;
  EXPECT_NE(m.find("'spot_rigid'"), std::string::npos) << m;

  // Same id, edited model: the hash alone decides.
  json j = PlanToJson(*traj, *articulated, false, kProblem, "success");
  j["robot"]["model_hash"] = "0123456789abcdef";
  auto edited = PlanFromJson(j, articulated.get());
  ASSERT_FALSE(edited.ok());
  EXPECT_NE(edited.status().message().find("0123456789abcdef"), std::string::npos);
  EXPECT_NE(edited.status().message().find(articulated->hash()), std::string::npos);
  EXPECT_TRUE(PlanFromJson(j, nullptr).ok());  // no model given: nothing to compare against
}

TEST(PlanSerialization, CorruptedPlansNameTheField) {
  RobotModelPtr model = testing::Load("spot_articulated");
  ASSERT_TRUE(model);
  auto traj = RandomTrajectory(model->num_torso_joints(), 4);
  const json good = PlanToJson(*traj, *model, false, kProblem, "success");
  ASSERT_TRUE(PlanFromJson(good, model.get()).ok());
  const size_t n_nodes = good["base_position"]["nodes"].size();
  const size_t n_lf_blocks = good["feet"][1]["position_blocks"].size();

  struct Case {
    std::string name;
    std::function<void(json&)> corrupt;
    std::string expected;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Case> cases = {
      {"missing duration", [](json& j) { j["layout"].erase("duration"); },
       "plan.json: missing field 'layout.duration'"},
      {"short node", [](json& j) { j["base_position"]["nodes"][3].erase(5); },
       "plan.json: field 'base_position.nodes[3]': expected 6 numbers, got 5"},
      {"NaN", [nan](json& j) { j["base_euler"]["nodes"][2][1] = nan; },
       "plan.json: field 'base_euler.nodes[2][1]': expected a finite number, got nan"},
      {"null (a NaN once dumped)", [](json& j) { j["feet"][2]["force_blocks"][0][2] = nullptr; },
       "plan.json: field 'feet[2].force_blocks[0][2]': expected a number, got null"},
      {"string number", [](json& j) { j["torso"]["nodes"][0][0] = "0.5"; },
       "field 'torso.nodes[0][0]': expected a number, got \"0.5\""},
      {"schema version", [](json& j) { j["schema_version"] = 1; },
       "plan.json: field 'schema_version': version 1 is not supported; this build reads version 2"},
      {"missing schema version", [](json& j) { j.erase("schema_version"); },
       "missing field 'schema_version'"},
      {"block count", [](json& j) { j["feet"][1]["position_blocks"].erase(0); },
       "field 'feet[1].position_blocks': expected " + std::to_string(n_lf_blocks) +
           " blocks (from feet[1].phases and layout.swing_pieces), got " + std::to_string(n_lf_blocks - 1)},
      {"node count", [](json& j) { j["torso"]["nodes"].erase(0); },
       "field 'torso.nodes': expected " + std::to_string(n_nodes) + " nodes"},
      {"node times", [](json& j) { j["base_euler"]["node_times"][3] = 0.31; },  // base_position's knots rule
       "field 'base_euler.node_times[3]': 0.31 differs from the node time the layout gives"},
      {"knots miss a switch", [](json& j) { j["base_position"]["node_times"] = json::array({0.0, 1.7}); },
       "node_times must contain every phase switch"},
      {"durations sum", [](json& j) { j["feet"][0]["phases"]["durations"][0] = 0.45; },
       "field 'feet[0].phases.durations': sum to 1.8 s, expected layout.duration = 1.7 s"},
      {"negative duration", [](json& j) { j["feet"][3]["phases"]["durations"][1] = -0.4; },
       "field 'feet[3].phases.durations[1]': expected a duration > 0 [s], got -0.4"},
      {"foot order", [](json& j) { j["feet"][3]["name"] = "LF"; },
       "field 'feet[3].name': expected 'RH'"},
      {"three feet", [](json& j) { j["feet"].erase(3); }, "field 'feet': expected 4 feet (LF RF LH RH), got 3"},
      {"names vs layout", [](json& j) { j["robot"]["torso_joint_names"].erase(0); },
       "field 'robot.torso_joint_names': has 1 names, expected layout.num_torso_joints = 2"},
      {"fractional pieces", [](json& j) { j["layout"]["swing_pieces"] = 2.5; },
       "field 'layout.swing_pieces': expected an integer, got 2.5"},
      {"rigid with torso", [](json& j) { j["robot"]["rigid"] = true; },
       "field 'layout.num_torso_joints': expected 0 for a rigid plan"},
      {"knots not increasing", [](json& j) { j["base_position"]["node_times"][2] = j["base_position"]["node_times"][1]; },
       "trajectory layout: node_times"},
      {"zero duration", [](json& j) { j["layout"]["duration"] = 0; },
       "field 'layout.duration': expected > 0, got 0"},
      {"missing torso", [](json& j) { j.erase("torso"); }, "missing field 'torso'"},
      {"problem not an object", [](json& j) { j["problem"] = "bound"; },
       "field 'problem': expected an object, got \"bound\""},
      {"status not a string", [](json& j) { j["status"] = 3; }, "field 'status': expected a string, got 3"},
      {"feet not an array", [](json& j) { j["feet"] = json::object(); }, "field 'feet': expected an array of feet"},
      {"robot not an object", [](json& j) { j["robot"] = json::array(); },
       "field 'robot': expected an object, got an array of 0"},
      {"root not an object", [](json& j) { j = json::array({1, 2}); }, "plan.json: expected a JSON object"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    json j = good;
    c.corrupt(j);
    auto r = PlanFromJson(j, nullptr);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(r.status().message().find(c.expected), std::string::npos)
        << "message: " << r.status().message() << "\nexpected to contain: " << c.expected;
  }

  // Torso names that do not match the model's.
  json renamed = good;
  renamed["robot"]["torso_joint_names"][1] = "spine";
  auto r = PlanFromJson(renamed, model.get());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("field 'robot.torso_joint_names[1]': 'spine', but torso joint 1"),
            std::string::npos)
      << r.status().message();
}

TEST(PlanSerialization, BadFilesGiveClearErrors) {
  const std::string missing = TempPath("does_not_exist.json");
  auto r = ReadPlanJson(missing, nullptr);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  EXPECT_NE(r.status().message().find(missing), std::string::npos);

  for (const std::string& text : {std::string("{ \"schema_version\": 1, "), std::string("not json"),
                                  std::string(""), std::string("{\"schema_version\": NaN}")}) {
    SCOPED_TRACE(text);
    const std::string path = TempPath("garbage.json");
    WriteText(path, text);
    r = ReadPlanJson(path, nullptr);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
    EXPECT_EQ(r.status().message().find(path + ": not valid JSON: "), 0u) << r.status().message();
  }

  // Valid JSON, bad content: the message starts with the path.
  const std::string path = TempPath("wrong_version.json");
  WriteText(path, "{\"schema_version\": 7}");
  r = ReadPlanJson(path, nullptr);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(),
            path + ": field 'schema_version': version 7 is not supported; this build reads version 2");
}

TEST(PlanSerialization, WriteRefusesPlansItCouldNotReadBack) {
  RobotModelPtr model = testing::Load("spot_articulated");
  ASSERT_TRUE(model);
  auto traj = RandomTrajectory(model->num_torso_joints(), 5);
  traj->foot(kRF).block(2)[1] = std::numeric_limits<double>::quiet_NaN();
  const std::string path = TempPath("nan.json");
  std::remove(path.c_str());
  Status s = WritePlanJson(path, *traj, *model, false, kProblem, "failed");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("refusing to write " + path + ": plan.json: field 'feet[1].position_blocks[2][1]': "
                             "expected a finite number, got nan"),
            std::string::npos)
      << s.message();
  EXPECT_FALSE(FileExists(path));

  auto ok_traj = RandomTrajectory(model->num_torso_joints(), 6);
  s = WritePlanJson(path, *ok_traj, *model, false, json::array(), "success");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("field 'problem': expected an object"), std::string::npos) << s.message();

  s = WritePlanJson(path, *ok_traj, *model, false, kProblem, std::string("bad \xff utf-8"));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("cannot serialize"), std::string::npos) << s.message();

  const std::string no_dir = TempPath("no_such_dir/plan.json");
  s = WritePlanJson(no_dir, *ok_traj, *model, false, kProblem, "success");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(no_dir), std::string::npos) << s.message();
}

// ------------------------------------------------------------------ trajectory.csv

TEST(CsvSerialization, HeaderNamesEveryColumn) {
  const std::vector<std::string> h = TrajectoryCsvHeader({"torso_hind_pitch", "torso_front_pitch"});
  const std::vector<std::string> head = {
      "t", "x", "y", "z", "roll", "pitch", "yaw", "dx", "dy", "dz", "droll", "dpitch", "dyaw",
      "ddx", "ddy", "ddz", "ddroll", "ddpitch", "ddyaw", "vx_I", "vy_I", "vz_I", "ax_I", "ay_I", "az_I",
      "wx_I", "wy_I", "wz_I", "dwx_I", "dwy_I", "dwz_I",
      "torso_hind_pitch", "d_torso_hind_pitch", "dd_torso_hind_pitch",
      "torso_front_pitch", "d_torso_front_pitch", "dd_torso_front_pitch",
      "LF_x", "LF_y", "LF_z", "LF_dx", "LF_dy", "LF_dz", "LF_ddx", "LF_ddy", "LF_ddz",
      "LF_fx", "LF_fy", "LF_fz", "LF_contact"};
  ASSERT_EQ(h.size(), 31u + 6u + 4u * 13u);
  for (size_t i = 0; i < head.size(); ++i) EXPECT_EQ(h[i], head[i]) << i;
  EXPECT_EQ(h.back(), "RH_contact");
  EXPECT_EQ(h[h.size() - 13], "RH_x");
}

TEST(CsvSerialization, RowsEqualTheTrajectorySamplesAndEndAtT) {
  RobotModelPtr model = testing::Load("spot_articulated");
  ASSERT_TRUE(model);
  auto traj = RandomTrajectory(model->num_torso_joints(), 8);
  // Go through plan.json, as the tools do: the loaded names and trajectory.
  const std::string plan_path = TempPath("csv_plan.json");
  ASSERT_TRUE(WritePlanJson(plan_path, *traj, *model, false, kProblem, "success").ok());
  auto plan = ReadPlanJson(plan_path, model.get());
  ASSERT_TRUE(plan.ok()) << plan.status().message();

  for (double rate : {100.0, 30.0, 1.0}) {
    SCOPED_TRACE("rate " + std::to_string(rate));
    const std::string path = TempPath("trajectory.csv");
    Status w = WriteTrajectoryCsv(path, *plan->trajectory, plan->torso_joint_names, rate);
    ASSERT_TRUE(w.ok()) << w.message();
    auto table = ReadCsv(path);
    ASSERT_TRUE(table.ok()) << table.status().message();
    EXPECT_EQ(table->header, TrajectoryCsvHeader(plan->torso_joint_names));
    // 1.7 s at 100 Hz: t = 0, 0.01, ..., 1.69 and 1.7; at 30 Hz: k / 30 for k <= 50 and 1.7;
    // at 1 Hz: 0, 1 and 1.7.
    const int expected_rows = rate == 100.0 ? 171 : rate == 30.0 ? 52 : 3;
    ASSERT_EQ(table->num_rows(), expected_rows);
    const int ct = table->FindColumn("t");
    ASSERT_EQ(ct, 0);
    EXPECT_EQ(Bits(table->rows.back()[ct]), Bits(kT));
    for (int k = 0; k + 1 < table->num_rows(); ++k) EXPECT_EQ(table->rows[k][ct], k / rate);

    auto col = [&](const std::string& name) {
      const int c = table->FindColumn(name);
      EXPECT_GE(c, 0) << name;
      return c;
    };
    TrajectorySample s;
    for (const auto& row : table->rows) {
      traj->Sample(row[ct], &s);
      auto expect3 = [&](const std::string& a, const std::string& b, const std::string& c, const Vec3& v) {
        EXPECT_EQ(Bits(row[col(a)]), Bits(v.x())) << a << " at t = " << row[ct];
        EXPECT_EQ(Bits(row[col(b)]), Bits(v.y())) << b;
        EXPECT_EQ(Bits(row[col(c)]), Bits(v.z())) << c;
      };
      expect3("x", "y", "z", s.r);
      expect3("roll", "pitch", "yaw", s.theta);
      expect3("dx", "dy", "dz", s.r_d);
      expect3("droll", "dpitch", "dyaw", s.theta_d);
      expect3("ddx", "ddy", "ddz", s.r_dd);
      expect3("ddroll", "ddpitch", "ddyaw", s.theta_dd);
      expect3("vx_I", "vy_I", "vz_I", s.r_d);
      expect3("ax_I", "ay_I", "az_I", s.r_dd);
      expect3("wx_I", "wy_I", "wz_I", Vec3(EulerRateToOmegaWorld(s.theta) * s.theta_d));
      for (int j = 0; j < model->num_torso_joints(); ++j) {
        const std::string& n = plan->torso_joint_names[j];
        EXPECT_EQ(Bits(row[col(n)]), Bits(s.q[j]));
        EXPECT_EQ(Bits(row[col("d_" + n)]), Bits(s.q_d[j]));
        EXPECT_EQ(Bits(row[col("dd_" + n)]), Bits(s.q_dd[j]));
      }
      for (int i = 0; i < kNumFeet; ++i) {
        const std::string f = FootName(i);
        expect3(f + "_x", f + "_y", f + "_z", s.p[i]);
        expect3(f + "_dx", f + "_dy", f + "_dz", s.p_d[i]);
        expect3(f + "_ddx", f + "_ddy", f + "_ddz", s.p_dd[i]);
        expect3(f + "_fx", f + "_fy", f + "_fz", s.f[i]);
        EXPECT_EQ(row[col(f + "_contact")], s.contact[i] ? 1.0 : 0.0);
      }
      if (::testing::Test::HasFailure()) return;
    }
  }
}

TEST(CsvSerialization, AngularAccelerationIsTheDerivativeOfAngularVelocity) {
  auto traj = RandomTrajectory(0, 9);
  const std::string path = TempPath("omega.csv");
  ASSERT_TRUE(WriteTrajectoryCsv(path, *traj, {}, 40.0).ok());
  auto table = ReadCsv(path);
  ASSERT_TRUE(table.ok()) << table.status().message();
  const char* w[] = {"wx_I", "wy_I", "wz_I"};
  const char* dw[] = {"dwx_I", "dwy_I", "dwz_I"};
  auto omega = [&](double t) {
    TrajectorySample s;
    traj->Sample(t, &s);
    return Vec3(EulerRateToOmegaWorld(s.theta) * s.theta_d);
  };
  int checked = 0;
  const std::vector<double>& knots = traj->base_position().node_times();
  for (int k = 1; k + 1 < table->num_rows(); ++k) {
    const auto& row = table->rows[k];
    const double t = row[0], h = 1e-6;
    // Angular accelerations jump at knots: probe inside pieces only.
    if (std::any_of(knots.begin(), knots.end(), [&](double n) { return std::abs(n - t) < 10 * h; })) continue;
    // Richardson-extrapolated central difference (error O(h^4)): the random nodes give
    // short pieces with very large higher derivatives.
    auto central = [&](double step) { return Vec3((omega(t + step) - omega(t - step)) / (2 * step)); };
    const Vec3 fd = (4.0 * central(0.5 * h) - central(h)) / 3.0;
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(row[table->FindColumn(w[a])], omega(t)[a]);
      EXPECT_NEAR(row[table->FindColumn(dw[a])], fd[a], 1e-5 * std::max(1.0, std::abs(fd[a]))) << "t = " << t;
    }
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

TEST(CsvSerialization, WriterRejectsBadArguments) {
  auto traj = RandomTrajectory(2, 10);
  const std::string path = TempPath("bad_args.csv");
  struct Case {
    std::vector<std::string> names;
    double rate;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {{"a"}, 100.0, "torso_joint_names has 1 names, expected one per torso joint (2)"},
      {{"a", "b,c"}, 100.0, "torso_joint_names[1] = 'b,c', expected a non-empty name"},
      {{"a", ""}, 100.0, "torso_joint_names[1] = ''"},
      {{"a", "a"}, 100.0, "give the column 'a' twice"},
      {{"a", "x"}, 100.0, "give the column 'x' twice"},
      {{"a", "b"}, 0.0, "rate_hz = 0.000000, expected finite, > 0"},
      {{"a", "b"}, std::numeric_limits<double>::quiet_NaN(), "rate_hz = nan"},
      {{"a", "b"}, 1e12, "rate_hz = 1000000000000.000000"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.expected);
    Status s = WriteTrajectoryCsv(path, *traj, c.names, c.rate);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
    EXPECT_NE(s.message().find(c.expected), std::string::npos) << s.message();
  }
}

TEST(CsvSerialization, ReaderFindsColumnsByName) {
  const std::string path = TempPath("hand.csv");
  WriteText(path, "t, LF_z ,x\r\n0, 0.25, -1e-3\r\n\r\n0.5,0.125 ,2\r\n1,0,3.5");  // no final newline
  auto table = ReadCsv(path);
  ASSERT_TRUE(table.ok()) << table.status().message();
  EXPECT_EQ(table->header, (std::vector<std::string>{"t", "LF_z", "x"}));
  ASSERT_EQ(table->num_rows(), 3);
  EXPECT_EQ(table->FindColumn("x"), 2);
  EXPECT_EQ(table->FindColumn("LF_z"), 1);
  EXPECT_EQ(table->FindColumn("y"), -1);
  auto x = table->Column("x");
  ASSERT_TRUE(x.ok());
  EXPECT_EQ(*x, (std::vector<double>{-1e-3, 2.0, 3.5}));
  auto y = table->Column("y");
  ASSERT_FALSE(y.ok());
  EXPECT_EQ(y.status().code(), StatusCode::kNotFound);
  EXPECT_EQ(y.status().message(), path + ": no column 'y'; the header has t, LF_z, x");

  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases = {
      {"a,b\n1,2\n3\n", ":3: expected 2 fields (one per header column), got 1"},
      {"a,b\n1,abc\n", ":2: column 'b': expected a finite number, got 'abc'"},
      {"a,b\n1,nan\n", ":2: column 'b': expected a finite number, got 'nan'"},
      {"a,b\n1,\n", ":2: column 'b': expected a finite number, got ''"},
      {"a,b\n1,2x\n", ":2: column 'b': expected a finite number, got '2x'"},
      {"a,a\n1,2\n", ":1: header names column 'a' twice"},
      {"a,,c\n", ":1: header column 2 has no name"},
      {"\n\n", ": empty file, expected a header line"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    WriteText(path, c.text);
    auto r = ReadCsv(path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().message(), path + c.expected);
  }
  auto missing = ReadCsv(TempPath("missing.csv"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace vertebra
