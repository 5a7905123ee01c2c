#include "urdf_graph.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include "vertebra/common/read_file.h"
#include "vertebra/common/limits.h"

namespace vertebra::internal {
namespace {

std::string Num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

Status XmlError(const std::string& path, const std::string& element, const std::string& what) {
  return InvalidArgument("URDF '" + path + "': " + element + ": " + what);
}

std::string Clip(const std::string& s) { return s.size() > 40 ? s.substr(0, 37) + "..." : s; }

// Checks that every listed numeric attribute holds `count` finite numbers
// (count 3 for xyz/rpy, 1 otherwise) of magnitude at most `bound`.
// `required`: a missing attribute is an error (else the URDF default applies).
Status CheckNumbers(const std::string& path, const std::string& where, const tinyxml2::XMLElement* e,
                    std::initializer_list<const char*> attributes, double bound = 1e300,
                    bool required = false) {
  if (e == nullptr) return Status::Ok();
  for (const char* a : attributes) {
    const std::string field = where + " <" + e->Name() + " " + a + ">";
    const char* text = e->Attribute(a);
    if (text == nullptr) {
      if (required) return XmlError(path, field, "attribute missing");
      continue;
    }
    const std::string name(a);
    const int count = (name == "xyz" || name == "rpy") ? 3 : 1;
    std::istringstream ss(text);
    std::string token;
    int n = 0;
    while (ss >> token) {
      char* end = nullptr;
      const double v = std::strtod(token.c_str(), &end);
      if (end == token.c_str() || *end != '\0')
        return XmlError(path, field, "'" + Clip(token) + "' is not a number");
      if (!std::isfinite(v)) return XmlError(path, field, "value '" + Clip(token) + "' is not finite");
      if (std::abs(v) > bound)
        return XmlError(path, field, "value " + Clip(token) + " is outside [-" + Num(bound) + ", " + Num(bound) + "]");
      ++n;
    }
    if (n != count)
      return XmlError(path, field, "expected " + std::to_string(count) + (count == 1 ? " number" : " numbers") +
                                       ", got " + std::to_string(n));
  }
  return Status::Ok();
}

// <inertial>: a mass, and for a positive mass an inertia that is positive
// definite and satisfies the triangle inequality of principal moments
// (I1 + I2 >= I3). Mass 0 with an all-zero inertia marks a massless link.
Status CheckInertial(const std::string& path, const std::string& where, const tinyxml2::XMLElement* in,
                     bool triangle_exempt) {
  using limits::kMaxLinkInertia;
  using limits::kMaxLinkMass;
  VERTEBRA_RETURN_IF_ERROR(CheckNumbers(path, where, in->FirstChildElement("origin"), {"xyz"}, limits::kMaxRobotLength));
  VERTEBRA_RETURN_IF_ERROR(CheckNumbers(path, where, in->FirstChildElement("origin"), {"rpy"}, limits::kMaxAngle));
  const auto* mass = in->FirstChildElement("mass");
  if (mass == nullptr) return XmlError(path, where, "<inertial> has no <mass>");
  VERTEBRA_RETURN_IF_ERROR(CheckNumbers(path, where, mass, {"value"}, kMaxLinkMass, true));
  const double m = mass->DoubleAttribute("value", 0.0);
  if (m < 0.0) return XmlError(path, where + " <mass value>", "negative mass " + Num(m) + " kg");
  const auto* inertia = in->FirstChildElement("inertia");
  if (inertia == nullptr) {
    if (m > 0.0) return XmlError(path, where, "has mass " + Num(m) + " kg but no <inertia>");
    return Status::Ok();
  }
  VERTEBRA_RETURN_IF_ERROR(CheckNumbers(path, where, inertia, {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"},
                                        kMaxLinkInertia, true));
  Mat3 I;
  const double ixx = inertia->DoubleAttribute("ixx"), ixy = inertia->DoubleAttribute("ixy"),
               ixz = inertia->DoubleAttribute("ixz"), iyy = inertia->DoubleAttribute("iyy"),
               iyz = inertia->DoubleAttribute("iyz"), izz = inertia->DoubleAttribute("izz");
  I << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
  if (m == 0.0) {
    if (!I.isZero(0.0))
      return XmlError(path, where + " <inertia>", "a massless link (mass 0) must have an all-zero inertia");
    return Status::Ok();
  }
  Eigen::SelfAdjointEigenSolver<Mat3> es(I);
  const Vec3 e = es.eigenvalues();  // ascending
  const std::string moments = "principal moments " + Num(e(0)) + ", " + Num(e(1)) + ", " + Num(e(2)) + " kg m^2";
  // Positive semi-definite up to rounding: a point mass (all moments 0, e.g.
  // tsid_quadruped's contact links) or a thin rod is a physical limit case.
  const double scale = std::max(1e-12, e.cwiseAbs().maxCoeff());
  if (e(0) < -1e-9 * scale)
    return XmlError(path, where + " <inertia>",
                    "not positive semi-definite (" + moments + ") for mass " + Num(m) + " kg");
  if (!triangle_exempt && e(0) + e(1) < e(2) * (1.0 - 1e-6))
    return XmlError(path, where + " <inertia>",
                    "violates the triangle inequality I1 + I2 >= I3 (" + moments +
                        "); no rigid body has this inertia (list the link under inertia_exceptions in the role "
                        "file to accept it anyway)");
  return Status::Ok();
}

// Structure and numbers, read directly from the XML so that errors name the
// element (urdfdom only reports failure).
Status PreCheck(const std::string& path, const std::string& text, const std::set<std::string>& inertia_exceptions) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS)
    return InvalidArgument("URDF '" + path + "': not well-formed XML: " + std::string(doc.ErrorStr()));
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) return InvalidArgument("URDF '" + path + "': no <robot> element");
  std::set<std::string> links;
  int elements = 0;
  for (auto* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    const char* name = l->Attribute("name");
    if (name == nullptr) return XmlError(path, "<link>", "missing name attribute");
    if (!links.insert(name).second) return XmlError(path, std::string("link '") + name + "'", "defined twice");
    const std::string where = std::string("link '") + name + "'";
    if (auto* in = l->FirstChildElement("inertial"))
      VERTEBRA_RETURN_IF_ERROR(CheckInertial(path, where, in, inertia_exceptions.count(name) > 0));
    if (++elements > limits::kMaxUrdfElements)
      return InvalidArgument("URDF '" + path + "': more than " + std::to_string(limits::kMaxUrdfElements) +
                             " links and joints");
  }
  std::set<std::string> joints, children;
  std::map<std::string, std::string> parent_of;
  std::map<std::string, std::vector<std::string>> children_of;
  for (auto* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char* name = j->Attribute("name");
    if (name == nullptr) return XmlError(path, "<joint>", "missing name attribute");
    const std::string where = std::string("joint '") + name + "'";
    if (!joints.insert(name).second) return XmlError(path, where, "defined twice");
    const auto* p = j->FirstChildElement("parent");
    const auto* c = j->FirstChildElement("child");
    const char* pl = p ? p->Attribute("link") : nullptr;
    const char* cl = c ? c->Attribute("link") : nullptr;
    if (pl == nullptr || cl == nullptr) return XmlError(path, where, "needs <parent link> and <child link>");
    if (!links.count(pl)) return XmlError(path, where, std::string("parent link '") + pl + "' does not exist");
    if (!links.count(cl)) return XmlError(path, where, std::string("child link '") + cl + "' does not exist");
    if (std::string(pl) == cl)
      return FailedPrecondition("URDF '" + path + "': not a tree: " + where + " has link '" + cl +
                                "' as both parent and child (a self-loop)");
    if (++elements > limits::kMaxUrdfElements)
      return InvalidArgument("URDF '" + path + "': more than " + std::to_string(limits::kMaxUrdfElements) +
                             " links and joints");
    children_of[pl].push_back(cl);
    if (parent_of.count(cl))
      return FailedPrecondition("URDF '" + path + "': not a tree: link '" + cl + "' is the child of both joint '" +
                                parent_of[cl] + "' and joint '" + name + "'");
    parent_of[cl] = name;
    VERTEBRA_RETURN_IF_ERROR(CheckNumbers(path, where, j->FirstChildElement("origin"), {"xyz"}, limits::kMaxRobotLength));
    VERTEBRA_RETURN_IF_ERROR(CheckNumbers(path, where, j->FirstChildElement("origin"), {"rpy"}, limits::kMaxAngle));
    VERTEBRA_RETURN_IF_ERROR(CheckNumbers(path, where, j->FirstChildElement("axis"), {"xyz"}));
    VERTEBRA_RETURN_IF_ERROR(CheckNumbers(path, where, j->FirstChildElement("limit"),
                                          {"lower", "upper", "effort", "velocity"}));
    if (const auto* lim = j->FirstChildElement("limit")) {
      if (lim->DoubleAttribute("lower", 0.0) > lim->DoubleAttribute("upper", 0.0))
        return XmlError(path, where + " <limit>", "lower " + Num(lim->DoubleAttribute("lower")) +
                                                      " is above upper " + Num(lim->DoubleAttribute("upper")));
      for (const char* a : {"effort", "velocity"})
        if (lim->DoubleAttribute(a, 0.0) < 0.0) return XmlError(path, where + " <limit " + a + ">", "must be >= 0");
    }
    const char* type = j->Attribute("type");
    const std::string t = type ? type : "";
    if (t == "floating" || t == "planar")
      return XmlError(path, where, "type '" + t + "' is not supported (use fixed, revolute, continuous or prismatic)");
    if (t != "fixed" && t != "revolute" && t != "continuous" && t != "prismatic")
      return XmlError(path, where, "unknown type '" + t + "'");
    // urdfdom rejects these without saying why.
    if ((t == "revolute" || t == "prismatic") && j->FirstChildElement("limit") == nullptr)
      return XmlError(path, where, "type '" + t + "' needs a <limit> element (with effort and velocity)");
  }
  std::vector<std::string> roots;
  for (const auto& l : links)
    if (!parent_of.count(l)) roots.push_back(l);
  if (roots.size() != 1) {
    std::string list;
    for (const auto& r : roots) list += (list.empty() ? "" : ", ") + r;
    return FailedPrecondition("URDF '" + path + "': not a tree: expected exactly one root link, found " +
                              std::to_string(roots.size()) + (roots.empty() ? " (a cycle)" : " (" + list + ")"));
  }
  // Every link must hang below the root: a link on a cycle has a parent but
  // is never reached from the root.
  std::set<std::string> reached{roots[0]};
  std::vector<std::string> stack{roots[0]};
  while (!stack.empty()) {
    const std::string l = stack.back();
    stack.pop_back();
    for (const std::string& c : children_of[l])
      if (reached.insert(c).second) stack.push_back(c);
  }
  for (const auto& l : links)
    if (!reached.count(l))
      return FailedPrecondition("URDF '" + path + "': not a tree: link '" + l + "' is on a cycle of joints (joint '" +
                                parent_of[l] + "'), not below the root link '" + roots[0] + "'");
  return Status::Ok();
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return X;
}

}  // namespace

