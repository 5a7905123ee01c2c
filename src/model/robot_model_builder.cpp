// Builds a RobotModel from a role file and its URDF: validates names and
// numbers, re-roots the URDF tree at the base link, and produces the full
// (CD), TRBD and SRBD trees by lumping links across frozen joints.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <dlfcn.h>

#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "role_file.h"
#include "urdf_graph.h"
#include "vertebra/model/robot_model.h"
#include "vertebra/model/tree_data.h"
#include "vertebra/model/tree_kinematics.h"

namespace vertebra {

using internal::LegSpec;
using internal::RoleSpec;
using internal::UrdfGraph;
using internal::UrdfJoint;
using internal::UrdfJointType;

namespace {

std::string Hash(const std::string& a, const std::string& b) {
  std::uint64_t h = 1469598103934665603ull;
  for (const std::string* s : {&a, &b})
    for (unsigned char c : *s) {
      h ^= c;
      h *= 1099511628211ull;
    }
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// Motion of a URDF joint at position q, as a transform of the joint frame.
Eigen::Isometry3d JointMotion(const UrdfJoint& j, double q) {
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
  if (j.type == UrdfJointType::kRevolute || j.type == UrdfJointType::kContinuous)
    M.linear() = Eigen::AngleAxisd(q, j.axis).toRotationMatrix();
  else if (j.type == UrdfJointType::kPrismatic)
    M.translation() = q * j.axis;
  return M;
}

// Where every link ends up after building a tree: its body and pose in it.
struct LinkPlacement {
  int body = -1;
  Eigen::Isometry3d X_body_link = Eigen::Isometry3d::Identity();
};

struct BuiltTree {
  RigidBodyTree tree;
  std::vector<LinkPlacement> links;  // indexed like UrdfGraph::links
};

// Re-rooted traversal of the URDF graph from `base`. Joints for which
// q_index(j) >= 0 become tree joints; all others are frozen at frozen_q(j).
template <typename QIndex, typename FrozenQ>
BuiltTree BuildTree(const UrdfGraph& g, int base, QIndex q_index, FrozenQ frozen_q) {
  BuiltTree out;
  out.links.assign(g.links.size(), {});
  std::vector<Mat6> inertia;  // per body, in the body frame
  std::vector<TreeBody> bodies;
  std::vector<int> stack{base};
  std::vector<char> seen(g.links.size(), 0);
  std::vector<int> parent_joint(g.links.size(), -1);
  seen[base] = 1;
  bodies.push_back(TreeBody{});
  bodies.back().name = g.links[base].name;
  inertia.push_back(Mat6::Zero());
  out.links[base] = {0, Eigen::Isometry3d::Identity()};
  // Depth-first, so a body's parent is always created before it.
  while (!stack.empty()) {
    const int u = stack.back();
    stack.pop_back();
    const LinkPlacement pu = out.links[u];
    for (const auto& [ji, w] : g.adjacency[u]) {
      if (seen[w]) continue;
      seen[w] = 1;
      const UrdfJoint& j = g.joints[ji];
      const bool forward = g.links[u].name == j.parent;
      const int qi = q_index(ji);
      if (qi < 0) {
        const double q = frozen_q(ji);
        const Eigen::Isometry3d X_uw = forward ? Eigen::Isometry3d(j.origin * JointMotion(j, q))
                                               : Eigen::Isometry3d(JointMotion(j, q).inverse() * j.origin.inverse());
        out.links[w] = {pu.body, pu.X_body_link * X_uw};
      } else {
        TreeBody b;
        b.name = g.links[w].name;
        b.parent = pu.body;
        b.joint.name = j.name;
        b.joint.type = j.type == UrdfJointType::kPrismatic ? JointType::kPrismatic : JointType::kRevolute;
        b.joint.axis = j.axis;
        b.joint.q_index = qi;
        if (forward) {
          b.joint.X_parent_pre = pu.X_body_link * j.origin;
          b.joint.sign = 1.0;
          b.joint.X_post_child = Eigen::Isometry3d::Identity();
        } else {
          b.joint.X_parent_pre = pu.X_body_link;
          b.joint.sign = -1.0;
          b.joint.X_post_child = j.origin.inverse();
        }
        out.links[w] = {static_cast<int>(bodies.size()), Eigen::Isometry3d::Identity()};
        bodies.push_back(b);
        inertia.push_back(Mat6::Zero());
      }
      parent_joint[w] = ji;
      stack.push_back(w);
    }
  }
  // Lump link inertias into their bodies.
  for (std::size_t l = 0; l < g.links.size(); ++l) {
    const auto& link = g.links[l];
    if (link.mass <= 0.0 || out.links[l].body < 0) continue;
    const auto& X = out.links[l].X_body_link;
    const Mat6 I_link = SpatialInertia(link.mass, link.com, link.inertia);
    inertia[out.links[l].body] += TransformInertia(X.linear(), X.translation(), I_link);
  }
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const Mat6& I = inertia[b];
    const double m = I(5, 5);
    bodies[b].mass = m;
    if (m > 0.0) {
      const Mat3 mcx = I.topRightCorner<3, 3>();
      const Vec3 c(mcx(2, 1) / m, mcx(0, 2) / m, mcx(1, 0) / m);
      bodies[b].com = c;
      bodies[b].inertia_com = I.topLeftCorner<3, 3>() - m * Skew(c) * Skew(c).transpose();
    }
    out.tree.AddBody(bodies[b]);
  }
  return out;
}

enum class Role { kFixed, kTorso, kLeg, kLumped };

}  // namespace

// The validating factory; a friend of RobotModel.
class RobotModelBuilder {
 public:
  RobotModelBuilder(RoleSpec spec, UrdfGraph graph) : spec_(std::move(spec)), g_(std::move(graph)) {}
  static Result<RobotModelPtr> FromRoleFile(const std::string& role_path);

