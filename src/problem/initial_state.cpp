#include "vertebra/problem/initial_state.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include <yaml-cpp/yaml.h>

#include "../common/yaml_reader.h"
#include "vertebra/common/euler.h"
#include "vertebra/common/limits.h"
#include "vertebra/common/read_file.h"
#include "vertebra/model/kinematics.h"
#include "vertebra/model/tree_data.h"
#include "vertebra/model/tree_kinematics.h"

namespace vertebra {
namespace {

constexpr const char* kPrefix = "initial_state";
constexpr const char* kFootNames[kNumFeet] = {"LF", "RF", "LH", "RH"};

std::string Num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

std::string Field(const std::string& rest) { return std::string(kPrefix) + "." + rest; }

Status FieldError(const std::string& field, const std::string& what) {
  return InvalidArgument("field '" + field + "': " + what);
}

Status CheckVec(const std::string& field, const Vec3& v, double bound, const char* unit) {
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(v[a])) return FieldError(field, "must be finite, got " + Num(v[a]));
    if (std::abs(v[a]) > bound)
      return FieldError(field, "must be within [-" + Num(bound) + ", " + Num(bound) + "] " + unit + ", got " + Num(v[a]));
  }
  return Status::Ok();
}

Status ReadJointValues(const internal::YamlReader& r, const YAML::Node& n, const std::string& field, JointValues* out) {
  out->names.clear();
  out->values.clear();
  if (n.IsSequence()) return r.Doubles(n, field, &out->values);
  if (!n.IsMap()) return r.Error(field, "expected a list of numbers (role-file order) or a mapping {joint name: value}");
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) return r.Error(field, "keys must be joint names");
    const std::string name = kv.first.Scalar();
    double v;
    VERTEBRA_RETURN_IF_ERROR(r.Double(kv.second, field + "." + name, &v));
    out->names.push_back(name);
    out->values.push_back(v);
  }
  return Status::Ok();
}

Status ReadBool(const internal::YamlReader& r, const YAML::Node& n, const std::string& field, bool* out) {
  try {
    if (!n.IsScalar()) return r.Error(field, "expected true or false");
    *out = n.as<bool>();
  } catch (const YAML::Exception&) {
    return r.Error(field, "expected true or false, got '" + internal::Clip(n.Scalar()) + "'");
  }
  return Status::Ok();
}

void EmitVec(YAML::Emitter& e, const Vec3& v) {
  e << YAML::Flow << YAML::BeginSeq << Num(v.x()) << Num(v.y()) << Num(v.z()) << YAML::EndSeq;
}

void EmitJointValues(YAML::Emitter& e, const JointValues& j) {
  if (j.names.empty()) {
    e << YAML::Flow << YAML::BeginSeq;
    for (double v : j.values) e << Num(v);
    e << YAML::EndSeq;
  } else {
    e << YAML::Flow << YAML::BeginMap;
    for (std::size_t k = 0; k < j.values.size(); ++k) e << YAML::Key << j.names[k] << YAML::Value << Num(j.values[k]);
    e << YAML::EndMap;
  }
}

nlohmann::json JointValuesJson(const JointValues& j) {
  if (j.names.empty()) return j.values;
  nlohmann::json o = nlohmann::json::object();
  for (std::size_t k = 0; k < j.values.size(); ++k) o[j.names[k]] = j.values[k];
  return o;
}

// One JointValues against the robot's torso joints: a vector of n_t values or names of torso joints.
Status ResolveJoints(const JointValues& j, const RobotModel& m, const std::string& field, Eigen::VectorXd* out) {
  const int nt = m.num_torso_joints();
  if (j.names.empty()) {
    if (static_cast<int>(j.values.size()) != nt)
      return FieldError(field, std::to_string(j.values.size()) + " values, expected " + std::to_string(nt) +
                                   " (the torso joints of robot '" + m.id() + "' in role-file order)");
    for (int k = 0; k < nt; ++k) (*out)[k] = j.values[k];
    return Status::Ok();
  }
  std::vector<bool> seen(nt, false);
  for (std::size_t k = 0; k < j.names.size(); ++k) {
    int idx = -1;
    for (int t = 0; t < nt; ++t)
      if (m.joint(t).name == j.names[k]) idx = t;
    if (idx < 0) {
      std::string list;
      for (int t = 0; t < nt; ++t) list += (t ? ", " : "") + m.joint(t).name;
      return FieldError(field + "." + j.names[k], "not a torso joint of robot '" + m.id() + "' (expected one of: " +
                                                     (list.empty() ? "none" : list) + ")");
    }
    if (seen[idx]) return FieldError(field + "." + j.names[k], "given twice");
    seen[idx] = true;
    (*out)[idx] = j.values[k];
  }
  return Status::Ok();
}

}  // namespace

