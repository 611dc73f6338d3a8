#include "hs/model/robot_model.hpp"

#include "hs/common/error.hpp"
#include "hs/model/chain.hpp"
#include "mesh_loader.hpp"
#include "model_impl.hpp"

#include <console_bridge/console.h>
#include <kdl_parser/kdl_parser.hpp>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>

namespace hs {

std::string_view to_string(JointType type) {
  switch (type) {
    case JointType::kFixed: return "fixed";
    case JointType::kRevolute: return "revolute";
    case JointType::kContinuous: return "continuous";
    case JointType::kPrismatic: return "prismatic";
  }
  return "?";
}

double Shape::bounding_radius() const {
  switch (type) {
    case ShapeType::kBox: return 0.5 * size.norm();
    case ShapeType::kCylinder: return std::hypot(size.x(), 0.5 * size.y());
    case ShapeType::kSphere: return size.x();
    case ShapeType::kMesh: {
      if (!mesh) return 0.0;
      double r = 0.0;
      for (const auto& v : mesh->vertices) r = std::max(r, static_cast<double>(v.norm()));
      return r;
    }
  }
  return 0.0;
}

namespace {

// Collects what urdfdom and kdl_parser say through console_bridge while we parse.
class CapturedLog : public console_bridge::OutputHandler {
 public:
  CapturedLog() {
    previous_ = console_bridge::getOutputHandler();
    console_bridge::useOutputHandler(this);
  }
  ~CapturedLog() override { console_bridge::useOutputHandler(previous_); }
  CapturedLog(const CapturedLog&) = delete;
  CapturedLog& operator=(const CapturedLog&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages.push_back(text);
  }
  std::vector<std::string> messages;

 private:
  console_bridge::OutputHandler* previous_ = nullptr;
};

Iso3 to_iso(const urdf::Pose& p) {
  Iso3 out = Iso3::Identity();
  double x = 0, y = 0, z = 0, w = 1;
  p.rotation.getQuaternion(x, y, z, w);
  out.linear() = Quat(w, x, y, z).normalized().toRotationMatrix();
  out.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  return out;
}

// Line of the first element <tag name="name">, for messages that name a link or joint.
int find_line(const tinyxml2::XMLDocument& doc, const std::string& name) {
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) return 0;
  for (const auto* e = robot->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
    const char* n = e->Attribute("name");
    if (n != nullptr && name == n) return e->GetLineNum();
  }
  return 0;
}

std::filesystem::path resolve_mesh(const std::string& uri, const std::filesystem::path& root) {
  static const std::string kPackage = "package://";
  static const std::string kFile = "file://";
  if (uri.starts_with(kFile)) return uri.substr(kFile.size());
  if (uri.starts_with(kPackage)) {
    const std::string rest = uri.substr(kPackage.size());
    const auto slash = rest.find('/');
    const std::string package = rest.substr(0, slash);
    const std::string inside = slash == std::string::npos ? "" : rest.substr(slash + 1);
    // the package folder is the URDF's folder or one above it, named like the package
    for (auto dir = std::filesystem::absolute(root); !dir.empty(); dir = dir.parent_path()) {
      if (dir.filename() == package) return dir / inside;
      if (std::filesystem::is_directory(dir / package)) return dir / package / inside;
      if (dir == dir.parent_path()) break;
    }
    return root / inside;  // best effort: relative to the URDF
  }
  const std::filesystem::path p(uri);
  return p.is_absolute() ? p : root / p;
}

Shape make_shape(const urdf::Geometry& g, const urdf::Pose& origin, const std::filesystem::path& mesh_root,
                 MeshLoader& meshes, const std::string& where, std::vector<std::string>& warnings) {
  Shape s;
  s.origin = to_iso(origin);
  switch (g.type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(g);
      s.type = ShapeType::kBox;
      s.size = Vec3(b.dim.x, b.dim.y, b.dim.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(g);
      s.type = ShapeType::kCylinder;
      s.size = Vec3(c.radius, c.length, 0.0);
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& sp = static_cast<const urdf::Sphere&>(g);
      s.type = ShapeType::kSphere;
      s.size = Vec3(sp.radius, 0.0, 0.0);
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(g);
      s.type = ShapeType::kMesh;
      s.mesh_file = m.filename;
      try {
        s.mesh = meshes.load(resolve_mesh(m.filename, mesh_root), Vec3(m.scale.x, m.scale.y, m.scale.z));
      } catch (const InputError& e) {
        warnings.push_back(where + ": " + e.what() + "; drawn and checked as a 5 cm sphere instead");
        s.type = ShapeType::kSphere;
        s.size = Vec3(0.05, 0.0, 0.0);
        s.stand_in = true;
      }
      break;
    }
  }
  return s;
}

}  // namespace