 private:
  Result<RobotModelPtr> Build(const std::string& id);

 private:
  Status Error(const std::string& field, const std::string& what) const {
    return InvalidArgument(spec_.path + ": field '" + field + "': " + what);
  }
  Status ClassifyJoints();
  Status MakeJointInfos();
  Status MakeLegs(RobotModel* m, const BuiltTree& full, const BuiltTree& trbd);

  RoleSpec spec_;
  UrdfGraph g_;
  int base_ = -1;
  std::vector<Role> role_;        // per URDF joint
  std::vector<int> full_q_;       // per URDF joint: full-tree q index or -1
  std::vector<double> frozen_q_;  // per URDF joint: nominal position when frozen
  std::vector<std::string> q_names_;
  std::vector<JointInfo> infos_;
};

Status RobotModelBuilder::ClassifyJoints() {
  const int nj = static_cast<int>(g_.joints.size());
  role_.assign(nj, Role::kFixed);
  full_q_.assign(nj, -1);
  frozen_q_.assign(nj, 0.0);
  std::map<std::string, std::string> listed;  // joint -> field that listed it
  auto claim = [&](const std::string& name, const std::string& field, Role role, int q,
                   double nominal) -> Status {
    auto it = g_.joint_index.find(name);
    if (it == g_.joint_index.end())
      return Error(field, "joint '" + name + "' does not exist in URDF '" + g_.path + "'");
    if (listed.count(name))
      return Error(field, "joint '" + name + "' is listed twice (also in " + listed[name] + ")");
    listed[name] = field;
    const UrdfJoint& j = g_.joints[it->second];
    if (!j.movable())
      return Error(field, "joint '" + name + "' is a fixed joint in the URDF; torso and leg joints must move");
    role_[it->second] = role;
    full_q_[it->second] = q;
    frozen_q_[it->second] = nominal;
    return Status::Ok();
  };
  int q = 0;
  for (std::size_t t = 0; t < spec_.torso_joints.size(); ++t, ++q) {
    VERTEBRA_RETURN_IF_ERROR(claim(spec_.torso_joints[t], "torso_joints[" + std::to_string(t) + "]",
                                   Role::kTorso, q, spec_.torso_nominal[t]));
    q_names_.push_back(spec_.torso_joints[t]);
  }
  for (int foot = 0; foot < kNumFeet; ++foot) {
    const LegSpec& leg = spec_.legs[foot];
    for (std::size_t k = 0; k < leg.joints.size(); ++k, ++q) {
      VERTEBRA_RETURN_IF_ERROR(claim(leg.joints[k],
                                     std::string("legs.") + FootName(foot) + ".joints[" + std::to_string(k) + "]",
                                     Role::kLeg, q, leg.nominal[k]));
      q_names_.push_back(leg.joints[k]);
    }
  }
  for (const auto& [name, value] : spec_.lumped_positions) {
    auto it = g_.joint_index.find(name);
    const std::string field = "lumped_joint_positions." + name;
    if (it == g_.joint_index.end()) return Error(field, "joint does not exist in URDF '" + g_.path + "'");
    if (listed.count(name)) return Error(field, "joint is already a torso or leg joint");
    frozen_q_[it->second] = value;
  }
  for (int ji = 0; ji < nj; ++ji)
    if (role_[ji] == Role::kFixed && g_.joints[ji].movable()) role_[ji] = Role::kLumped;
  for (const auto& [name, o] : spec_.limits)
    if (!listed.count(name))
      return Error("joint_limits." + name, "is not a torso or leg joint of this role file");
  return Status::Ok();
}

Status RobotModelBuilder::MakeJointInfos() {
  for (std::size_t q = 0; q < q_names_.size(); ++q) {
    const UrdfJoint& j = g_.joints[g_.joint_index.at(q_names_[q])];
    JointInfo info;
    info.name = j.name;
    info.type = j.type == UrdfJointType::kPrismatic ? JointType::kPrismatic : JointType::kRevolute;
    info.continuous = j.type == UrdfJointType::kContinuous;
    const auto ov = spec_.limits.count(j.name) ? spec_.limits.at(j.name) : internal::LimitOverride{};
    if (!info.continuous) {
      const bool urdf_has_range = j.has_limit && !(j.lower == 0.0 && j.upper == 0.0);
      if (urdf_has_range) {
        info.limits.lower = j.lower;
        info.limits.upper = j.upper;
      }
      if (ov.lower) info.limits.lower = *ov.lower;
      if (ov.upper) info.limits.upper = *ov.upper;
      if (!urdf_has_range && (!ov.lower || !ov.upper))
        return Error("joint_limits." + j.name,
                     "URDF '" + g_.path + "' gives joint '" + j.name +
                         "' no lower/upper position limits (urdfdom reads [0, 0]); set lower and upper here");
      if (info.limits.lower > info.limits.upper)
        return Error("joint_limits." + j.name, "lower limit is above the upper limit");
    } else {
      if (ov.lower) info.limits.lower = *ov.lower;
      if (ov.upper) info.limits.upper = *ov.upper;
    }
    if (j.has_limit && j.velocity > 0.0) info.limits.velocity = j.velocity;
    if (j.has_limit && j.effort > 0.0) info.limits.effort = j.effort;
    if (ov.velocity) info.limits.velocity = *ov.velocity;
    if (ov.effort) info.limits.effort = *ov.effort;
    if (ov.acceleration) info.limits.acceleration = *ov.acceleration;
    infos_.push_back(info);
  }
  // Torso nominal posture inside the joint limits (legs: MakeLegs).
  for (std::size_t t = 0; t < spec_.torso_nominal.size() && t < infos_.size(); ++t) {
    const JointLimits& lim = infos_[t].limits;
    const double v = spec_.torso_nominal[t];
    if (!infos_[t].continuous && (v < lim.lower - 1e-12 || v > lim.upper + 1e-12))
      return Error("torso_nominal[" + std::to_string(t) + "]",
                   "value " + std::to_string(v) + " is outside the limits of joint '" + infos_[t].name + "' [" +
                       std::to_string(lim.lower) + ", " + std::to_string(lim.upper) + "]");
  }
  return Status::Ok();
}

Status RobotModelBuilder::MakeLegs(RobotModel* m, const BuiltTree& full, const BuiltTree& trbd) {
  const int nt = static_cast<int>(spec_.torso_joints.size());
  int q = nt;
  for (int foot = 0; foot < kNumFeet; ++foot) {
    const LegSpec& ls = spec_.legs[foot];
    const std::string field = std::string("legs.") + FootName(foot);
    LegInfo& leg = m->legs_[foot];
    auto fl = g_.link_index.find(ls.foot_link);
    if (fl == g_.link_index.end())
      return Error(field + ".foot.link", "link '" + ls.foot_link + "' does not exist in URDF '" + g_.path + "'");
    leg.foot_link = ls.foot_link;
    leg.foot_offset = ls.foot_offset;
    leg.rom = ls.rom;
    const int n = static_cast<int>(ls.joints.size());
    leg.nominal.resize(n);
    for (int k = 0; k < n; ++k) {
      leg.joints.push_back(q + k);
      leg.nominal[k] = ls.nominal[k];
      const JointLimits& lim = infos_[q + k].limits;
      if (ls.nominal[k] < lim.lower - 1e-12 || ls.nominal[k] > lim.upper + 1e-12)
        return Error(field + ".nominal[" + std::to_string(k) + "]",
                     "value " + std::to_string(ls.nominal[k]) + " is outside the limits of joint '" +
                         ls.joints[k] + "' [" + std::to_string(lim.lower) + ", " + std::to_string(lim.upper) + "]");
    }
    // Walk from the foot's body to the base: the movable joints met must be
    // exactly this leg's joints (foot to hip), then only torso joints.
    const RigidBodyTree& ft = full.tree;
    const LinkPlacement& fp = full.links[fl->second];
    std::vector<int> path;  // full-tree q indices, foot upwards
    for (int b = fp.body; b > 0; b = ft.body(b).parent) path.push_back(ft.body(b).joint.q_index);
    for (int k = 0; k < n; ++k) {
      const int expect = q + n - 1 - k;
      if (k >= static_cast<int>(path.size()) || path[k] != expect) {
        std::string found = k < static_cast<int>(path.size()) ? "'" + q_names_[path[k]] + "'" : "the base link";
        return Error(field + ".joints",
                     "the joints do not reach foot link '" + ls.foot_link + "': going up from the foot, expected joint '" +
                         q_names_[expect] + "' but met " + found);
      }
      const int body = ft.body_of_joint(expect);
      if (ft.body(body).joint.sign < 0.0)
        return Error(field + ".joints[" + std::to_string(n - 1 - k) + "]",
                     "joint '" + q_names_[expect] + "' points from the foot towards the torso; legs must hang from the torso");
    }
    for (std::size_t k = n; k < path.size(); ++k)
      if (path[k] >= nt)
        return Error(field + ".joints", "joint '" + q_names_[path[k]] + "' of another leg lies between this leg and the torso");
    m->foot_body_[foot] = fp.body;
    m->foot_in_body_[foot] = fp.X_body_link * ls.foot_offset;
    // Chain from the segment frame to the foot point.
    const int hip_body = ft.body_of_joint(q);
    leg.chain.joints.clear();
    for (int k = 0; k < n; ++k) {
      const TreeJoint& tj = ft.body(ft.body_of_joint(q + k)).joint;
      LegChainJoint cj;
      cj.X_prev_joint = k == 0 ? tj.X_parent_pre
                               : Eigen::Isometry3d(ft.body(ft.body_of_joint(q + k - 1)).joint.X_post_child * tj.X_parent_pre);
      cj.axis = tj.axis;
      cj.type = tj.type;
      leg.chain.joints.push_back(cj);
    }
    leg.chain.r_last_foot = ft.body(ft.body_of_joint(q + n - 1)).joint.X_post_child * m->foot_in_body_[foot];
    // The segment: the TRBD body holding the hip's parent link.
    const std::string& hip_parent_link = ft.body(ft.body(hip_body).parent).name;
    const LinkPlacement& sp = trbd.links[g_.link_index.at(hip_parent_link)];
    leg.segment = sp.body;
    const LinkPlacement& foot_in_seg = trbd.links[fl->second];
    if (foot_in_seg.body != leg.segment) return Internal(field + ": foot and hip in different segments");
    leg.r_SF_nominal = foot_in_seg.X_body_link * ls.foot_offset;
    // The chain starts in the full-tree body of the hip's parent, whose frame
    // must be the segment frame (legs hang directly from a torso segment).
    const LinkPlacement& hip_parent_in_seg = trbd.links[g_.link_index.at(hip_parent_link)];
    if (!hip_parent_in_seg.X_body_link.isApprox(Eigen::Isometry3d::Identity(), 1e-12)) {
      // Re-express the first chain joint relative to the segment frame.
      leg.chain.joints[0].X_prev_joint = hip_parent_in_seg.X_body_link * leg.chain.joints[0].X_prev_joint;
    }
    q += n;
  }
  return Status::Ok();
}

Result<RobotModelPtr> RobotModelBuilder::Build(const std::string& id) {
  auto bl = g_.link_index.find(spec_.base_link);
  if (bl == g_.link_index.end())
    return Error("base_link", "link '" + spec_.base_link + "' does not exist in URDF '" + g_.path + "'");
  base_ = bl->second;
  VERTEBRA_RETURN_IF_ERROR(ClassifyJoints());
  VERTEBRA_RETURN_IF_ERROR(MakeJointInfos());

  auto model = std::make_shared<RobotModel>();
  RobotModel* m = model.get();
  m->id_ = id;
  m->hash_ = Hash(g_.text, spec_.text);
  m->urdf_path_ = g_.path;
  m->role_path_ = spec_.path;
  m->base_link_ = spec_.base_link;
  m->num_torso_joints_ = static_cast<int>(spec_.torso_joints.size());
  m->joints_ = infos_;
  m->friction_ = spec_.friction;
  m->max_normal_force_ = spec_.max_normal_force;

  const int nt = m->num_torso_joints_;
  BuiltTree full = BuildTree(g_, base_, [&](int ji) { return full_q_[ji]; },
                             [&](int ji) { return frozen_q_[ji]; });
  BuiltTree trbd = BuildTree(g_, base_, [&](int ji) { return role_[ji] == Role::kTorso ? full_q_[ji] : -1; },
                             [&](int ji) { return frozen_q_[ji]; });
  BuiltTree srbd = BuildTree(g_, base_, [&](int) { return -1; }, [&](int ji) { return frozen_q_[ji]; });
  for (const BuiltTree* t : {&full, &trbd, &srbd}) {
    const std::string err = t->tree.Validate();
    if (!err.empty()) return Internal(spec_.path + ": tree construction: " + err);
  }
  if (full.tree.num_joints() != static_cast<int>(q_names_.size()) || trbd.tree.num_joints() != nt)
    return Internal(spec_.path + ": joint count mismatch after tree construction");
  if (!(full.tree.total_mass() > 0.0))
    return Error("urdf", "the robot has no mass (no link has an <inertial> with mass > 0)");
  VERTEBRA_RETURN_IF_ERROR(MakeLegs(m, full, trbd));

  m->q_nominal_.resize(m->num_joints());
  for (int t = 0; t < nt; ++t) m->q_nominal_[t] = spec_.torso_nominal[t];
  for (int foot = 0; foot < kNumFeet; ++foot)
    for (std::size_t k = 0; k < m->legs_[foot].joints.size(); ++k)
      m->q_nominal_[m->legs_[foot].joints[k]] = m->legs_[foot].nominal[k];
  m->full_tree_ = std::move(full.tree);
  m->trbd_tree_ = std::move(trbd.tree);
  m->srbd_tree_ = std::move(srbd.tree);

  // Nominal base height: feet on the ground at nominal posture, base level.
  TreeData data(m->full_tree_);
  CalcTreePositions(m->full_tree_, m->q_nominal_, &data);
  double z = 0.0;
  for (int foot = 0; foot < kNumFeet; ++foot) {
    const int b = m->foot_body_[foot];
    z += (data.r_BS[b] + data.R_BS[b] * m->foot_in_body_[foot]).z();
  }
  m->nominal_base_height_ = -z / kNumFeet;
  return RobotModelPtr(model);
}

Result<RobotModelPtr> RobotModelBuilder::FromRoleFile(const std::string& role_path) {
  Result<RoleSpec> spec = internal::ParseRoleFile(role_path);
  if (!spec.ok()) return spec.status();
  Result<UrdfGraph> graph = internal::LoadUrdfGraph(spec->urdf_path, spec->inertia_exceptions);
  if (!graph.ok()) return graph.status().WithContext(role_path);
  const std::string id = std::filesystem::path(role_path).stem().string();
  RobotModelBuilder b(std::move(spec).value(), std::move(graph).value());
  return b.Build(id);
}

std::vector<std::string> RobotModel::joint_names() const {
  std::vector<std::string> names;
  for (const auto& j : joints_) names.push_back(j.name);
  return names;
}

int RobotModel::FindJoint(const std::string& name) const {
  for (int i = 0; i < num_joints(); ++i)
    if (joints_[i].name == name) return i;
  return -1;
}

namespace {
// The directory of the libvertebra this code runs in (empty if unknown).
std::filesystem::path LibraryDir() {
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&DefaultConfigDir), &info) == 0 || info.dli_fname == nullptr) return {};
  std::error_code ec;
  const std::filesystem::path lib = std::filesystem::canonical(info.dli_fname, ec);
  return ec ? std::filesystem::path() : lib.parent_path();
}

