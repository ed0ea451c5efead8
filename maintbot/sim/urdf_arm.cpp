#include "maintbot/sim/urdf_arm.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <numbers>

#include "maintbot/robot/inverse_kinematics.hpp"
#include "maintbot/sim/arm_kinematics.hpp"
#include "maintbot/sim/detail/mjcf_text.hpp"

namespace maintbot::sim {
namespace {

using robot::GeometryType;
using robot::LinkDescription;
using robot::LinkGeometry;

// The camera beside the flange as lwa4p.xml places it: 75 mm off the flange axis, 55 mm behind
// the flange face, looking along the flange's z (MuJoCo cameras look along their -z).
constexpr double kCameraOffset = 0.075;
constexpr double kCameraBehindFace = 0.055;
constexpr double kPlateThickness = 0.02;  // the tool-changer plate: flange_site above "ft"
constexpr double kDefaultDamping = 0.5;   // N m s/rad, lwa4p.xml's

std::string mjcf_name(const std::string& urdf) {
  std::string out = "arm_" + urdf;
  std::replace_if(
      out.begin(), out.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); },
      '_');
  return out;
}

bool is_stl(const std::string& file) {
  std::string ext = std::filesystem::path(file).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".stl";
}

// The plate's turn on the tip link, in quarter turns: the one whose home configuration (the one
// IK from the middle of the joint ranges) keeps the joints furthest from their limits, so the
// wrist has room to turn either way from home (the Panda's tip frame would otherwise put its
// last joint 4 mrad from a limit there).
Pose plate_on_tip(const robot::RobotDescription& robot) {
  const robot::JointLimits limits = robot.limits();
  const robot::VectorX mid = 0.5 * (limits.lower + limits.upper);
  const robot::VectorX range = limits.upper - limits.lower;
  Pose best = Pose::Identity();
  double best_margin = -1.0;
  for (int k = 0; k < 4; ++k) {
    Pose X_TP = Pose::Identity();
    X_TP.linear() =
        Eigen::AngleAxisd(k * 0.5 * std::numbers::pi, Vector3::UnitZ()).toRotationMatrix();
    Pose X_TF = X_TP;
    X_TF.translation().z() = kPlateThickness;
    const robot::SerialChain chain(Pose::Identity(), robot.chain_joints(), limits,
                                   robot.tip_in_last_moving_link() * X_TF, Pose::Identity(),
                                   Pose::Identity());
    const robot::IkResult home =
        robot::solve_pose_ik(chain, chain.frame_on_last_link(robot::ArmFrame::kFlange),
                             flange_home_W(), mid, kHomeTolerance, home_ik_step());
    if (!home.converged) continue;
    const double margin =
        (home.q - limits.lower).cwiseMin(limits.upper - home.q).cwiseQuotient(range).minCoeff();
    if (margin > best_margin) {
      best_margin = margin;
      best = X_TP;
    }
  }
  return best;
}

class Writer {
 public:
  explicit Writer(const robot::RobotDescription& robot)
      : robot_(robot), X_TP_(plate_on_tip(robot)) {}

  std::string write() {
    std::string body = fmt::format(R"(<body name="arm_base" childclass="arm">)");
    body += inertial(robot_.root, false) + geoms(robot_.root, false);
    int k = 0;
    int depth = 1;
    const int dof = robot_.dof();
    for (std::size_t i = 0; i < robot_.joints.size(); ++i) {
      const robot::JointDescription& j = robot_.joints[i];
      const LinkDescription& link = robot_.links[i];
      k += j.moving ? 1 : 0;
      const std::string name = j.moving ? fmt::format("link{}", k) : mjcf_name(link.name);
      body += fmt::format(R"(<body name="{}" {}>)", name, pose_attributes(j.X_PC));
      ++depth;
      if (j.moving) body += joint(j, k);
      // The base and link 1 only turn in place above the table: they collide with nothing.
      const bool collides = k >= 2;
      body += inertial(link, j.moving) + geoms(link, collides);
      if (j.moving && k == dof) body += camera();
    }
    body += flange();
    for (; depth > 0; --depth) body += "</body>";

    std::string xml = fmt::format(
        "<!-- Written by maintbot from {} (sim/urdf_arm.hpp); do not edit. -->\n"
        R"(<mujoco model="{}"><compiler angle="radian" autolimits="true"/>)"
        R"(<option timestep="0.001" gravity="0 0 -9.81"/>)"
        R"(<default><default class="arm"><joint damping="{}"/>)"
        R"(<geom contype="2" conaffinity="1" rgba="0.55 0.57 0.6 1" group="1"/><motor/></default></default>)"
        "\n",
        robot_.file, robot_.name, kDefaultDamping);
    xml += fmt::format(R"(<custom><numeric name="maintbot_velocity_limits" data="{}"/></custom>)",
                       velocity_limits());
    if (!assets_.empty()) xml += "<asset>" + assets_ + "</asset>";
    xml += "\n<worldbody>" + body + "</worldbody>\n<actuator>" + actuators_ + "</actuator>";
    xml +=
        R"(<sensor><force name="ft_force" site="ft"/><torque name="ft_torque" site="ft"/></sensor>)";
    xml += "</mujoco>\n";
    return xml;
  }

 private:
  std::string velocity_limits() const {
    std::string out;
    for (const robot::JointDescription& j : robot_.joints) {
      if (j.moving) out += fmt::format("{}{:.9g}", out.empty() ? "" : " ", j.velocity);
    }
    return out;
  }

