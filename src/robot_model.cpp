#include "setik/robot_model.hpp"

#include <console_bridge/console.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <urdf_parser/urdf_parser.h>

#include "setik/error.hpp"
#include "setik/mesh_loader.hpp"
#include "setik/numeric.hpp"

namespace setik {
namespace {


// Collects urdfdom's console_bridge messages so that they end up in our error message instead
// of being printed to the terminal.
class CapturingOutputHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

std::mutex& parserMutex() {
  static std::mutex m;
  return m;
}

Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return X;
}

// Turns URDF geometry into Shapes: primitives directly, meshes through the mesh loader (each
// file and scale loaded once per URDF).
class GeometryReader {
 public:
  GeometryReader(std::string source, const UrdfLoadOptions& options) : source_(std::move(source)), options_(options) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(source_, ec))
      urdf_dir_ = std::filesystem::absolute(source_, ec).parent_path().string();
    package_path_ = options.package_path;
    if (options.use_ros_package_path)
      for (auto& d : rosPackagePath()) package_path_.push_back(d);
  }

  std::optional<Shape> toShape(const urdf::GeometrySharedPtr& g, const urdf::Pose& origin, const std::string& link,
                               const char* kind) {
    if (!g) return std::nullopt;
    const Eigen::Isometry3d X = toIsometry(origin);
    switch (g->type) {
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(*g);
        return Shape::box(Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z), X);
      }
      case urdf::Geometry::SPHERE:
        return Shape::sphere(static_cast<const urdf::Sphere&>(*g).radius, X);
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(*g);
        return Shape::cylinder(c.radius, c.length, X);
      }
      case urdf::Geometry::MESH: {
        if (!options_.load_meshes) return std::nullopt;
        const auto& m = static_cast<const urdf::Mesh&>(*g);
        const std::string field = "link '" + link + "' " + kind + " mesh '" + m.filename + "'";
        const Eigen::Vector3d scale(m.scale.x, m.scale.y, m.scale.z);
        if (!scale.allFinite() || (scale.array() == 0.0).any())
          throw Error(source_, field, "scale must be finite and non-zero");
        std::string file;
        try {
          file = resolveMeshUri(m.filename, urdf_dir_, package_path_);
        } catch (const Error& e) {
          throw Error(source_, field, e.what());
        }
        auto key = std::make_pair(file, std::array<double, 3>{scale.x(), scale.y(), scale.z()});
        auto it = cache_.find(key);
        if (it == cache_.end()) {
          try {
            it = cache_.emplace(key, loadMeshFile(file, scale)).first;
          } catch (const Error& e) {
            throw Error(source_, field, e.what());
          }
        }
        return Shape::fromMesh(it->second, X);
      }
    }
    return std::nullopt;
  }

  template <class Elements>
  std::vector<Shape> shapesOf(const Elements& elements, const std::string& link, const char* kind) {
    std::vector<Shape> out;
    for (const auto& e : elements) {
      if (!e) continue;
      if (auto s = toShape(e->geometry, e->origin, link, kind)) out.push_back(*s);
    }
    return out;
  }

  // A link's collision and visual geometry, posed by X (link frame -> destination frame).
  void appendLinkGeometry(const urdf::Link& ul, const Eigen::Isometry3d& X, ChainLink& cl) {
    auto add = [&](std::vector<Shape> shapes, std::vector<Shape>& to) {
      for (Shape& sh : shapes) {
        sh.X_parent_shape = X * sh.X_parent_shape;
        to.push_back(std::move(sh));
      }
    };
    if (!ul.collision_array.empty()) add(shapesOf(ul.collision_array, ul.name, "collision"), cl.collision);
    else if (ul.collision) add(shapesOf(std::vector{ul.collision}, ul.name, "collision"), cl.collision);
    if (!ul.visual_array.empty()) add(shapesOf(ul.visual_array, ul.name, "visual"), cl.visual);
    else if (ul.visual) add(shapesOf(std::vector{ul.visual}, ul.name, "visual"), cl.visual);
  }

 private:
  std::string source_, urdf_dir_;
  const UrdfLoadOptions& options_;
  std::vector<std::string> package_path_;
  std::map<std::pair<std::string, std::array<double, 3>>, TriangleMeshPtr> cache_;
};

