// vertebra-ik: joint trajectories from plans, and single IK queries.
//
//   vertebra-ik [--robot R] --plan DIR/plan.json [--rate 1000] [--out joints.csv] [--summary S]
//   vertebra-ik --robot R --trajectory trajectory.csv [--rate R] [--out joints.csv] [--summary S]
//   vertebra-ik --robot R --base-pose x,y,z,roll,pitch,yaw [--torso q1,...] --foot LF=x,y,z ...
//
// Whole plans write joints.csv and a summary JSON (schema:
// include/vertebra/ik/joints_schema.md) and print the summary. Single queries
// print the leg joint angles per foot as JSON. Whole plans are checked against
// the URDF joint limits (positions, rates, full-body inverse-dynamics torques;
// every foot reached): beyond any of them the files are still written and a
// one-line message names the joint, the value, the limit and the time. Exit
// codes: 0 success (whole plans: within every joint limit), 3 whole plan
// beyond some joint limit (or a foot out of reach), 2 bad input (the message
// names the flag or field), 1 internal error.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <tuple>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli_checks.h"
#include "vertebra/common/allocator.h"
#include "vertebra/common/euler.h"
#include "vertebra/common/finite_json.h"
#include "vertebra/common/limits.h"
#include "vertebra/ik/plan_to_joints.h"
#include "vertebra/ik/robot_ik.h"
#include "vertebra/io/plan_io.h"
#include "vertebra/io/trajectory_csv.h"

namespace {

using namespace vertebra;

constexpr int kBadInput = 2;
constexpr int kBeyondLimits = 3;

struct BadInput {
  std::string message;
};

// "a,b,c" -> numbers; every field must be a finite number with |v| <= bound.
std::vector<double> ParseList(const std::string& flag, const std::string& text, int expected, double bound) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const char* b = item.c_str();
    char* end = nullptr;
    const double v = std::strtod(b, &end);
    while (end && *end == ' ') ++end;
    if (item.empty() || end == b || *end != '\0')
      throw BadInput{flag + ": '" + item.substr(0, 40) + "' is not a number"};
    if (!std::isfinite(v)) throw BadInput{flag + ": '" + item.substr(0, 40) + "' is not finite"};
    if (std::abs(v) > bound)
      throw BadInput{flag + ": " + item.substr(0, 40) + " is outside [-" + ShortestDecimal(bound) + ", " +
                     ShortestDecimal(bound) + "]"};
    out.push_back(v);
  }
  if (!text.empty() && text.back() == ',') throw BadInput{flag + ": trailing comma"};
  if (expected >= 0 && static_cast<int>(out.size()) != expected) {
    throw BadInput{flag + ": expected " + std::to_string(expected) + " numbers, got " +
                   std::to_string(out.size())};
  }
  return out;
}

RobotModelPtr Load(const std::string& robot) {
  auto r = LoadRobot(robot);
  if (!r.ok()) throw BadInput{"--robot: " + r.status().message()};
  return *r;
}

