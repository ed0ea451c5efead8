#include "maintbot/sim/detail/cell_tools.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "maintbot/core/error.hpp"
#include "maintbot/sim/arm_kinematics.hpp"
#include "maintbot/sim/detail/mjcf_text.hpp"

namespace maintbot::sim {
namespace {

// Tool geometry in the coupling frame K (z from the flange towards the tool tip).
// The fingers travel along K y, across the wrist camera's line of sight (the camera sits on the
// flange's x side), so neither open fingers nor the housing's narrow side hide the work from it.
constexpr double kGripperHousingHalf[3] = {0.03, 0.04, 0.03};   // spans K z 0..0.06
constexpr double kGripperFingerHalf[3] = {0.012, 0.005, 0.03};  // finger bodies from z 0.06
constexpr double kGripperFingerMass = 0.05;
constexpr double kGripperTcpZ = 0.105;                          // between the finger pads
constexpr double kDriverHousingHalf[3] = {0.025, 0.025, 0.05};  // spans K z 0..0.10
constexpr double kDriverBitLength = 0.035;
constexpr double kDriverBitRadius = 0.002;
constexpr double kDriverBitMass = 0.02;
constexpr double kDriverTcpZ = 0.10 + kDriverBitLength;  // bit tip
constexpr double kRailHalfWidth = 0.006;

Pose translation(double x, double y, double z) {
  Pose X = Pose::Identity();
  X.translation() = Vector3(x, y, z);
  return X;
}

}  // namespace

void add_tool(std::string& world, std::string& equality, std::string& actuators,
              std::string& contact, const model::Tool& tool, ToolLayout& layout,
              const std::string& wrist_body) {
  const std::string body = "tool_" + tool.name;
  const bool gripper = tool.kind == model::ToolKind::kGripper;
  layout.name = tool.name;
  layout.type = gripper ? ToolType::kGripper : ToolType::kScrewdriver;
  layout.X_KT = translation(0, 0, gripper ? kGripperTcpZ : kDriverTcpZ);
  layout.X_WR = tool.X_WR;
  layout.max_torque_nm = tool.max_torque;
  layout.max_opening_m = tool.max_opening;
  layout.grip_force_n = tool.grip_force;
  const Pose X_WK = tool.X_WR * layout.X_KT.inverse();
  if ((X_WK.linear() * Vector3::UnitZ()).z() > -0.999) {
    throw InputError(tool.where, "the simulated rack needs tools parked pointing straight down",
                     tool.name);
  }
  const double* housing = gripper ? kGripperHousingHalf : kDriverHousingHalf;
  const double moving_mass = gripper ? 2.0 * kGripperFingerMass : kDriverBitMass;
  const double housing_mass = std::max(tool.mass - moving_mass, 0.05);
  world += fmt::format(R"(<body name="{}" {}><freejoint name="{}_free"/>)", body,
                       pose_attributes(X_WK), body);
  world += fmt::format(R"(<inertial pos="0 0 {:.9g}" mass="{:.9g}" diaginertia="{}"/>)", housing[2],
                       housing_mass,
                       vec(housing_mass / 3.0 *
                           Vector3(housing[1] * housing[1] + housing[2] * housing[2],
                                   housing[0] * housing[0] + housing[2] * housing[2],
                                   housing[0] * housing[0] + housing[1] * housing[1])));
  world += fmt::format(
      R"(<geom name="{}_housing" type="box" size="{:.9g} {:.9g} {:.9g}" pos="0 0 {:.9g}" class="cell" rgba="0.15 0.35 0.65 1"/>)",
      body, housing[0], housing[1], housing[2], housing[2]);
  world += fmt::format(R"(<site name="{}_coupling" pos="0 0 0"/>)", body);
  const double base_z = 2.0 * housing[2];
  if (gripper) {
    const double travel = 0.5 * tool.max_opening;
    for (const char* side : {"l", "r"}) {
      const double s = side[0] == 'l' ? 1.0 : -1.0;
      world += fmt::format(
          R"(<body name="{0}_finger_{1}_body" pos="0 0 {2:.9g}"><joint name="{0}_finger_{1}" type="slide" axis="0 {3:.1f} 0" range="0 {4:.9g}" damping="10" armature="0.05"/>)"
          R"(<geom name="{0}_pad_{1}" type="box" size="{5:.9g} {6:.9g} {7:.9g}" pos="0 {8:.9g} {7:.9g}" mass="{9:.9g}" class="cell" condim="4" friction="1.2 0.01 0.001" rgba="0.2 0.2 0.2 1"/></body>)",
          body, side, base_z, s, travel, kGripperFingerHalf[0], kGripperFingerHalf[1],
          kGripperFingerHalf[2], s * kGripperFingerHalf[1], kGripperFingerMass);
      actuators += fmt::format(
          R"(<motor name="{0}_finger_{1}_motor" joint="{0}_finger_{1}" ctrlrange="{2:.9g} {3:.9g}"/>)",
          body, side, -tool.grip_force, tool.grip_force);
    }
    world += fmt::format(R"(<site name="{}_tcp" pos="0 0 {:.9g}"/>)", body, kGripperTcpZ);
    // The fingers move together (a parallel gripper's rack and pinion): without the linkage two
    // equal squeezes hold a part anywhere along the finger travel, and it drifts off the TCP.
    equality += fmt::format(
        R"(<joint name="{0}_finger_link" joint1="{0}_finger_l" joint2="{0}_finger_r" polycoef="0 1 0 0 0" solref="0.004 1" solimp="0.99 0.999 0.001"/>)",
        body);
  } else {
    world += fmt::format(
        R"(<body name="{0}_bit" pos="0 0 {1:.9g}">)"
        R"(<joint name="{0}_bit_push" type="slide" axis="0 0 1" range="-0.006 0" stiffness="400" springref="0.005" damping="5" armature="0.01"/>)"
        R"(<joint name="{0}_bit_spin" type="hinge" axis="0 0 1" damping="0.001" armature="0.001"/>)"
        R"(<geom name="{0}_bit_geom" type="capsule" size="{2:.9g}" fromto="0 0 0 0 0 {3:.9g}" mass="{4:.9g}" class="cell" rgba="0.7 0.7 0.72 1"/>)"
        R"(<site name="{0}_tip" pos="0 0 {5:.9g}"/></body>)",
        body, base_z, kDriverBitRadius, kDriverBitLength - kDriverBitRadius, kDriverBitMass,
        kDriverBitLength);
    actuators += fmt::format(
        R"(<motor name="{0}_bit_motor" joint="{0}_bit_spin" ctrlrange="{1:.9g} {2:.9g}"/>)", body,
        -tool.max_torque, tool.max_torque);
    world += fmt::format(R"(<site name="{}_tcp" pos="0 0 {:.9g}"/>)", body, kDriverTcpZ);
  }
  world += "</body>\n";
  // Rack: two rails under the housing, clear of the fingers or the bit.
  const double rail_y = housing[1] - kRailHalfWidth - 0.003;
  const double housing_bottom_W = X_WK.translation().z() - base_z;
  for (const double s : {1.0, -1.0}) {
    const Vector3 p_W =
        X_WK * Vector3(0.0, s * rail_y, base_z) - Vector3(0.0, 0.0, 0.5 * housing_bottom_W);
    // The rails turn with the parked tool (its rack yaw), so they stay under the housing.
    const Eigen::Quaterniond q_WK(X_WK.linear());
    world += fmt::format(
        R"(<geom name="rack_{}_{}" type="box" size="{:.9g} {:.9g} {:.9g}" pos="{}" quat="{:.9g} {:.9g} {:.9g} {:.9g}" class="cell" rgba="0.4 0.4 0.4 1"/>)",
        tool.name, s > 0 ? "a" : "b", housing[0], kRailHalfWidth, 0.5 * housing_bottom_W, vec(p_W),
        q_WK.w(), q_WK.x(), q_WK.y(), q_WK.z());
  }
  // Mount weld: the coupling face K on the flange face (site flange_site, 0.02 m above the
  // flange body origin in lwa4p.xml).
  equality += fmt::format(
      R"(<weld name="mount_{}" body1="flange" body2="{}" relpose="0 0 0.02 1 0 0 0" active="false" solref="0.004 1" solimp="0.99 0.999 0.001"/>)",
      tool.name, body);
  for (const std::string& arm_body : {std::string(kFlangeBody), wrist_body}) {
    contact += fmt::format(R"(<exclude body1="{}" body2="{}"/>)", arm_body, body);
  }
}

void add_tool_welds(std::string& equality, const model::Tool& tool,
                    const std::vector<ComponentLayout>& components) {
  for (const ComponentLayout& c : components) {
    if (tool.kind == model::ToolKind::kScrewdriver && c.drivable) {
      // The bit holds a free screw rigidly (weld) and turns a threaded one about the screw's
      // own axis (joint coupling: the recess transmits the turn, not the bit's small tilt or
      // offset, which the thread's locks would fight).
      equality += fmt::format(
          R"(<weld name="bit_{0}_{1}" body1="tool_{0}_bit" body2="c_{1}" active="false" solref="0.004 1" solimp="0.99 0.999 0.001"/>)",
          tool.name, c.name);
      equality += fmt::format(
          R"(<joint name="spin_{0}_{1}" joint1="c_{1}_rz" joint2="tool_{0}_bit_spin" polycoef="0 -1 0 0 0" active="false" solref="0.01 1" solimp="0.9 0.95 0.001"/>)",
          tool.name, c.name);
    }
  }
}

}  // namespace maintbot::sim
