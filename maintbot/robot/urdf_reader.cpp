#include "maintbot/robot/urdf_reader.hpp"

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <tinyxml.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <numbers>
#include <set>
#include <sstream>

#include "maintbot/core/error.hpp"

namespace maintbot::robot {
namespace {

namespace fs = std::filesystem;

// Line of a `<joint>` or `<link>` element, from the TinyXML pass.
struct Element {
  int line = 0;
  std::string parent, child;  // joints only
  bool has_limit = false;     // joints only
  std::string type;           // joints only
};

struct Tree {
  std::map<std::string, Element> links, joints;
};

class Reader {
 public:
  Reader(const std::string& text, std::string file, const UrdfOptions& options)
      : text_(text), file_(std::move(file)), options_(options) {}

  RobotDescription read() {
    reject_xacro();
    scan_tree();
    const urdf::ModelInterfaceSharedPtr model = parse();
    return describe(*model);
  }

 private:
  [[noreturn]] void fail(int line, const std::string& message, const std::string& subject) const {
    throw InputError({file_, static_cast<std::size_t>(std::max(line, 0)), 0}, message, subject);
  }

  int line_of_offset(std::size_t offset) const {
    return 1 + static_cast<int>(std::count(text_.begin(), text_.begin() + offset, '\n'));
  }

  // xacro is a macro language over URDF: the file must be expanded (`xacro arm.urdf.xacro`) first.
  void reject_xacro() const {
    for (const char* marker : {"xacro:", "$(", "${"}) {
      const std::size_t at = text_.find(marker);
      if (at != std::string::npos) {
        fail(line_of_offset(at),
             fmt::format("an unexpanded xacro file ('{}'): expand it first, e.g. `xacro {} > "
                         "arm.urdf`",
                         marker, file_.empty() ? "arm.urdf.xacro" : file_),
             marker);
      }
    }
  }

  void scan_tree() {
    TiXmlDocument doc;
    doc.Parse(text_.c_str());
    if (doc.Error()) {
      throw InputError({file_, static_cast<std::size_t>(std::max(doc.ErrorRow(), 0)),
                        static_cast<std::size_t>(std::max(doc.ErrorCol(), 0))},
                       std::string("not XML: ") + doc.ErrorDesc());
    }
    const TiXmlElement* robot = doc.RootElement();
    if (robot == nullptr || std::string(robot->Value()) != "robot") {
      fail(robot ? robot->Row() : 0, "a URDF file needs a <robot> root element", "robot");
    }
    for (const TiXmlElement* e = robot->FirstChildElement("link"); e;
         e = e->NextSiblingElement("link")) {
      const char* name = e->Attribute("name");
      if (name == nullptr) fail(e->Row(), "a <link> without a name", "link");
      tree_.links[name].line = e->Row();
    }
    std::map<std::string, std::string> parent_joint;  // child link -> joint
    for (const TiXmlElement* e = robot->FirstChildElement("joint"); e;
         e = e->NextSiblingElement("joint")) {
      const char* name = e->Attribute("name");
      if (name == nullptr) fail(e->Row(), "a <joint> without a name", "joint");
      Element& joint = tree_.joints[name];
      joint.line = e->Row();
      joint.type = e->Attribute("type") ? e->Attribute("type") : "";
      joint.has_limit = e->FirstChildElement("limit") != nullptr;
      const TiXmlElement* parent = e->FirstChildElement("parent");
      const TiXmlElement* child = e->FirstChildElement("child");
      if (parent == nullptr || child == nullptr || !parent->Attribute("link") ||
          !child->Attribute("link")) {
        fail(e->Row(), fmt::format("joint '{}' needs <parent link=...> and <child link=...>", name),
             name);
      }
      if ((joint.type == "revolute" || joint.type == "prismatic" || joint.type == "continuous") &&
          !joint.has_limit) {
        fail(e->Row(),
             fmt::format("joint '{}' has no <limit>: maintbot needs its position, velocity and "
                         "effort limits",
                         name),
             name);
      }
      joint.parent = parent->Attribute("link");
      joint.child = child->Attribute("link");
      for (const std::string* link : {&joint.parent, &joint.child}) {
        if (!tree_.links.contains(*link)) {
          fail(e->Row(),
               fmt::format("joint '{}' names link '{}', which the file does not define", name,
                           *link),
               name);
        }
      }
      const auto [it, inserted] = parent_joint.emplace(joint.child, name);
      if (!inserted) {
        fail(e->Row(),
             fmt::format("link '{}' has two parents: joints '{}' and '{}' (a robot is a tree)",
                         joint.child, it->second, name),
             joint.child);
      }
    }
    // With one parent per link, a link that never reaches a root lies on a loop.
    for (const auto& [link, element] : tree_.links) {
      std::set<std::string> seen{link};
      std::string at = link;
      while (parent_joint.contains(at)) {
        at = tree_.joints.at(parent_joint.at(at)).parent;
        if (!seen.insert(at).second) {
          fail(element.line, fmt::format("link '{}' lies on a loop of links", at), at);
        }
      }
    }
  }