RobotModel::RobotModel() : impl_(std::make_unique<Impl>()) {}
RobotModel::RobotModel(RobotModel&&) noexcept = default;
RobotModel& RobotModel::operator=(RobotModel&&) noexcept = default;
RobotModel::~RobotModel() = default;

RobotModel RobotModel::load_file(const std::filesystem::path& urdf, std::vector<std::string>* warnings) {
  std::ifstream in(urdf, std::ios::binary);
  if (!in) throw InputError({urdf.string()}, "cannot open URDF file");
  std::stringstream ss;
  ss << in.rdbuf();
  return load_string(ss.str(), urdf.string(), urdf.parent_path(), warnings);
}

RobotModel RobotModel::load_string(std::string_view xml, const std::string& source_name,
                                   const std::filesystem::path& mesh_root, std::vector<std::string>* warnings_out) {
  std::vector<std::string> warnings;
  // 1. well-formed XML, with the line of the first error
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    throw InputError({source_name, doc.ErrorLineNum()},
                     std::string("broken URDF (XML): ") + (doc.ErrorStr() ? doc.ErrorStr() : "parse error"));
  }
  if (doc.FirstChildElement("robot") == nullptr)
    throw InputError({source_name, 1}, "broken URDF: expected a <robot> root element");

  // 2. URDF semantics through urdfdom; its complaints come through console_bridge
  RobotModel model;
  model.source_ = source_name;
  model.xml_ = std::string(xml);
  {
    CapturedLog log;
    model.impl_->urdf = urdf::parseURDF(model.xml_);
    if (!model.impl_->urdf) {
      std::string detail = log.messages.empty() ? "urdfdom rejected it" : log.messages.front();
      for (std::size_t i = 1; i < log.messages.size(); ++i) detail += "; " + log.messages[i];
      int line = 0;
      static const std::regex kNamed(R"(\[([^\]]+)\])");
      for (std::sregex_iterator it(detail.begin(), detail.end(), kNamed), end; it != end && line == 0; ++it)
        line = find_line(doc, (*it)[1].str());
      throw InputError({source_name, line}, "broken URDF: " + detail);
    }
    if (!kdl_parser::treeFromUrdfModel(*model.impl_->urdf, model.impl_->tree)) {
      throw InputError({source_name}, "URDF cannot be turned into a kinematic tree: " +
                                          (log.messages.empty() ? std::string("kdl_parser failed") : log.messages.back()));
    }
    for (const auto& m : log.messages)
      if (m.find("inertia") == std::string::npos) warnings.push_back(source_name + ": " + m);
  }
  const urdf::ModelInterface& u = *model.impl_->urdf;
  model.name_ = u.getName();

  // 3. links and joints in tree order (parents first)
  MeshLoader meshes;
  std::map<std::string, int> link_ids;
  std::function<void(const urdf::LinkConstSharedPtr&, int)> add_link = [&](const urdf::LinkConstSharedPtr& l,
                                                                          int parent_joint) {
    const int id = static_cast<int>(model.links_.size());
    link_ids[l->name] = id;
    Link link;
    link.name = l->name;
    link.parent_joint = parent_joint;
    for (const auto& v : l->visual_array) {
      if (!v || !v->geometry) continue;
      Shape s = make_shape(*v->geometry, v->origin, mesh_root, meshes, source_name + ": link " + l->name, warnings);
      if (v->material) {
        s.rgba = Eigen::Vector4f(v->material->color.r, v->material->color.g, v->material->color.b,
                                 v->material->color.a);
      }
      link.visuals.push_back(std::move(s));
    }
    for (const auto& c : l->collision_array) {
      if (!c || !c->geometry) continue;
      link.collisions.push_back(
          make_shape(*c->geometry, c->origin, mesh_root, meshes, source_name + ": link " + l->name, warnings));
    }
    model.links_.push_back(std::move(link));
    if (parent_joint >= 0) model.joints_[static_cast<std::size_t>(parent_joint)].child_link = id;
    for (const auto& child : l->child_links) {
      const urdf::JointConstSharedPtr& uj = child->parent_joint;
      Joint j;
      j.name = uj->name;
      j.parent_link = id;
      j.origin = to_iso(uj->parent_to_joint_origin_transform);
      j.axis = Vec3(uj->axis.x, uj->axis.y, uj->axis.z);
      switch (uj->type) {
        case urdf::Joint::REVOLUTE: j.type = JointType::kRevolute; break;
        case urdf::Joint::CONTINUOUS: j.type = JointType::kContinuous; break;
        case urdf::Joint::PRISMATIC: j.type = JointType::kPrismatic; break;
        case urdf::Joint::FIXED: j.type = JointType::kFixed; break;
        default:
          warnings.push_back(source_name + ": joint " + uj->name + " (floating/planar) is treated as fixed");
          j.type = JointType::kFixed;
      }
      if (j.type != JointType::kFixed) {
        if (j.axis.norm() < 1e-9) throw InputError({source_name, find_line(doc, j.name)}, "joint " + j.name + ": zero axis");
        j.axis.normalize();
      }
      if (uj->limits) {
        j.limits = {uj->limits->lower, uj->limits->upper, uj->limits->velocity, uj->limits->effort};
      }
      if (j.type == JointType::kContinuous) {
        j.limits.lower = -INFINITY;
        j.limits.upper = INFINITY;
      } else if ((j.type == JointType::kRevolute || j.type == JointType::kPrismatic) && j.limits.lower > j.limits.upper) {
        throw InputError({source_name, find_line(doc, j.name)},
                         "joint " + j.name + ": lower limit above upper limit");
      }
      const int jid = static_cast<int>(model.joints_.size());
      model.joints_.push_back(std::move(j));
      model.links_[static_cast<std::size_t>(id)].child_joints.push_back(jid);
      add_link(child, jid);
    }
  };
  add_link(u.getRoot(), -1);

  // 4. variables (actuated joints) and mimic links
  for (std::size_t i = 0; i < model.joints_.size(); ++i) {
    Joint& j = model.joints_[i];
    if (j.type == JointType::kFixed) continue;
    const urdf::JointConstSharedPtr uj = u.getJoint(j.name);
    if (uj->mimic) {
      const auto master = model.joint_index(uj->mimic->joint_name);
      if (!master) {
        throw InputError({source_name, find_line(doc, j.name)},
                         "joint " + j.name + " mimics unknown joint " + uj->mimic->joint_name);
      }
      j.mimic = Mimic{*master, uj->mimic->multiplier, uj->mimic->offset};
      continue;
    }
    j.variable = static_cast<int>(model.variables_.size());
    model.variables_.push_back(static_cast<int>(i));
    model.variable_names_.push_back(j.name);
  }
  for (auto& j : model.joints_) {
    if (!j.mimic) continue;
    const Joint& master = model.joints_[static_cast<std::size_t>(j.mimic->master)];
    if (master.mimic) {
      throw InputError({source_name, find_line(doc, j.name)},
                       "joint " + j.name + " mimics " + master.name + ", which mimics another joint");
    }
    if (master.type == JointType::kFixed) {
      throw InputError({source_name, find_line(doc, j.name)},
                       "joint " + j.name + " mimics " + master.name + ", which is fixed");
    }
  }

  // 5. adjacency for self-collision: path between two links crosses only geometry-free links, or
  //    only fixed joints
  const std::size_t n = model.links_.size();
  auto& adj = model.impl_->adjacent;
  adj.assign(n, std::vector<char>(n, 0));
  const auto path_to_root = [&](int link) {
    std::vector<int> links{link};
    while (model.links_[static_cast<std::size_t>(links.back())].parent_joint >= 0)
      links.push_back(model.joints_[static_cast<std::size_t>(model.links_[static_cast<std::size_t>(links.back())].parent_joint)].parent_link);
    return links;
  };
  for (std::size_t a = 0; a < n; ++a) {
    const auto pa = path_to_root(static_cast<int>(a));
    for (std::size_t b = a + 1; b < n; ++b) {
      const auto pb = path_to_root(static_cast<int>(b));
      // lowest common ancestor
      int lca = -1;
      for (int x : pa)
        if (std::find(pb.begin(), pb.end(), x) != pb.end()) {
          lca = x;
          break;
        }
      std::vector<int> path;  // links strictly between a and b
      bool all_fixed = true;
      for (const auto* side : {&pa, &pb}) {
        for (int x : *side) {
          if (x == lca) break;
          const int pj = model.links_[static_cast<std::size_t>(x)].parent_joint;
          if (model.joints_[static_cast<std::size_t>(pj)].type != JointType::kFixed) all_fixed = false;
          if (x != static_cast<int>(a) && x != static_cast<int>(b)) path.push_back(x);
        }
      }
      if (lca != static_cast<int>(a) && lca != static_cast<int>(b)) path.push_back(lca);
      bool geometry_free = true;
      for (int x : path)
        if (!model.links_[static_cast<std::size_t>(x)].collisions.empty()) geometry_free = false;
      adj[a][b] = adj[b][a] = (geometry_free || all_fixed) ? 1 : 0;
    }
  }

  if (warnings_out) warnings_out->insert(warnings_out->end(), warnings.begin(), warnings.end());
  return model;
}