Status InitialState::Validate() const {
  using namespace limits;
  VERTEBRA_RETURN_IF_ERROR(CheckVec(Field("base.position"), position, kMaxCoordinate, "m"));
  VERTEBRA_RETURN_IF_ERROR(CheckVec(Field("base.euler"), euler, kMaxAngle, "rad"));
  if (std::abs(euler.y()) >= 0.5 * M_PI)
    return FieldError(Field("base.euler"), "pitch must be within (-pi/2, pi/2) (ZYX Euler angles), got " + Num(euler.y()));
  VERTEBRA_RETURN_IF_ERROR(CheckVec(Field("base.velocity"), velocity, kMaxBaseSpeed, "m/s"));
  VERTEBRA_RETURN_IF_ERROR(CheckVec(Field("base.euler_rates"), euler_rates, kMaxAngle, "rad/s"));
  for (const auto& [name, j] : {std::pair<const char*, const JointValues*>{"torso.positions", &torso_positions},
                                {"torso.velocities", &torso_velocities}}) {
    for (std::size_t k = 0; k < j->values.size(); ++k) {
      const std::string f = Field(name) + (j->names.empty() ? "[" + std::to_string(k) + "]" : "." + j->names[k]);
      if (!std::isfinite(j->values[k])) return FieldError(f, "must be finite, got " + Num(j->values[k]));
      if (std::abs(j->values[k]) > kMaxAngle)
        return FieldError(f, "must be within [-" + Num(kMaxAngle) + ", " + Num(kMaxAngle) + "], got " + Num(j->values[k]));
    }
  }
  for (int i = 0; i < kNumFeet; ++i) {
    const InitialFootState& f = feet[i];
    const std::string base = std::string("feet.") + kFootNames[i];
    VERTEBRA_RETURN_IF_ERROR(CheckVec(Field(base + ".position"), f.position, kMaxCoordinate, "m"));
    if (!std::isfinite(f.phase_time) || f.phase_time < 0.0 || f.phase_time > kMaxDuration)
      return FieldError(Field(base + ".phase_time"),
                        "must be a finite time in [0, " + Num(kMaxDuration) + "] s, got " + Num(f.phase_time));
    if (f.has_velocity) {
      if (f.in_contact) return FieldError(Field(base + ".velocity"), "only a swing foot (in_contact: false) has a velocity");
      VERTEBRA_RETURN_IF_ERROR(CheckVec(Field(base + ".velocity"), f.velocity, kMaxBaseSpeed, "m/s"));
    }
  }
  return Status::Ok();
}