bool SameDir(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code ec;
  return !a.empty() && std::filesystem::equivalent(a, b, ec) && !ec;
}
}  // namespace

// $VERTEBRA_CONFIG_DIR; else, for the library in its build tree, the source
// tree's config/; else the config installed with the library
// (<libdir>/VERTEBRA_LIB_TO_CONFIG_DIR, so a relocated prefix works); else the
// configured install path; else the source tree's.
std::string DefaultConfigDir() {
  if (const char* env = std::getenv("VERTEBRA_CONFIG_DIR"); env && *env) return env;
  const std::filesystem::path lib = LibraryDir();
  const bool in_build_tree = SameDir(lib, VERTEBRA_BUILD_LIBRARY_DIR);
  if (in_build_tree && std::filesystem::exists(VERTEBRA_SOURCE_CONFIG_DIR "/robots")) return VERTEBRA_SOURCE_CONFIG_DIR;
  if (!lib.empty()) {
    const std::filesystem::path installed = (lib / VERTEBRA_LIB_TO_CONFIG_DIR).lexically_normal();
    if (std::filesystem::exists(installed / "robots")) return installed.string();
  }
  if (std::filesystem::exists(VERTEBRA_INSTALL_CONFIG_DIR "/robots")) return VERTEBRA_INSTALL_CONFIG_DIR;
  return VERTEBRA_SOURCE_CONFIG_DIR;
}