// The motion of a joint held at 0 (clamped into its limits): the pose of its child's frame in
// the joint frame.
Eigen::Isometry3d jointAtRest(const urdf::Joint& j) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
  if (!axis.allFinite() || axis.norm() < 1e-12) return X;
  axis.normalize();
  double q = 0.0;
  if (j.limits && (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::PRISMATIC) &&
      std::isfinite(j.limits->lower) && std::isfinite(j.limits->upper) && j.limits->lower <= j.limits->upper)
    q = std::clamp(0.0, j.limits->lower, j.limits->upper);
  if (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS) X.linear() = Eigen::AngleAxisd(q, axis).toRotationMatrix();
  if (j.type == urdf::Joint::PRISMATIC) X.translation() = q * axis;
  return X;
}

// Attaches to `cl` the geometry of every link below `ul` that is not on the chain.
void attachOffChain(GeometryReader& reader, const urdf::Link& ul, const Eigen::Isometry3d& X_cl_ul,
                    const std::set<std::string>& on_chain, ChainLink& cl) {
  for (const auto& child : ul.child_links) {
    if (!child || on_chain.count(child->name) || !child->parent_joint) continue;
    const Eigen::Isometry3d X = X_cl_ul * toIsometry(child->parent_joint->parent_to_joint_origin_transform) *
                                jointAtRest(*child->parent_joint);
    if (!X.matrix().allFinite()) continue;
    reader.appendLinkGeometry(*child, X, cl);
    attachOffChain(reader, *child, X, on_chain, cl);
  }
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

void collectLeaves(const urdf::LinkConstSharedPtr& link, std::vector<std::string>& leaves) {
  if (link->child_links.empty()) {
    leaves.push_back(link->name);
    return;
  }
  for (const auto& c : link->child_links) collectLeaves(c, leaves);
}

void requireFinite(const std::string& source, const std::string& what, double v) {
  if (!std::isfinite(v)) throw Error(source, what, "is not a finite number");
}

// Checks that links and joints form one tree before urdfdom sees them: urdfdom's messages for
// these cases are vague (and it leaks on some of its error paths).
void checkTreeStructure(const tinyxml2::XMLElement& robot, const std::string& source) {
  std::map<std::string, int> parents;  // link name -> number of parent joints
  for (const auto* l = robot.FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    const char* name = l->Attribute("name");
    if (!name || !*name) throw Error(source, "link (line " + std::to_string(l->GetLineNum()) + ")", "has no name");
    if (!parents.emplace(name, 0).second) throw Error(source, std::string("link '") + name + "'", "is defined twice");
  }
  if (parents.empty()) throw Error(source, "", "the robot has no <link>");
  std::map<std::string, std::string> parent_of;  // child link -> parent link
  for (const auto* j = robot.FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char* name = j->Attribute("name");
    const std::string field = name ? std::string("joint '") + name + "'"
                                   : "joint (line " + std::to_string(j->GetLineNum()) + ")";
    if (!name || !*name) throw Error(source, field, "has no name");
    const auto* p = j->FirstChildElement("parent");
    const auto* c = j->FirstChildElement("child");
    const char* pl = p ? p->Attribute("link") : nullptr;
    const char* cl = c ? c->Attribute("link") : nullptr;
    if (!pl || !cl) throw Error(source, field, "needs <parent link=...> and <child link=...>");
    if (!parents.count(pl)) throw Error(source, field, std::string("parent link '") + pl + "' is not defined");
    if (!parents.count(cl)) throw Error(source, field, std::string("child link '") + cl + "' is not defined");
    if (++parents[cl] > 1) throw Error(source, field, std::string("link '") + cl + "' has more than one parent joint (a loop)");
    parent_of[cl] = pl;
  }
  std::vector<std::string> roots;
  for (const auto& [name, count] : parents)
    if (count == 0) roots.push_back(name);
  if (roots.size() != 1)
    throw Error(source, "", roots.empty() ? "no root link: the joints form a loop"
                                          : "more than one root link (" + joinNames(roots) + ")");
  for (const auto& [child, unused] : parent_of) {  // every link must reach the root
    std::string l = child;
    for (std::size_t steps = 0; parent_of.count(l); ++steps) {
      if (steps > parents.size()) throw Error(source, "link '" + child + "'", "is part of a kinematic loop");
      l = parent_of[l];
    }
  }
}

}  // namespace