int SingleQuery(const std::string& robot, const std::string& base_pose, const std::string& torso,
                const std::vector<std::string>& feet) {
  if (robot.empty()) throw BadInput{"--robot: required for single queries"};
  if (feet.empty()) throw BadInput{"--foot: at least one foot (e.g. --foot LF=0.4,0.2,0)"};
  const RobotModelPtr model = Load(robot);
  std::vector<double> pose = ParseList("--base-pose", base_pose, 6, limits::kMaxCoordinate);
  for (int a = 3; a < 6; ++a)
    if (std::abs(pose[a]) > limits::kMaxAngle)
      throw BadInput{"--base-pose: angle " + ShortestDecimal(pose[a]) + " is outside [-100, 100] rad"};
  const int nt = model->num_torso_joints();
  Eigen::VectorXd q_torso = model->nominal_torso_positions();
  if (!torso.empty()) {
    const std::vector<double> t = ParseList("--torso", torso, nt, limits::kMaxAngle);
    for (int j = 0; j < nt; ++j) q_torso[j] = t[j];
  }
  std::map<int, Vec3> targets;
  for (const std::string& f : feet) {
    const size_t eq = f.find('=');
    if (eq == std::string::npos) throw BadInput{"--foot: expected NAME=x,y,z, got '" + f + "'"};
    const std::string name = f.substr(0, eq);
    int foot = -1;
    for (int i = 0; i < kNumFeet; ++i)
      if (name == FootName(i)) foot = i;
    if (foot < 0) throw BadInput{"--foot: unknown foot '" + name + "' (LF, RF, LH or RH)"};
    if (targets.count(foot)) throw BadInput{"--foot: foot '" + name + "' given twice"};
    const std::vector<double> p = ParseList("--foot " + name, f.substr(eq + 1), 3, limits::kMaxCoordinate);
    targets[foot] = Vec3(p[0], p[1], p[2]);
  }
  auto ik = RobotIk::FromModel(*model);
  if (!ik.ok()) throw std::runtime_error(ik.status().message());
  SegmentMotionCalculator seg(model->trbd_tree());
  BaseState b;
  b.r = Vec3(pose[0], pose[1], pose[2]);
  b.theta = Vec3(pose[3], pose[4], pose[5]);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(nt);
  Status s = seg.Calc(b, q_torso, zero, zero);
  if (!s.ok()) throw BadInput{s.message()};
  // Feet not asked for are put at their nominal position (result not printed).
  std::array<Vec3, kNumFeet> r_IF;
  for (int f = 0; f < kNumFeet; ++f) {
    const SegmentMotion& m = seg.segments()[model->leg(f).segment];
    r_IF[f] = targets.count(f) ? targets[f] : Vec3(m.X_IS * model->leg(f).r_SF_nominal);
  }
  Eigen::VectorXd q = model->nominal_joint_positions();
  q.head(nt) = q_torso;
  std::array<LegIkResult, kNumFeet> res;
  s = ik->CalcLegJointPositions(b.r, b.theta, seg.X_BS(), r_IF, &q, &res);
  if (!s.ok()) throw std::runtime_error(s.message());
  nlohmann::json out;
  out["robot"] = model->id();
  out["base_pose"] = pose;
  out["torso"] = std::vector<double>(q_torso.data(), q_torso.data() + nt);
  nlohmann::json jf = nlohmann::json::object();
  for (const auto& [f, target] : targets) {
    nlohmann::json leg;
    nlohmann::json joints = nlohmann::json::object();
    std::vector<double> qs;
    for (int idx : model->leg(f).joints) {
      joints[model->joint(idx).name] = q[idx];
      qs.push_back(q[idx]);
    }
    leg["target"] = {target.x(), target.y(), target.z()};
    leg["joints"] = joints;
    leg["q"] = qs;
    leg["unreachable"] = res[f].unreachable;
    leg["limit_clamped"] = res[f].limit_clamped;
    leg["reached"] = res[f].reached();
    leg["distance"] = res[f].distance;
    jf[FootName(f)] = leg;
  }
  out["feet"] = jf;
  const Status finite = CheckFiniteJson(out, "single-query result");
  if (!finite.ok()) throw std::runtime_error(finite.message());
  std::cout << out.dump(2) << "\n";
  return 0;
}

std::string DefaultSummaryPath(const std::string& out) {
  std::filesystem::path p(out);
  return (p.parent_path() / (p.stem().string() + ".summary.json")).string();
}

