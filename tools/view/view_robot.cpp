// vertebra-view generator: the robot's URDF visuals (boxes, cylinders,
// spheres, and meshes whose files are found locally; otherwise the collision
// shape or a bone line), attached to the bodies of model.full_tree(). Poses
// are in the body frame [m].
//
// Mesh files: package://PKG/REST is looked for as P/PKG/REST and P/REST for
// every search folder P (ViewOptions::mesh_paths, then $VERTEBRA_MESH_PATH,
// colon-separated), then as A/PKG/REST for every folder A from the URDF's own
// folder up to /, and A/REST where A is named PKG. A relative name is looked
// for beside the URDF, then in each P; file:// and absolute names as given.
// STL (binary or ASCII), OBJ and COLLADA (.dae) files are inlined whole, up to
// ViewOptions::max_mesh_mb in all; the rest fall back, and the legend says
// which links fell back and why.
#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <queue>
#include <set>

#include <urdf_parser/urdf_parser.h>

#include "view_internal.h"

namespace vertebra::view::internal {
namespace {

namespace fs = std::filesystem;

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


std::string Base64(const std::string& in) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8) |
                       static_cast<unsigned char>(in[i + 2]);
    out += kAlphabet[(v >> 18) & 63], out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63], out += kAlphabet[v & 63];
  }
  if (i < in.size()) {
    unsigned v = static_cast<unsigned char>(in[i]) << 16;
    if (i + 1 < in.size()) v |= static_cast<unsigned char>(in[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63], out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < in.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

// Search folders: the options' first, then $VERTEBRA_MESH_PATH.
std::vector<std::string> SearchFolders(const std::vector<std::string>& given) {
  std::vector<std::string> out = given;
  if (const char* env = std::getenv("VERTEBRA_MESH_PATH"); env && *env) {
    std::string all = env;
    std::size_t start = 0;
    while (start <= all.size()) {
      const std::size_t end = std::min(all.find(':', start), all.size());
      if (end > start) out.push_back(all.substr(start, end - start));
      start = end + 1;
    }
  }
  return out;
}

// The local file a URDF mesh name refers to (rule at the top), or "".
std::string ResolveMesh(const std::string& name, const fs::path& urdf_dir, const std::vector<std::string>& search) {
  std::vector<fs::path> candidates;
  const std::string package = "package://", file = "file://";
  if (name.compare(0, package.size(), package) == 0) {
    const std::string rest_all = name.substr(package.size());
    const std::size_t slash = rest_all.find('/');
    if (slash == std::string::npos) return "";
    const std::string pkg = rest_all.substr(0, slash), rest = rest_all.substr(slash + 1);
    for (const std::string& p : search) {
      candidates.push_back(fs::path(p) / pkg / rest);
      candidates.push_back(fs::path(p) / rest);
    }
    for (fs::path a = fs::absolute(urdf_dir); !a.empty(); a = a.parent_path()) {
      candidates.push_back(a / pkg / rest);
      if (a.filename() == pkg) candidates.push_back(a / rest);
      if (a == a.parent_path()) break;
    }
  } else if (name.compare(0, file.size(), file) == 0) {
    candidates.push_back(name.substr(file.size()));
  } else if (fs::path(name).is_absolute()) {
    candidates.push_back(name);
  } else {
    candidates.push_back(urdf_dir / name);
    for (const std::string& p : search) candidates.push_back(fs::path(p) / name);
  }
  for (const fs::path& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return c.lexically_normal().string();
  }
  return "";
}

std::string MeshFormat(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".stl") return "stl";
  if (ext == ".obj") return "obj";
  if (ext == ".dae") return "dae";
  return "";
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
Visuals BuildVisuals(const RobotModel& model, const ViewOptions& options) {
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
  int boxes = 0, cylinders = 0, spheres = 0, meshes = 0, mesh_as_collision = 0, mesh_as_bone = 0, unattached = 0;
  const fs::path urdf_dir = fs::path(model.urdf_path()).parent_path();
  const std::vector<std::string> search = SearchFolders(options.mesh_paths);
  std::map<std::string, int> mesh_index;  // resolved path -> index in v.meshes
  std::vector<json> mesh_fallbacks;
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
        // A mesh: its fallback first (the first primitive collision shape, else a
        // bone line), used when the file is not found, too large, or unreadable.
        json fb_shape;
        Eigen::Isometry3d X_link_fb = Eigen::Isometry3d::Identity();
        std::string fb_kind = "bone";
        for (const auto& col : link->collision_array) {
          if (col && !(fb_shape = ShapeJson(col->geometry)).is_null()) {
            X_link_fb = ToIso(col->origin);
            fb_kind = "collision";
            break;
          }
        }
        if (fb_shape.is_null()) {
          json ends = json::array();
          for (const auto& [child, r] : children[name]) ends.push_back({r.x(), r.y(), r.z()});
          if (ends.empty()) ends.push_back({0.0, 0.0, -0.05});
          fb_shape = {{"type", "bone"}, {"ends", ends}};
        }
        const auto* mesh = vis->geometry && vis->geometry->type == urdf::Geometry::MESH
                               ? static_cast<const urdf::Mesh*>(vis->geometry.get())
                               : nullptr;
        const std::string file = mesh ? mesh->filename : std::string("(no geometry)");
        std::string reason;
        int index = -1;
        if (mesh) {
          const std::string path = ResolveMesh(mesh->filename, urdf_dir, search);
          const std::string format = path.empty() ? "" : MeshFormat(path);
          if (path.empty()) {
            reason = "file not found";
          } else if (format.empty()) {
            reason = "format not read (STL, OBJ, DAE are)";
          } else if (auto it = mesh_index.find(path); it != mesh_index.end()) {
            index = it->second;
          } else {
            std::error_code ec;
            const auto bytes = fs::file_size(path, ec);
            const double encoded = format == "stl" ? bytes * 4.0 / 3.0 : static_cast<double>(bytes);
            if (ec) {
              reason = "cannot read";
            } else if (v.mesh_bytes + encoded > options.max_mesh_mb * 1e6) {
              reason = "over the " + std::to_string(static_cast<int>(options.max_mesh_mb)) +
                       " MB mesh cap (--mesh-max-mb)";
            } else {
              const std::string text = ReadText(path);
              json entry = {{"name", fs::path(path).filename().string()}, {"format", format},
                            {"bytes", text.size()}};
              if (format == "stl")
                entry["base64"] = Base64(text);
              else
                entry["text"] = text;
              index = static_cast<int>(v.meshes.size());
              mesh_index[path] = index;
              v.meshes.push_back(std::move(entry));
              v.mesh_files.push_back(path);
              v.mesh_bytes += encoded;
              if (std::find(v.loaders.begin(), v.loaders.end(), format) == v.loaders.end())
                v.loaders.push_back(format);
            }
          }
        } else {
          reason = "no geometry";
        }
        if (index >= 0) {
          shape = {{"type", "mesh"}, {"mesh", index}, {"scale", {mesh->scale.x, mesh->scale.y, mesh->scale.z}}};
          kind = "mesh";
          ++meshes;
        } else {
          shape = fb_shape;
          X_link_vis = X_link_fb;
          kind = fb_kind;
          (fb_kind == "collision" ? mesh_as_collision : mesh_as_bone)++;
          v.fallbacks.push_back({{"link", name}, {"file", file}, {"reason", reason},
                                 {"as", fb_kind == "collision" ? "collision shape" : "bone line"}});
        }
        if (kind == "mesh") {
          mesh_fallbacks.push_back({{"shape", fb_shape}, {"pose", PoseJson(X_body_link * X_link_fb)},
                                    {"kind", fb_kind}});
        }
      }
      const std::string type = shape["type"];
      boxes += type == "box" && kind == "visual";
      cylinders += type == "cylinder" && kind == "visual";
      spheres += type == "sphere" && kind == "visual";
      json entry = {{"link", name}, {"body", drawn_index[body]}, {"pose", PoseJson(X_body_link * X_link_vis)},
                    {"shape", shape}, {"color", color}, {"kind", kind}, {"hasColor", mat != nullptr}};
      if (kind == "mesh") {
        entry["fallback"] = mesh_fallbacks.back();
      }
      v.shapes.push_back(std::move(entry));
      drew = true;
    }
    if (drew) ++v.links_drawn;
  }
  v.legend = {{"box", boxes}, {"cylinder", cylinders}, {"sphere", spheres},
              {"mesh", meshes}, {"mesh_as_collision", mesh_as_collision}, {"mesh_as_bone", mesh_as_bone},
              {"links_not_attached", unattached}};
  return v;
}

}  // namespace vertebra::view::internal