Status ParseInitialState(const YAML::Node& node, const std::string& source, InitialState* out) {
  internal::YamlReader r(source);
  InitialState s;
  try {
    if (!node.IsMap()) return r.Error(kPrefix, "expected a mapping with base, torso, feet");
    VERTEBRA_RETURN_IF_ERROR(internal::CheckKeys(r, node, kPrefix, {"base", "torso", "feet"}));
    const YAML::Node base = node["base"];
    if (!base) return r.Error(Field("base"), "required (position and euler at least)");
    if (!base.IsMap()) return r.Error(Field("base"), "expected a mapping");
    VERTEBRA_RETURN_IF_ERROR(
        internal::CheckKeys(r, base, Field("base"), {"position", "euler", "velocity", "euler_rates"}));
    if (!base["position"]) return r.Error(Field("base.position"), "required: [x, y, z] m in I");
    if (!base["euler"]) return r.Error(Field("base.euler"), "required: [roll, pitch, yaw] rad");
    VERTEBRA_RETURN_IF_ERROR(r.Vector3(base["position"], Field("base.position"), &s.position));
    VERTEBRA_RETURN_IF_ERROR(r.Vector3(base["euler"], Field("base.euler"), &s.euler));
    if (base["velocity"]) VERTEBRA_RETURN_IF_ERROR(r.Vector3(base["velocity"], Field("base.velocity"), &s.velocity));
    if (base["euler_rates"])
      VERTEBRA_RETURN_IF_ERROR(r.Vector3(base["euler_rates"], Field("base.euler_rates"), &s.euler_rates));
    if (const YAML::Node torso = node["torso"]) {
      if (!torso.IsMap()) return r.Error(Field("torso"), "expected a mapping with positions, velocities");
      VERTEBRA_RETURN_IF_ERROR(internal::CheckKeys(r, torso, Field("torso"), {"positions", "velocities"}));
      if (torso["positions"])
        VERTEBRA_RETURN_IF_ERROR(ReadJointValues(r, torso["positions"], Field("torso.positions"), &s.torso_positions));
      if (torso["velocities"])
        VERTEBRA_RETURN_IF_ERROR(
            ReadJointValues(r, torso["velocities"], Field("torso.velocities"), &s.torso_velocities));
    }
    const YAML::Node feet = node["feet"];
    if (!feet) return r.Error(Field("feet"), "required: LF, RF, LH, RH");
    if (!feet.IsMap()) return r.Error(Field("feet"), "expected a mapping LF, RF, LH, RH");
    VERTEBRA_RETURN_IF_ERROR(internal::CheckKeys(r, feet, Field("feet"), {"LF", "RF", "LH", "RH"}));
    for (int i = 0; i < kNumFeet; ++i) {
      const std::string f = Field(std::string("feet.") + kFootNames[i]);
      const YAML::Node foot = feet[kFootNames[i]];
      if (!foot) return r.Error(f, "required (every foot: position, in_contact, phase_time)");
      if (!foot.IsMap()) return r.Error(f, "expected a mapping {position, in_contact, phase_time}");
      VERTEBRA_RETURN_IF_ERROR(internal::CheckKeys(r, foot, f, {"position", "in_contact", "phase_time", "velocity"}));
      InitialFootState& fs = s.feet[i];
      if (!foot["position"]) return r.Error(f + ".position", "required: [x, y, z] m in I");
      if (!foot["in_contact"]) return r.Error(f + ".in_contact", "required: true or false");
      if (!foot["phase_time"]) return r.Error(f + ".phase_time", "required: time in the current phase [s]");
      VERTEBRA_RETURN_IF_ERROR(r.Vector3(foot["position"], f + ".position", &fs.position));
      VERTEBRA_RETURN_IF_ERROR(ReadBool(r, foot["in_contact"], f + ".in_contact", &fs.in_contact));
      VERTEBRA_RETURN_IF_ERROR(r.Double(foot["phase_time"], f + ".phase_time", &fs.phase_time));
      if (foot["velocity"]) {
        VERTEBRA_RETURN_IF_ERROR(r.Vector3(foot["velocity"], f + ".velocity", &fs.velocity));
        fs.has_velocity = true;
      }
    }
  } catch (const YAML::Exception& e) {
    return InvalidArgument(source + ": malformed initial_state: " + e.what());
  }
  Status v = s.Validate();
  if (!v.ok()) return v.WithContext(source);
  *out = s;
  return Status::Ok();
}

Status ParseInitialStateText(const std::string& text, const std::string& source, InitialState* out) {
  if (text.size() > limits::kMaxStateJsonBytes)
    return InvalidArgument(source + ": " + std::to_string(text.size()) + " bytes, over the limit of " +
                           std::to_string(limits::kMaxStateJsonBytes));
  YAML::Node root;
  VERTEBRA_RETURN_IF_ERROR(internal::LoadYaml(text, source, &root));
  if (root.IsMap() && root["initial_state"]) {
    if (root.size() != 1)
      return InvalidArgument(source + ": expected only the key 'initial_state' (or the block's own keys)");
    return ParseInitialState(root["initial_state"], source, out);
  }
  return ParseInitialState(root, source, out);
}

