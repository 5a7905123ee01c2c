// vertebra-view generator: the robot's URDF visuals (boxes, cylinders,
// spheres; meshes as collision shapes or bone lines), attached to the bodies of
// model.full_tree(). Poses are in the body frame [m].
#include <algorithm>
#include <map>
#include <queue>
#include <set>

#include <urdf_parser/urdf_parser.h>

#include "view_internal.h"

namespace vertebra::view::internal {
namespace {

Eigen::Isometry3d ToIso(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return X;
}


// A primitive shape as JSON, or null for a mesh.
json ShapeJson(const urdf::GeometrySharedPtr& g) {
  if (!g) return nullptr;
  switch (g->type) {
    case urdf::Geometry::BOX: {
      const auto* b = static_cast<const urdf::Box*>(g.get());
      return {{"type", "box"}, {"size", {b->dim.x, b->dim.y, b->dim.z}}};
    }
    case urdf::Geometry::CYLINDER: {
      const auto* c = static_cast<const urdf::Cylinder*>(g.get());
      return {{"type", "cylinder"}, {"radius", c->radius}, {"length", c->length}};
    }
    case urdf::Geometry::SPHERE: {
      const auto* s = static_cast<const urdf::Sphere*>(g.get());
      return {{"type", "sphere"}, {"radius", s->radius}};
    }
    default:
      return nullptr;
  }
}

}  // namespace

json PoseJson(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  const Vec3 p = X.translation();
  return {Step(p.x(), 1e-5), Step(p.y(), 1e-5), Step(p.z(), 1e-5),
          Step(q.x(), 1e-6), Step(q.y(), 1e-6), Step(q.z(), 1e-6), Step(q.w(), 1e-6)};
}

// Every URDF link with a visual, attached to the full-tree body it is fixed to
// (itself, or one reached through fixed joints in either direction).
Visuals BuildVisuals(const RobotModel& model) {
  Visuals v;
  urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(model.urdf_path());
  if (!urdf) Bad("robot '" + model.id() + "': cannot parse " + model.urdf_path());
  const RigidBodyTree& tree = model.full_tree();
  // Fixed-joint graph: link -> (neighbour, X_link_neighbour).
  std::map<std::string, std::vector<std::pair<std::string, Eigen::Isometry3d>>> fixed;
  std::map<std::string, std::vector<std::pair<std::string, Vec3>>> children;  // for bone lines
  for (const auto& [name, joint] : urdf->joints_) {
    const Eigen::Isometry3d X = ToIso(joint->parent_to_joint_origin_transform);
    children[joint->parent_link_name].push_back({joint->child_link_name, X.translation()});
    if (joint->type == urdf::Joint::FIXED) {
      fixed[joint->parent_link_name].push_back({joint->child_link_name, X});
      fixed[joint->child_link_name].push_back({joint->parent_link_name, X.inverse()});
    }
  }
  std::map<int, int> drawn_index;  // full-tree body -> index in v.bodies
  int boxes = 0, cylinders = 0, spheres = 0, mesh_as_collision = 0, mesh_as_bone = 0, unattached = 0;
  std::vector<std::string> names;
  for (const auto& [name, link] : urdf->links_) names.push_back(name);
  std::sort(names.begin(), names.end());
  for (const std::string& name : names) {
    const urdf::LinkSharedPtr& link = urdf->links_.at(name);
    if (link->visual_array.empty() && !link->visual) continue;
    // Breadth-first through fixed joints to the nearest tree body.
    int body = -1;
    Eigen::Isometry3d X_body_link = Eigen::Isometry3d::Identity();
    std::queue<std::pair<std::string, Eigen::Isometry3d>> todo;  // link, X_link_start
    std::set<std::string> seen{name};
    todo.push({name, Eigen::Isometry3d::Identity()});
    while (!todo.empty() && body < 0) {
      auto [l, X_l_start] = todo.front();
      todo.pop();
      const int b = tree.FindBody(l);
      if (b >= 0) {
        body = b;
        X_body_link = X_l_start;
        break;
      }
      for (const auto& [next, X_l_next] : fixed[l]) {
        if (seen.insert(next).second) todo.push({next, X_l_next.inverse() * X_l_start});
      }
    }
    if (body < 0) {
      ++unattached;
      continue;
    }
    if (!drawn_index.count(body)) {
      drawn_index[body] = static_cast<int>(v.bodies.size());
      v.bodies.push_back(body);
    }
    std::vector<urdf::VisualSharedPtr> visuals = link->visual_array;
    if (visuals.empty()) visuals.push_back(link->visual);
    bool drew = false;
    for (const auto& vis : visuals) {
      if (!vis) continue;
      json color = {0.7, 0.7, 0.7, 1.0};
      urdf::MaterialSharedPtr mat = vis->material;
      if (mat && mat->color.r == 0 && mat->color.g == 0 && mat->color.b == 0 && mat->color.a == 1.0 &&
          urdf->getMaterial(vis->material_name))
        mat = urdf->getMaterial(vis->material_name);
      if (mat) color = {mat->color.r, mat->color.g, mat->color.b, mat->color.a};
      json shape = ShapeJson(vis->geometry);
      Eigen::Isometry3d X_link_vis = ToIso(vis->origin);
      std::string kind = "visual";
      if (shape.is_null()) {
        // A mesh (not shipped): the first primitive collision shape, else a bone line.
        for (const auto& col : link->collision_array) {
          if (col && !(shape = ShapeJson(col->geometry)).is_null()) {
            X_link_vis = ToIso(col->origin);
            kind = "collision";
            break;
          }
        }
        if (shape.is_null()) {
          json ends = json::array();
          for (const auto& [child, r] : children[name]) ends.push_back({r.x(), r.y(), r.z()});
          if (ends.empty()) ends.push_back({0.0, 0.0, -0.05});
          shape = {{"type", "bone"}, {"ends", ends}};
          X_link_vis = Eigen::Isometry3d::Identity();
          kind = "bone";
          ++mesh_as_bone;
        } else {
          ++mesh_as_collision;
        }
      }
      const std::string type = shape["type"];
      boxes += type == "box" && kind == "visual";
      cylinders += type == "cylinder" && kind == "visual";
      spheres += type == "sphere" && kind == "visual";
      v.shapes.push_back({{"link", name}, {"body", drawn_index[body]}, {"pose", PoseJson(X_body_link * X_link_vis)},
                          {"shape", shape}, {"color", color}, {"kind", kind}});
      drew = true;
    }
    if (drew) ++v.links_drawn;
  }
  v.legend = {{"box", boxes}, {"cylinder", cylinders}, {"sphere", spheres},
              {"mesh_as_collision", mesh_as_collision}, {"mesh_as_bone", mesh_as_bone},
              {"links_not_attached", unattached}};
  return v;
}

}  // namespace vertebra::view::internal