std::optional<int> RobotModel::link_index(std::string_view name) const {
  for (std::size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == name) return static_cast<int>(i);
  return std::nullopt;
}

std::optional<int> RobotModel::joint_index(std::string_view name) const {
  for (std::size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].name == name) return static_cast<int>(i);
  return std::nullopt;
}

int RobotModel::require_link(std::string_view name) const {
  if (auto i = link_index(name)) return *i;
  throw InputError({source_}, "robot model has no link '" + std::string(name) + "'");
}

std::optional<int> RobotModel::variable_index(std::string_view joint_name) const {
  for (std::size_t i = 0; i < variable_names_.size(); ++i)
    if (variable_names_[i] == joint_name) return static_cast<int>(i);
  return std::nullopt;
}

const JointLimits& RobotModel::variable_limits(int variable) const {
  return joints_[static_cast<std::size_t>(variables_[static_cast<std::size_t>(variable)])].limits;
}

VecX RobotModel::zero_state() const { return clamp(VecX::Zero(num_variables())); }

VecX RobotModel::clamp(const VecX& q) const {
  HS_ASSERT(q.size() == num_variables(), "joint vector of the wrong size");
  VecX out = q;
  for (int i = 0; i < num_variables(); ++i) {
    const auto& l = variable_limits(i);
    out[i] = std::clamp(out[i], l.lower, l.upper);
  }
  return out;
}