Status LoadInitialStateFile(const std::string& path, InitialState* out) {
  std::string text;
  VERTEBRA_RETURN_IF_ERROR(ReadRegularFile(path, limits::kMaxStateJsonBytes, "initial state file", &text));
  return ParseInitialStateText(text, path, out);
}

std::string InitialStateToYaml(const InitialState& s) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "base" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "position" << YAML::Value;
  EmitVec(e, s.position);
  e << YAML::Key << "euler" << YAML::Value;
  EmitVec(e, s.euler);
  e << YAML::Key << "velocity" << YAML::Value;
  EmitVec(e, s.velocity);
  e << YAML::Key << "euler_rates" << YAML::Value;
  EmitVec(e, s.euler_rates);
  e << YAML::EndMap;
  if (!s.torso_positions.empty() || !s.torso_velocities.empty()) {
    e << YAML::Key << "torso" << YAML::Value << YAML::BeginMap;
    if (!s.torso_positions.empty()) {
      e << YAML::Key << "positions" << YAML::Value;
      EmitJointValues(e, s.torso_positions);
    }
    if (!s.torso_velocities.empty()) {
      e << YAML::Key << "velocities" << YAML::Value;
      EmitJointValues(e, s.torso_velocities);
    }
    e << YAML::EndMap;
  }
  e << YAML::Key << "feet" << YAML::Value << YAML::BeginMap;
  for (int i = 0; i < kNumFeet; ++i) {
    const InitialFootState& f = s.feet[i];
    e << YAML::Key << kFootNames[i] << YAML::Value << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "position" << YAML::Value;
    EmitVec(e, f.position);
    e << YAML::Key << "in_contact" << YAML::Value << (f.in_contact ? "true" : "false");
    e << YAML::Key << "phase_time" << YAML::Value << Num(f.phase_time);
    if (f.has_velocity) {
      e << YAML::Key << "velocity" << YAML::Value;
      EmitVec(e, f.velocity);
    }
    e << YAML::EndMap;
  }
  e << YAML::EndMap << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

