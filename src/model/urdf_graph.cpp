#include "urdf_graph.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

namespace vertebra::internal {
namespace {

Status XmlError(const std::string& path, const std::string& element, const std::string& what) {
  return InvalidArgument("URDF '" + path + "': " + element + ": " + what);
}

// Checks that every listed numeric attribute holds finite numbers.
Status CheckNumbers(const std::string& path, const std::string& where, const tinyxml2::XMLElement* e,
                    std::initializer_list<const char*> attributes) {
  if (e == nullptr) return Status::Ok();
  for (const char* a : attributes) {
    const char* text = e->Attribute(a);
    if (text == nullptr) continue;
    std::istringstream ss(text);
    std::string token;
    while (ss >> token) {
      char* end = nullptr;
      const double v = std::strtod(token.c_str(), &end);
      if (end == token.c_str() || *end != '\0')
        return XmlError(path, where + " <" + e->Name() + " " + a + ">", "'" + token + "' is not a number");
      if (!std::isfinite(v))
        return XmlError(path, where + " <" + e->Name() + " " + a + ">", "value '" + token + "' is not finite");
    }
  }
  return Status::Ok();
}

// Structure and numbers, read directly from the XML so that errors name the
// element (urdfdom only reports failure).
Status PreCheck(const std::string& path, const std::string& text) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS)
    return InvalidArgument("URDF '" + path + "': not well-formed XML: " + std::string(doc.ErrorStr()));
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) return InvalidArgument("URDF '" + path + "': no <robot> element");
  std::set<std::string> links;
  for (auto* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    const char* name = l->Attribute("name");
    if (name == nullptr) return XmlError(path, "<link>", "missing name attribute");
    if (!links.insert(name).second) return XmlError(path, std::string("link '") + name + "'", "defined twice");
    const std::string where = std::string("link '") + name + "'";
    if (auto* in = l->FirstChildElement("inertial")) {
      VERTEBRA_RETURN_IF_ERROR(CheckNumbers(path, where, in->FirstChildElement("origin"), {"xyz", "rpy"}));
      VERTEBRA_RETURN_IF_ERROR(CheckNumbers(path, where, in->FirstChildElement("mass"), {"value"}));
      VERTEBRA_RETURN_IF_ERROR(CheckNumbers(path, where, in->FirstChildElement("inertia"),
                                            {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}));
      const auto* mass = in->FirstChildElement("mass");
      const double m = mass ? mass->DoubleAttribute("value", 0.0) : 0.0;
      if (m > 0.0 && in->FirstChildElement("inertia") == nullptr)
        return XmlError(path, where, "has mass " + std::to_string(m) + " kg but no <inertia>");
    }
  }
  std::set<std::string> joints, children;
  std::map<std::string, std::string> parent_of;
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
    if (parent_of.count(cl))
      return FailedPrecondition("URDF '" + path + "': not a tree: link '" + cl + "' is the child of both joint '" +
                                parent_of[cl] + "' and joint '" + name + "'");
    parent_of[cl] = name;
    VERTEBRA_RETURN_IF_ERROR(CheckNumbers(path, where, j->FirstChildElement("origin"), {"xyz", "rpy"}));
    VERTEBRA_RETURN_IF_ERROR(CheckNumbers(path, where, j->FirstChildElement("axis"), {"xyz"}));
    VERTEBRA_RETURN_IF_ERROR(CheckNumbers(path, where, j->FirstChildElement("limit"),
                                          {"lower", "upper", "effort", "velocity"}));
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

Result<UrdfGraph> LoadUrdfGraph(const std::string& path) {
  UrdfGraph g;
  g.path = path;
  {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
      return InvalidArgument("URDF '" + path + "': is a directory, not a file");
    std::ifstream in(path);
    if (!in) return NotFound("URDF '" + path + "': cannot be opened");
    std::stringstream ss;
    ss << in.rdbuf();
    g.text = ss.str();
  }
  VERTEBRA_RETURN_IF_ERROR(PreCheck(path, g.text));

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