Result<UrdfGraph> LoadUrdfGraph(const std::string& path, const std::set<std::string>& inertia_exceptions) {
  UrdfGraph g;
  g.path = path;
  {
    VERTEBRA_RETURN_IF_ERROR(ReadRegularFile(path, limits::kMaxUrdfBytes, "URDF", &g.text));
  }
  VERTEBRA_RETURN_IF_ERROR(PreCheck(path, g.text, inertia_exceptions));

  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(g.text);
  } catch (const std::exception& e) {
    return InvalidArgument("URDF '" + path + "': urdfdom failed: " + e.what());
  }
  if (!model) return InvalidArgument("URDF '" + path + "': urdfdom could not parse the file");
  g.root_link = model->getRoot() ? model->getRoot()->name : "";

  for (const auto& [name, link] : model->links_) {
    UrdfLink l;
    l.name = name;
    if (link->inertial) {
      const auto& in = *link->inertial;
      const std::string where = "URDF '" + path + "': link '" + name + "'";
      if (in.mass < 0.0) return InvalidArgument(where + ": negative mass " + std::to_string(in.mass));
      const Eigen::Isometry3d X = ToIsometry(in.origin);
      Mat3 I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      if (in.mass > 0.0) {
        Eigen::SelfAdjointEigenSolver<Mat3> es(I);
        // Point masses and thin rods (zero principal moments) are accepted;
        // a negative principal moment is not.
        const double scale = std::max(1e-12, es.eigenvalues().cwiseAbs().maxCoeff());
        if (es.eigenvalues().minCoeff() < -1e-9 * scale)
          return InvalidArgument(where + ": inertia is not positive semi-definite (eigenvalues " +
                                 std::to_string(es.eigenvalues()(0)) + ", " +
                                 std::to_string(es.eigenvalues()(1)) + ", " +
                                 std::to_string(es.eigenvalues()(2)) + ") for mass " +
                                 std::to_string(in.mass) + " kg");
      }
      l.mass = in.mass;
      l.com = X.translation();
      l.inertia = X.linear() * I * X.linear().transpose();
    }
    g.link_index[name] = static_cast<int>(g.links.size());
    g.links.push_back(l);
  }
  for (const auto& [name, joint] : model->joints_) {
    UrdfJoint j;
    j.name = name;
    switch (joint->type) {
      case urdf::Joint::FIXED: j.type = UrdfJointType::kFixed; break;
      case urdf::Joint::REVOLUTE: j.type = UrdfJointType::kRevolute; break;
      case urdf::Joint::CONTINUOUS: j.type = UrdfJointType::kContinuous; break;
      case urdf::Joint::PRISMATIC: j.type = UrdfJointType::kPrismatic; break;
      default:
        return InvalidArgument("URDF '" + path + "': joint '" + name + "': unsupported type");
    }
    j.parent = joint->parent_link_name;
    j.child = joint->child_link_name;
    j.origin = ToIsometry(joint->parent_to_joint_origin_transform);
    j.axis = Vec3(joint->axis.x, joint->axis.y, joint->axis.z);
    if (j.movable()) {
      if (!(j.axis.norm() > 1e-9))
        return InvalidArgument("URDF '" + path + "': joint '" + name + "': <axis> has zero length");
      j.axis.normalize();
    }
    if (joint->limits) {
      j.has_limit = true;
      j.lower = joint->limits->lower;
      j.upper = joint->limits->upper;
      j.velocity = joint->limits->velocity;
      j.effort = joint->limits->effort;
    }
    g.joint_index[name] = static_cast<int>(g.joints.size());
    g.joints.push_back(j);
  }
  g.adjacency.assign(g.links.size(), {});
  for (int ji = 0; ji < static_cast<int>(g.joints.size()); ++ji) {
    const int p = g.link_index.at(g.joints[ji].parent);
    const int c = g.link_index.at(g.joints[ji].child);
    g.adjacency[p].push_back({ji, c});
    g.adjacency[c].push_back({ji, p});
  }
  return g;
}

}  // namespace vertebra::internal