int WholePlan(std::string robot, const std::string& plan_path, const std::string& csv_path,
              const CLI::App& app, double rate, std::string out, std::string summary_path,
              PlanToJointsOptions opt, bool quiet) {
  RobotModelPtr model;
  Result<JointTrajectory> jt = InvalidArgument("");
  std::string source;
  if (!plan_path.empty()) {
    source = plan_path;
    if (robot.empty()) {
      // The plan's own robot: read once without a model to learn its id.
      auto pre = ReadPlanJson(plan_path, nullptr);
      if (!pre.ok()) throw BadInput{"--plan: " + pre.status().message()};
      robot = pre->robot_id;
    }
    model = Load(robot);
    auto plan = ReadPlanJson(plan_path, model.get());
    if (!plan.ok()) throw BadInput{"--plan: " + plan.status().message()};
    if (app.count("--rate")) opt.rate_hz = rate;
    if (!app.count("--collocation-dt") && plan->problem.is_object() &&
        plan->problem.contains("discretization") &&
        plan->problem["discretization"].contains("dynamics_dt") &&
        plan->problem["discretization"]["dynamics_dt"].is_number()) {
      opt.collocation_dt = plan->problem["discretization"]["dynamics_dt"].get<double>();
    }
    jt = PlanToJoints(model, *plan->trajectory, opt);
    if (out.empty()) out = (std::filesystem::path(plan_path).parent_path() / "joints.csv").string();
  } else {
    source = csv_path;
    if (robot.empty()) throw BadInput{"--robot: required with --trajectory"};
    model = Load(robot);
    auto table = ReadCsv(csv_path);
    if (!table.ok()) throw BadInput{"--trajectory: " + table.status().message()};
    auto samples = SamplesFromCsv(*table, *model);
    if (!samples.ok()) throw BadInput{"--trajectory: " + samples.status().message()};
    if (app.count("--rate")) {  // else the CSV's own sample times are kept
      auto resampled = ResampleSamples(*samples, rate);
      if (!resampled.ok()) throw BadInput{"--rate: " + resampled.status().message()};
      *samples = std::move(*resampled);
    }
    jt = SamplesToJoints(model, *samples, opt);
    if (jt.ok() && app.count("--rate")) jt->summary["rate_hz"] = rate;
    if (out.empty()) out = (std::filesystem::path(csv_path).parent_path() / "joints.csv").string();
  }
  if (!jt.ok()) throw BadInput{jt.status().message()};
  if (summary_path.empty()) summary_path = DefaultSummaryPath(out);
  nlohmann::json& summary = jt->summary;
  summary["source"] = source;
  summary["joints_csv"] = out;
  const Status finite = CheckFiniteJson(summary, summary_path);
  if (!finite.ok()) throw std::runtime_error(finite.message());
  Status s = WriteJointsCsv(out, *jt);
  if (!s.ok()) {
    if (s.code() == StatusCode::kInvalidArgument) throw std::runtime_error(s.message());  // a non-finite value
    throw BadInput{"--out: " + s.message()};
  }
  {
    std::ofstream os(summary_path);
    if (!os) throw BadInput{"--summary: " + summary_path + ": cannot open for writing"};
    os << summary.dump(2) << "\n";
    if (!os) throw BadInput{"--summary: " + summary_path + ": write failed"};
  }
  if (!quiet) std::cout << summary.dump(2) << "\n";
  const JointLimitVerdict verdict = JointLimitVerdictOf(summary);
  if (!verdict.within) {
    std::cerr << "vertebra-ik: " << verdict.message << "\n";
    return kBeyondLimits;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  vertebra::TuneAllocatorForPlanning();  // common/allocator.h
  CLI::App app{
      "Joint trajectories from plans (leg IK + differential IK with DLS, torques, limits, "
      "singularities, CD vs TRBD model accuracy), and single IK queries.\n"
      "Whole plan: --plan plan.json (or --trajectory trajectory.csv with --robot) writes --out "
      "joints.csv and a summary JSON (default <out stem>.summary.json) and prints the summary.\n"
      "Single query: --robot R --base-pose x,y,z,roll,pitch,yaw [--torso q1,..] --foot LF=x,y,z "
      "... prints JSON.\nExit codes: 0 success (whole plan: within every joint position, velocity and "
      "full-body torque limit); 3 whole plan beyond some joint limit or a foot out of reach (files written, "
      "one-line message); 2 bad input (the flag or field is named); 1 internal error."};
  std::string robot, plan, trajectory, out, summary, base_pose, torso;
  std::vector<std::string> feet;
  double rate = 1000.0;
  PlanToJointsOptions opt;
  bool no_accuracy = false, quiet = false;
  app.add_option("--robot", robot, "robot id or role-file path (default for --plan: the plan's)");
  app.add_option("--plan", plan, "plan.json written by vertebra-solve");
  app.add_option("--trajectory", trajectory, "trajectory.csv written by vertebra-solve");
  app.add_option("--rate", rate,
                 "output rate [Hz]; --plan: default 1000; --trajectory: default the CSV's rows "
                 "(else quintic Hermite resampling)");
  app.add_option("--out", out, "joints.csv path (default: next to the input)");
  app.add_option("--summary", summary, "summary JSON path (default: <out stem>.summary.json)");
  app.add_option("--collocation-dt", opt.collocation_dt,
                 "dynamics collocation spacing [s] (default: the plan's, else 0.1)");
  app.add_option("--sigma-min", opt.singular_sigma_min,
                 "near-singular when a leg's sigma_min is below this [m/rad] (default 0.04)");
  app.add_option("--condition-max", opt.singular_condition,
                 "near-singular when a leg's condition number is above this (default 100)");
  app.add_flag("--no-model-accuracy", no_accuracy, "skip the CD / TRBD base-acceleration check");
  app.add_flag("--quiet", quiet, "do not print the summary");
  app.add_option("--base-pose", base_pose, "single query: base x,y,z [m],roll,pitch,yaw [rad]");
  app.add_option("--torso", torso, "single query: torso joint positions (default nominal)");
  app.add_option("--foot", feet, "single query: NAME=x,y,z world foot position [m] (repeat)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kBadInput;
  }
  try {
    opt.model_accuracy = !no_accuracy;
    // A flag given with an empty value is an error, not "use the default".
    if (const std::string flag = cli::FirstEmptyValue(app); !flag.empty())
      throw BadInput{flag + ": must not be empty"};
    // Ranges: include/vertebra/common/limits.h (the service applies the same).
    using namespace limits;
    for (auto [name, v, lo, hi] :
         {std::tuple<const char*, double, double, double>{"--rate", rate, 0.0, kMaxIkRate},
          {"--collocation-dt", opt.collocation_dt, kMinCollocationDt, kMaxDuration},
          {"--sigma-min", opt.singular_sigma_min, 0.0, kMaxIkThreshold},
          {"--condition-max", opt.singular_condition, 0.0, kMaxIkThreshold}}) {
      if (app.count(name) && !(std::isfinite(v) && v > 0.0))
        throw BadInput{std::string(name) + ": must be a finite number > 0"};
      if (app.count(name) && (v < lo || v > hi))
        throw BadInput{std::string(name) + ": must be in " + (lo > 0.0 ? "[" : "(") + ShortestDecimal(lo) + ", " +
                       ShortestDecimal(hi) + "], got " + ShortestDecimal(v)};
    }
    const bool single = !base_pose.empty() || !torso.empty() || !feet.empty();
    const int modes = (!plan.empty()) + (!trajectory.empty()) + (single ? 1 : 0);
    if (modes != 1)
      throw BadInput{"give exactly one of --plan, --trajectory or a single query (--base-pose, "
                     "--foot)"};
    if (single) {
      if (base_pose.empty()) throw BadInput{"--base-pose: required for single queries"};
      return SingleQuery(robot, base_pose, torso, feet);
    }
    return WholePlan(robot, plan, trajectory, app, rate, out, summary, opt, quiet);
  } catch (const BadInput& e) {
    std::cerr << "vertebra-ik: " << e.message << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "vertebra-ik: internal error: " << e.what() << "\n";
    return 1;
  }
}