Result<std::string> ResolveRobotRoleFile(const std::string& id_or_path) {
  if (id_or_path.empty()) return InvalidArgument("robot: empty robot id");
  const bool is_path = id_or_path.find('/') != std::string::npos ||
                       (id_or_path.size() > 5 && (id_or_path.substr(id_or_path.size() - 5) == ".yaml" ||
                                                  id_or_path.substr(id_or_path.size() - 4) == ".yml"));
  if (is_path) {
    if (!std::filesystem::exists(id_or_path)) return NotFound("robot: role file '" + id_or_path + "' does not exist");
    return id_or_path;
  }
  for (char c : id_or_path)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'))
      return InvalidArgument("robot: id '" + id_or_path + "' may contain only letters, digits, '_' and '-'");
  const std::string path = DefaultConfigDir() + "/robots/" + id_or_path + ".yaml";
  if (!std::filesystem::exists(path))
    return NotFound("robot: unknown robot id '" + id_or_path + "' (no file " + path + ")");
  return path;
}

Result<RobotModelPtr> LoadRobotFromRoleFile(const std::string& role_path) {
  try {
    return RobotModelBuilder::FromRoleFile(role_path);
  } catch (const std::exception& e) {
    return Internal(role_path + ": unexpected error while loading: " + e.what());
  }
}

Result<RobotModelPtr> LoadRobot(const std::string& id_or_path) {
  Result<std::string> path = ResolveRobotRoleFile(id_or_path);
  if (!path.ok()) return path.status();
  return LoadRobotFromRoleFile(*path);
}

}  // namespace vertebra