  std::string joint(const robot::JointDescription& j, int k) {
    const double damping = j.damping > 0.0 ? j.damping : kDefaultDamping;
    actuators_ +=
        fmt::format(R"(<motor name="a{0}" joint="j{0}" ctrlrange="{1:.9g} {2:.9g}" class="arm"/>)",
                    k, -j.effort, j.effort);
    return fmt::format(
        R"(<joint name="j{}" type="{}" axis="{}" range="{:.12g} {:.12g}" damping="{:.9g}" armature="{:.9g}"/>)",
        k, j.type == robot::JointType::kRevolute ? "hinge" : "slide", vec(j.axis_C), j.lower,
        j.upper, damping, kArmaturePerNewtonMetre * j.effort);
  }

  // A body MuJoCo moves needs mass; a link the file gives none gets 10 g.
  static std::string inertial(const LinkDescription& link, bool moving) {
    if (link.inertia && link.inertia->mass > 0.0) {
      const robot::LinkInertia& in = *link.inertia;
      // fullinertia fixes the orientation itself: the tensor turned into the link frame.
      const Eigen::Matrix3d I = in.X_LI.linear() * in.I_I * in.X_LI.linear().transpose();
      return fmt::format(
          R"(<inertial pos="{}" mass="{:.9g}" fullinertia="{:.9g} {:.9g} {:.9g} {:.9g} {:.9g} {:.9g}"/>)",
          vec(in.X_LI.translation()), in.mass, std::max(I(0, 0), 1e-6), std::max(I(1, 1), 1e-6),
          std::max(I(2, 2), 1e-6), I(0, 1), I(0, 2), I(1, 2));
    }
    return moving ? R"(<inertial pos="0 0 0" mass="0.01" diaginertia="1e-5 1e-5 1e-5"/>)" : "";
  }

  std::string geom(const LinkGeometry& g, const std::string& cls) {
    const std::string at = pose_attributes(g.X_LG);
    switch (g.type) {
      case GeometryType::kBox:
        return fmt::format(R"(<geom type="box" size="{}" {} {}/>)", vec(0.5 * g.box_size), at, cls);
      case GeometryType::kCylinder:
        return fmt::format(R"(<geom type="cylinder" size="{:.9g} {:.9g}" {} {}/>)", g.radius,
                           0.5 * g.length, at, cls);
      case GeometryType::kSphere:
        return fmt::format(R"(<geom type="sphere" size="{:.9g}" {} {}/>)", g.radius, at, cls);
      case GeometryType::kMesh: {
        if (!is_stl(g.mesh_file)) {
          spdlog::warn("{}: mesh {} left out (MuJoCo 2.2.2 reads STL only)", robot_.file,
                       g.mesh_file);
          return "";
        }
        const std::string name = fmt::format("arm_mesh{}", meshes_++);
        assets_ += fmt::format(R"(<mesh name="{}" file="{}" scale="{}"/>)", name, g.mesh_file,
                               vec(g.mesh_scale));
        return fmt::format(R"(<geom type="mesh" mesh="{}" {} {}/>)", name, at, cls);
      }
    }
    return "";
  }

  // Collision shapes, or the visual ones (not colliding) where the file has no collision.
  std::string geoms(const LinkDescription& link, bool collides) {
    std::string out;
    const std::string none = R"(contype="0" conaffinity="0")";
    for (const LinkGeometry& g : link.collision) out += geom(g, collides ? "" : none);
    if (link.collision.empty()) {
      for (const LinkGeometry& g : link.visual) out += geom(g, none + R"( group="2")");
    }
    return out;
  }

  // In the last moving link: where the tip is, plus the camera's offset on the flange.
  std::string camera() const {
    Pose X_TC = Pose::Identity();
    X_TC.translation() = Vector3(kCameraOffset, 0.0, kPlateThickness - kCameraBehindFace);
    const Pose X_LC = robot_.tip_in_last_moving_link() * X_TP_ * X_TC;
    const Vector3 x = X_LC.linear() * Vector3::UnitY();
    const Vector3 y = X_LC.linear() * Vector3::UnitX();
    Pose X_LH = X_LC;
    X_LH.translation() -= X_LC.linear() * Vector3(0.0, 0.0, 0.01);
    return fmt::format(R"(<camera name="wrist_camera" pos="{}" xyaxes="{} {}" fovy="45"/>)",
                       vec(X_LC.translation()), vec(x), vec(y)) +
           fmt::format(
               R"(<geom name="camera_geom" type="box" size="0.015 0.03 0.012" {} rgba="0.1 0.1 0.1 1"/>)",
               pose_attributes(X_LH));
  }

  std::string flange() const {
    const Eigen::Quaterniond q(X_TP_.linear());
    return fmt::format(
        R"(<body name="flange" quat="{0:.12g} {1:.12g} {2:.12g} {3:.12g}"><inertial pos="0 0 {4:.9g}" mass="0.15" diaginertia="0.0001 0.0001 0.0001"/>)"
        R"(<geom name="flange_geom" type="cylinder" size="0.035 {4:.9g}" pos="0 0 {4:.9g}" rgba="0.3 0.3 0.35 1"/>)"
        R"(<site name="ft" pos="0 0 0"/><site name="flange_site" pos="0 0 {5:.9g}"/></body>)",
        q.w(), q.x(), q.y(), q.z(), 0.5 * kPlateThickness, kPlateThickness);
  }

  const robot::RobotDescription& robot_;
  Pose X_TP_;  // the plate P on the tip link T
  std::string actuators_;
  std::string assets_;
  int meshes_ = 0;
};

}  // namespace

std::string arm_mjcf_from_description(const robot::RobotDescription& robot) {
  return Writer(robot).write();
}

}  // namespace maintbot::sim