std::vector<int> RobotModel::subtree_variables(int link, bool with_parent_joint) const {
  std::vector<int> out;
  const auto add_joint = [&](int j) {
    const int v = joints_[static_cast<std::size_t>(j)].variable;
    if (v >= 0) out.push_back(v);
  };
  if (with_parent_joint && links_[static_cast<std::size_t>(link)].parent_joint >= 0)
    add_joint(links_[static_cast<std::size_t>(link)].parent_joint);
  std::vector<int> stack{link};
  while (!stack.empty()) {
    const int l = stack.back();
    stack.pop_back();
    for (int j : links_[static_cast<std::size_t>(l)].child_joints) {
      add_joint(j);
      stack.push_back(joints_[static_cast<std::size_t>(j)].child_link);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

double RobotModel::joint_value(const VecX& q, int joint) const {
  const Joint& j = joints_[static_cast<std::size_t>(joint)];
  if (j.type == JointType::kFixed) return 0.0;
  if (j.mimic) {
    const Joint& m = joints_[static_cast<std::size_t>(j.mimic->master)];
    return j.mimic->multiplier * q[m.variable] + j.mimic->offset;
  }
  return q[j.variable];
}

namespace {
Iso3 joint_motion(const Joint& j, double value) {
  Iso3 m = Iso3::Identity();
  if (j.type == JointType::kPrismatic) m.translation() = j.axis * value;
  else if (j.type != JointType::kFixed) m.linear() = Eigen::AngleAxisd(value, j.axis).toRotationMatrix();
  return m;
}
}  // namespace

void RobotModel::link_poses(const VecX& q, std::vector<Iso3>& out) const {
  HS_ASSERT(q.size() == num_variables(), "joint vector of the wrong size");
  out.resize(links_.size());
  out[0] = Iso3::Identity();
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const Joint& j = joints_[i];
    out[static_cast<std::size_t>(j.child_link)] =
        out[static_cast<std::size_t>(j.parent_link)] * j.origin * joint_motion(j, joint_value(q, static_cast<int>(i)));
  }
}

Iso3 RobotModel::relative_pose(const VecX& q, int link, int from) const {
  std::vector<Iso3> poses;
  link_poses(q, poses);
  return poses[static_cast<std::size_t>(from)].inverse() * poses[static_cast<std::size_t>(link)];
}

bool RobotModel::adjacent(int link_a, int link_b) const {
  if (link_a == link_b) return true;
  return impl_->adjacent[static_cast<std::size_t>(link_a)][static_cast<std::size_t>(link_b)] != 0;
}

}  // namespace hs