nlohmann::json InitialStateToJson(const InitialState& s) {
  auto v3 = [](const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  nlohmann::json j;
  j["base"] = {{"position", v3(s.position)},
               {"euler", v3(s.euler)},
               {"velocity", v3(s.velocity)},
               {"euler_rates", v3(s.euler_rates)}};
  if (!s.torso_positions.empty()) j["torso"]["positions"] = JointValuesJson(s.torso_positions);
  if (!s.torso_velocities.empty()) j["torso"]["velocities"] = JointValuesJson(s.torso_velocities);
  for (int i = 0; i < kNumFeet; ++i) {
    const InitialFootState& f = s.feet[i];
    nlohmann::json o = {{"position", v3(f.position)}, {"in_contact", f.in_contact}, {"phase_time", f.phase_time}};
    if (f.has_velocity) o["velocity"] = v3(f.velocity);
    j["feet"][kFootNames[i]] = o;
  }
  return j;
}

Status ResolveTorso(const InitialState& s, const RobotModel& m, Eigen::VectorXd* q, Eigen::VectorXd* qd) {
  *q = m.nominal_torso_positions();
  *qd = Eigen::VectorXd::Zero(m.num_torso_joints());
  if (!s.torso_positions.empty())
    VERTEBRA_RETURN_IF_ERROR(ResolveJoints(s.torso_positions, m, Field("torso.positions"), q));
  if (!s.torso_velocities.empty())
    VERTEBRA_RETURN_IF_ERROR(ResolveJoints(s.torso_velocities, m, Field("torso.velocities"), qd));
  return Status::Ok();
}

Status CheckAgainstRobot(const InitialState& s, const RobotModel& m, const Terrain& terrain, bool rigid) {
  Eigen::VectorXd q, qd;
  VERTEBRA_RETURN_IF_ERROR(ResolveTorso(s, m, &q, &qd));
  if (rigid) q = m.nominal_torso_positions();
  // Segment poses in B from the TRBD tree (at nominal torso positions in rigid mode).
  const RigidBodyTree& tree = m.trbd_tree();
  TreeData seg(tree);
  CalcTreePositions(tree, q, &seg);
  const Mat3 R = RotationFromEulerZyx(s.euler);
  for (int i = 0; i < kNumFeet; ++i) {
    const InitialFootState& f = s.feet[i];
    const std::string field = Field(std::string("feet.") + kFootNames[i] + ".position");
    const double h = terrain.Height(f.position.x(), f.position.y());
    if (f.in_contact && std::abs(f.position.z() - h) > kInitialStanceTerrainTolerance)
      return FieldError(field, "stance foot (in_contact: true) is " + Num(f.position.z() - h) +
                                   " m from the terrain (height " + Num(h) + " m), expected within " +
                                   Num(kInitialStanceTerrainTolerance) + " m");
    if (!f.in_contact && f.position.z() < h - kInitialStanceTerrainTolerance)
      return FieldError(field, "swing foot is " + Num(h - f.position.z()) + " m below the terrain");
    const LegInfo& leg = m.leg(i);
    const int segment = leg.segment;
    const Vec3 y = R.transpose() * (f.position - s.position);
    const Vec3 r_SF = seg.R_BS[segment].transpose() * (y - seg.r_BS[segment]);
    const Vec3 d = (r_SF - leg.rom.center).cwiseAbs() - leg.rom.half_extents;
    if (d.maxCoeff() > kInitialRangeOfMotionTolerance) {
      int a = 0;
      d.maxCoeff(&a);
      return FieldError(field, std::string("outside the foot's range of motion: ") + "xyz"[a] + " in its segment frame is " +
                                   Num(r_SF[a]) + " m, the box is " + Num(leg.rom.center[a]) + " +- " +
                                   Num(leg.rom.half_extents[a]) + " m (role file range_of_motion; " +
                                   Num(kInitialRangeOfMotionTolerance) + " m tolerance)");
    }
  }
  return Status::Ok();
}

InitialState RestInitialState(const RobotModel& m, const Terrain& terrain, double x, double y, double yaw) {
  InitialState s;
  s.position = Vec3(x, y, terrain.Height(x, y) + m.nominal_base_height());
  s.euler = Vec3(0.0, 0.0, yaw);
  KinematicsData kin(m);
  CalcForwardKinematics(m, s.euler, s.position, m.nominal_joint_positions(), &kin);
  for (int i = 0; i < kNumFeet; ++i) {
    Vec3 p = FootPosition(m, kin, i);
    p.z() = terrain.Height(p.x(), p.y());
    s.feet[i].position = p;
    s.feet[i].in_contact = true;
    s.feet[i].phase_time = 0.0;
  }
  return s;
}

InitialState InitialStateFromTrajectory(const Trajectory& tr, const std::array<double, kNumFeet>& initial_phase_time,
                                        double t) {
  TrajectorySample smp;
  tr.Sample(t, &smp, Side::kAfter);
  InitialState s;
  s.position = smp.r;
  s.euler = smp.theta;
  s.velocity = smp.r_d;
  s.euler_rates = smp.theta_d;
  s.torso_positions.values.assign(smp.q.data(), smp.q.data() + smp.q.size());
  s.torso_velocities.values.assign(smp.q_d.data(), smp.q_d.data() + smp.q_d.size());
  for (int i = 0; i < kNumFeet; ++i) {
    const ContactPhases& ph = tr.phases(i);
    const int k = ph.PhaseAt(t, Side::kAfter);
    InitialFootState& f = s.feet[i];
    f.position = smp.p[i];
    f.in_contact = ph.InContact(k);
    f.phase_time = CanonicalTime(std::max(0.0, t - ph.StartTime(k) + (k == 0 ? initial_phase_time[i] : 0.0)));
    f.has_velocity = !f.in_contact;
    f.velocity = f.in_contact ? Vec3::Zero() : smp.p_d[i];
  }
  return s;
}

}  // namespace vertebra