  urdf::ModelInterfaceSharedPtr parse() const {
    // console_bridge is process-wide: one parse at a time reports into `messages`.
    static std::mutex mutex;
    const std::lock_guard lock(mutex);
    struct Capture final : console_bridge::OutputHandler {
      std::string messages;
      void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
        if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
          messages += (messages.empty() ? "" : "; ") + text;
        }
      }
    } capture;
    console_bridge::useOutputHandler(&capture);
    urdf::ModelInterfaceSharedPtr model;
    try {
      model = urdf::parseURDF(text_);
    } catch (const std::exception& e) {
      capture.messages += e.what();
    }
    console_bridge::restorePreviousOutputHandler();
    if (!model) {
      fail(0,
           "urdfdom cannot read it: " +
               (capture.messages.empty() ? "(no reason given)" : capture.messages),
           "robot");
    }
    return model;
  }

  static Pose pose_of(const urdf::Pose& p) {
    Pose X = Pose::Identity();
    X.translation() = Vector3(p.position.x, p.position.y, p.position.z);
    X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                     .normalized()
                     .toRotationMatrix();
    return X;
  }

  // package://pkg/rest: rest beside the file, one folder up (pkg/urdf/arm.urdf next to
  // pkg/meshes/), or under an ancestor folder named pkg.
  std::string resolve_mesh(const std::string& uri, const std::string& link) const {
    const fs::path dir = file_.empty() ? fs::current_path() : fs::absolute(file_).parent_path();
    std::vector<fs::path> candidates;
    if (uri.starts_with("package://")) {
      const std::string rest = uri.substr(10);
      const std::size_t slash = rest.find('/');
      const std::string package = rest.substr(0, slash);
      const std::string inside = slash == std::string::npos ? "" : rest.substr(slash + 1);
      candidates = {dir / inside, dir.parent_path() / inside};
      for (fs::path p = dir; !p.empty() && p != p.root_path(); p = p.parent_path()) {
        if (p.filename() == package) candidates.push_back(p / inside);
      }
    } else if (uri.starts_with("file://")) {
      candidates = {fs::path(uri.substr(7))};
    } else {
      candidates = {fs::path(uri).is_absolute() ? fs::path(uri) : dir / uri};
    }
    for (const fs::path& p : candidates) {
      std::error_code ec;
      if (fs::is_regular_file(p, ec)) return fs::weakly_canonical(p).string();
    }
    std::string tried;
    for (const fs::path& p : candidates) tried += (tried.empty() ? "" : ", ") + p.string();
    fail(line_of(tree_.links, link),
         fmt::format("mesh '{}' of link '{}' not found (looked at {})", uri, link, tried), link);
  }

  static int line_of(const std::map<std::string, Element>& elements, const std::string& name) {
    const auto it = elements.find(name);
    return it == elements.end() ? 0 : it->second.line;
  }