const char* toString(JointType type) {
  switch (type) {
    case JointType::Fixed: return "fixed";
    case JointType::Revolute: return "revolute";
    case JointType::Continuous: return "continuous";
    case JointType::Prismatic: return "prismatic";
  }
  return "unknown";
}

RobotModel RobotModel::fromUrdfFile(const std::string& path, const std::string& base,
                                    const std::string& tip, const UrdfLoadOptions& options) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(path, "", "is a directory, not a URDF file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, "", "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw Error(path, "", "cannot read file");
  return fromUrdfString(ss.str(), path, base, tip, options);
}

RobotModel RobotModel::fromUrdfString(const std::string& xml, const std::string& source,
                                      const std::string& base, const std::string& tip,
                                      const UrdfLoadOptions& options) {
  if (xml.find_first_not_of(" \t\r\n") == std::string::npos) throw Error(source, "", "file is empty");
  if (xml.find('\0') != std::string::npos) throw Error(source, "", "binary data, not a URDF XML file");
  {
    tinyxml2::XMLDocument doc;
    if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
      throw Error(source, "", std::string("malformed XML at line ") +
                                  std::to_string(doc.ErrorLineNum()) + ": " + doc.ErrorStr());
    }
    const auto* root = doc.RootElement();
    if (!root || std::string(root->Name()) != "robot") {
      throw Error(source, "", std::string("not a URDF: root element is <") +
                                  (root ? root->Name() : "") + ">, expected <robot>");
    }
    checkTreeStructure(*root, source);
  }

  urdf::ModelInterfaceSharedPtr urdf_model;
  std::string parser_messages;
  {
    std::lock_guard<std::mutex> lock(parserMutex());
    CapturingOutputHandler handler;
    console_bridge::useOutputHandler(&handler);
    try {
      urdf_model = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      handler.messages += std::string(handler.messages.empty() ? "" : "; ") + e.what();
    }
    console_bridge::restorePreviousOutputHandler();
    parser_messages = handler.messages;
  }
  if (!urdf_model) {
    throw Error(source, "", "invalid URDF" + (parser_messages.empty() ? std::string() : ": " + parser_messages));
  }

  urdf::LinkConstSharedPtr base_link =
      base.empty() ? urdf_model->getRoot() : urdf_model->getLink(base);
  if (!base_link) throw Error(source, "base link", "no link named '" + base + "'");

  urdf::LinkConstSharedPtr tip_link;
  if (tip.empty()) {
    std::vector<std::string> leaves;
    collectLeaves(base_link, leaves);
    if (leaves.size() != 1) {
      throw Error(source, "tip link",
                  "ambiguous: the tree below '" + base_link->name + "' has " +
                      std::to_string(leaves.size()) + " leaves (" + joinNames(leaves) +
                      "); choose one as the tip");
    }
    tip_link = urdf_model->getLink(leaves.front());
  } else {
    tip_link = urdf_model->getLink(tip);
    if (!tip_link) throw Error(source, "tip link", "no link named '" + tip + "'");
  }

  // Walk from the tip up to the base.
  std::vector<urdf::LinkConstSharedPtr> path;
  for (auto l = tip_link; l; l = l->getParent()) {
    path.push_back(l);
    if (l->name == base_link->name) break;
  }
  if (path.back()->name != base_link->name) {
    throw Error(source, "tip link",
                "'" + tip_link->name + "' is not below base link '" + base_link->name + "'");
  }
  std::reverse(path.begin(), path.end());

  std::set<std::string> on_chain;
  for (const auto& l : path) on_chain.insert(l->name);
  GeometryReader geometry(source, options);
  std::vector<ChainLink> links;
  std::vector<JointInfo> joints;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const auto& ul = *path[i];
    ChainLink cl;
    cl.name = ul.name;
    geometry.appendLinkGeometry(ul, Eigen::Isometry3d::Identity(), cl);
    if (options.attach_off_chain_geometry) attachOffChain(geometry, ul, Eigen::Isometry3d::Identity(), on_chain, cl);
    if (i > 0) {
      const auto& uj = *ul.parent_joint;
      const std::string jfield = "joint '" + uj.name + "'";
      cl.joint_name = uj.name;
      cl.X_parent_joint = toIsometry(uj.parent_to_joint_origin_transform);
      for (double v : {cl.X_parent_joint.translation().x(), cl.X_parent_joint.translation().y(),
                       cl.X_parent_joint.translation().z()})
        requireFinite(source, jfield + " origin", v);
      switch (uj.type) {
        case urdf::Joint::FIXED: cl.joint_type = JointType::Fixed; break;
        case urdf::Joint::REVOLUTE: cl.joint_type = JointType::Revolute; break;
        case urdf::Joint::CONTINUOUS: cl.joint_type = JointType::Continuous; break;
        case urdf::Joint::PRISMATIC: cl.joint_type = JointType::Prismatic; break;
        default:
          throw Error(source, jfield, "unsupported joint type (only revolute, continuous, prismatic and fixed)");
      }
      if (cl.joint_type != JointType::Fixed) {
        Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
        if (!axis.allFinite() || axis.norm() < 1e-12)
          throw Error(source, jfield + " axis", "must be a non-zero finite vector");
        cl.axis_J = axis.normalized();
        JointInfo ji;
        ji.name = uj.name;
        ji.type = cl.joint_type;
        ji.link_index = static_cast<int>(i);
        ji.lower = -kInf;
        ji.upper = kInf;
        ji.velocity = kInf;
        if (uj.limits) {
          if (cl.joint_type != JointType::Continuous) {
            requireFinite(source, jfield + " limit lower", uj.limits->lower);
            requireFinite(source, jfield + " limit upper", uj.limits->upper);
            if (uj.limits->lower > uj.limits->upper)
              throw Error(source, jfield + " limit", "lower is greater than upper");
            ji.lower = uj.limits->lower;
            ji.upper = uj.limits->upper;
            ji.has_position_limits = true;
          }
          if (std::isnan(uj.limits->velocity) || uj.limits->velocity < 0)
            throw Error(source, jfield + " limit velocity", "must be a non-negative number");
          if (uj.limits->velocity > 0) ji.velocity = uj.limits->velocity;
        } else if (cl.joint_type != JointType::Continuous) {
          throw Error(source, jfield, "a revolute or prismatic joint needs a <limit>");
        }
        cl.joint_index = static_cast<int>(joints.size());
        joints.push_back(ji);
      }
    }
    links.push_back(std::move(cl));
  }
  return RobotModel(urdf_model->getName(), std::move(links), std::move(joints), source);
}