  LinkGeometry geometry_of(const urdf::Geometry& g, const urdf::Pose& origin,
                           const std::string& link) const {
    LinkGeometry out;
    out.X_LG = pose_of(origin);
    switch (g.type) {
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(g);
        out.type = GeometryType::kBox;
        out.box_size = Vector3(box.dim.x, box.dim.y, box.dim.z);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(g);
        out.type = GeometryType::kCylinder;
        out.radius = c.radius;
        out.length = c.length;
        break;
      }
      case urdf::Geometry::SPHERE:
        out.type = GeometryType::kSphere;
        out.radius = static_cast<const urdf::Sphere&>(g).radius;
        break;
      case urdf::Geometry::MESH: {
        const auto& m = static_cast<const urdf::Mesh&>(g);
        out.type = GeometryType::kMesh;
        out.mesh_file = resolve_mesh(m.filename, link);
        out.mesh_scale = Vector3(m.scale.x, m.scale.y, m.scale.z);
        break;
      }
    }
    return out;
  }

  LinkDescription link_of(const urdf::Link& link) const {
    LinkDescription out;
    out.name = link.name;
    if (link.inertial) {
      const urdf::Inertial& i = *link.inertial;
      LinkInertia inertia;
      inertia.mass = i.mass;
      inertia.X_LI = pose_of(i.origin);
      inertia.I_I << i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz;
      if (!(i.mass >= 0.0) || !inertia.I_I.allFinite()) {
        fail(line_of(tree_.links, link.name), "negative or non-finite mass or inertia", link.name);
      }
      out.inertia = inertia;
    }
    for (const auto& c : link.collision_array) {
      if (c && c->geometry)
        out.collision.push_back(geometry_of(*c->geometry, c->origin, link.name));
    }
    for (const auto& v : link.visual_array) {
      if (v && v->geometry) out.visual.push_back(geometry_of(*v->geometry, v->origin, link.name));
    }
    return out;
  }

  JointDescription joint_of(const urdf::Joint& j) const {
    const int line = line_of(tree_.joints, j.name);
    JointDescription out;
    out.name = j.name;
    out.X_PC = pose_of(j.parent_to_joint_origin_transform);
    switch (j.type) {
      case urdf::Joint::FIXED:
        return out;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
        out.type = JointType::kRevolute;
        break;
      case urdf::Joint::PRISMATIC:
        out.type = JointType::kPrismatic;
        break;
      default:
        fail(line,
             fmt::format("joint '{}' is floating or planar: an arm's chain has revolute and "
                         "prismatic joints only",
                         j.name),
             j.name);
    }
    out.moving = true;
    out.continuous = j.type == urdf::Joint::CONTINUOUS;
    const Vector3 axis(j.axis.x, j.axis.y, j.axis.z);
    if (!(axis.norm() > 1e-9) || !axis.allFinite()) {
      fail(line, fmt::format("joint '{}' has no axis", j.name), j.name);
    }
    out.axis_C = axis.normalized();
    if (!j.limits) fail(line, fmt::format("joint '{}' has no <limit>", j.name), j.name);
    out.lower = out.continuous ? -2.0 * std::numbers::pi : j.limits->lower;
    out.upper = out.continuous ? 2.0 * std::numbers::pi : j.limits->upper;
    out.velocity = j.limits->velocity;
    out.effort = j.limits->effort;
    if (!(out.lower < out.upper) || !(out.velocity > 0.0) || !(out.effort > 0.0) ||
        !std::isfinite(out.lower) || !std::isfinite(out.upper) || !std::isfinite(out.velocity) ||
        !std::isfinite(out.effort)) {
      fail(line,
           fmt::format("joint '{}' needs lower < upper and positive velocity and effort limits "
                       "(got {} {} {} {})",
                       j.name, out.lower, out.upper, out.velocity, out.effort),
           j.name);
    }
    if (j.dynamics) out.damping = j.dynamics->damping;
    return out;
  }

  // The tip: as asked, else "flange", else "tool0", else the leaf with the most moving joints
  // above it (the first such by name).
  std::string tip_link(const urdf::ModelInterface& model) const {
    if (!options_.tip_link.empty()) {
      if (!model.getLink(options_.tip_link)) {
        fail(0, fmt::format("no link '{}' to end the chain at", options_.tip_link),
             options_.tip_link);
      }
      return options_.tip_link;
    }
    for (const char* name : {"flange", "tool0"}) {
      if (model.getLink(name)) return name;
    }
    std::string best;
    int best_dof = -1;
    for (const auto& [name, link] : model.links_) {
      if (!link->child_links.empty()) continue;
      int dof = 0;
      for (auto l = link; l->getParent(); l = l->getParent()) {
        dof += l->parent_joint && l->parent_joint->type != urdf::Joint::FIXED ? 1 : 0;
      }
      if (dof > best_dof) {
        best = name;
        best_dof = dof;
      }
    }
    return best;
  }

  RobotDescription describe(const urdf::ModelInterface& model) const {
    RobotDescription out;
    out.name = model.getName();
    out.file = file_;
    const std::string tip = tip_link(model);
    std::vector<urdf::LinkConstSharedPtr> path;
    for (auto l = model.getLink(tip); l; l = l->getParent()) path.push_back(l);
    std::reverse(path.begin(), path.end());
    out.root = link_of(*path.front());
    for (std::size_t i = 1; i < path.size(); ++i) {
      out.joints.push_back(joint_of(*path[i]->parent_joint));
      out.links.push_back(link_of(*path[i]));
    }
    const int dof = out.dof();
    if (dof < options_.min_dof || dof > SerialChain::kMaxDof) {
      fail(line_of(tree_.links, tip),
           fmt::format("the chain from '{}' to '{}' has {} moving axes; maintbot needs {} to {}",
                       path.front()->name, tip, dof, options_.min_dof, SerialChain::kMaxDof),
           tip);
    }
    return out;
  }

  const std::string& text_;
  std::string file_;
  UrdfOptions options_;
  Tree tree_;
};

}  // namespace

RobotDescription read_urdf_string(const std::string& text, const std::string& file,
                                  const UrdfOptions& options) {
  return Reader(text, file, options).read();
}

RobotDescription read_urdf_file(const std::string& path, const UrdfOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path}, "cannot open the robot file");
  std::ostringstream text;
  text << in.rdbuf();
  return read_urdf_string(text.str(), path, options);
}

}  // namespace maintbot::robot