RobotModel::RobotModel(std::string name, std::vector<ChainLink> links, std::vector<JointInfo> joints,
                       std::string source)
    : name_(std::move(name)), source_(std::move(source)), links_(std::move(links)), joints_(std::move(joints)) {
  if (links_.empty()) throw Error("RobotModel", "links", "a chain needs at least one link");
  const auto n = static_cast<Eigen::Index>(joints_.size());
  lower_.resize(n);
  upper_.resize(n);
  velocity_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    lower_[i] = joints_[static_cast<std::size_t>(i)].lower;
    upper_[i] = joints_[static_cast<std::size_t>(i)].upper;
    velocity_[i] = joints_[static_cast<std::size_t>(i)].velocity;
  }
}

bool RobotModel::hasGeometry() const {
  for (const auto& l : links_)
    if (!l.collision.empty() || !l.visual.empty()) return true;
  return false;
}

std::optional<int> RobotModel::findLink(std::string_view name) const {
  for (std::size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == name) return static_cast<int>(i);
  return std::nullopt;
}

int RobotModel::linkIndex(std::string_view name) const {
  if (auto i = findLink(name)) return *i;
  std::vector<std::string> names;
  for (const auto& l : links_) names.push_back(l.name);
  throw Error(name_, "link '" + std::string(name) + "'", "not on the chain (" + joinNames(names) + ")");
}

std::optional<int> RobotModel::findJoint(std::string_view name) const {
  for (std::size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].name == name) return static_cast<int>(i);
  return std::nullopt;
}

int RobotModel::jointIndex(std::string_view name) const {
  if (auto i = findJoint(name)) return *i;
  std::vector<std::string> names;
  for (const auto& j : joints_) names.push_back(j.name);
  throw Error(name_, "joint '" + std::string(name) + "'", "not a movable joint of the chain (" + joinNames(names) + ")");
}

}  // namespace setik
