// A simulated robot cell: the arm's MJCF plus everything a scenario puts around it, generated
// from the relational assembly model (model::Assembly), so the assembly model is the one source
// of truth for every dimension, mass and pose. The generated MJCF carries the geometry; the
// CellLayout carries what the simulation needs to know about it (roles, threads, retention,
// tools), keyed by the MJCF names below.
//
// MJCF naming contract between build_cell() and SimulatedRobot:
//   component body "c_<name>"; a threaded component has joints c_<name>_{tx,ty,tz,rx,ry,rz}
//   (slides then hinges, z = the thread axis out of the hole) and equalities c_<name>_thread
//   (tz = pitch/2pi * rz) and c_<name>_lock_{tx,ty,rx,ry}; its head site is c_<name>_head.
//   A retained component (hose plug) has the weld c_<name>_retain to the part holding it.
//   Tool body "tool_<t>" (free; frame K = coupling face), mount weld "mount_<t>" to the flange;
//   gripper finger joints tool_<t>_finger_{l,r} with motors of the same name + "_motor";
//   screwdriver bit body tool_<t>_bit with joints tool_<t>_bit_{spin,push}, motor
//   tool_<t>_bit_motor and tip site tool_<t>_tip; grasp welds grasp_<t>_<component> and bit
//   welds bit_<t>_<component>, all inactive at load.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "maintbot/core/pose.hpp"
#include "maintbot/model/assembly.hpp"
#include "maintbot/robot/robot_interface.hpp"
#include "maintbot/sim/mjcf_source.hpp"

namespace maintbot::sim {

enum class ComponentRole {
  kStatic,    // belongs to the machine (base): fixed in the world
  kFree,      // a free rigid body (parts, pegs, hoses, covers without a thread)
  kThreaded,  // screwed into a base: rotation and axial motion coupled by the pitch
};

struct ThreadLayout {
  double pitch_m = 0.0;             // advance per revolution
  double thread_length_m = 0.0;     // axial travel until the thread is run out
  double friction_torque_nm = 0.0;  // thread friction (breakaway) while engaged
};

struct ComponentLayout {
  std::string name;
  model::ComponentKind kind = model::ComponentKind::kPart;
  ComponentRole role = ComponentRole::kFree;
  std::vector<Vector3> markers_C;
  std::optional<ThreadLayout> thread;
  double retention_force_n = 0.0;  // > 0: held by a retention weld until pulled this hard
  Vector3 retention_axis_C = Vector3::UnitZ();  // pull-out direction, in the component frame
  bool graspable = false;
  bool drivable = false;  // has a head the screwdriver can engage
};

enum class ToolType { kGripper, kScrewdriver };

struct ToolLayout {
  std::string name;
  ToolType type = ToolType::kGripper;
  Pose X_KT = Pose::Identity();  // TCP T in the coupling frame K (= flange frame when mounted)
  Pose X_WR = Pose::Identity();  // TCP pose of the parked tool in its rack slot
  double max_torque_nm = 0.0;    // screwdriver clutch maximum
  double max_opening_m = 0.0;    // gripper
  double grip_force_n = 0.0;     // gripper squeeze per finger
};

struct CellLayout {
  std::string name;
  std::vector<ComponentLayout> components;
  std::vector<ToolLayout> tools;
  robot::CameraIntrinsics camera;
  double camera_rate_hz = 20.0;
  robot::VectorX q_home;  // a pose looking down at the assembly
};

struct CellDescription {
  MjcfSource mjcf;
  CellLayout layout;
};

// Default thread friction of a screwed joint in the cell (N m); fault injection raises it.
inline constexpr double kDefaultThreadFriction = 0.4;

// The cell of a scenario: the arm of `arm_mjcf_path` at the world origin on a table (top at
// z = 0), the assembly at X_WA, a rack with the model's tools, storage holders where a removed
// component would otherwise not rest on its colliding geometry. Throws InputError for models the
// cell cannot represent (e.g. a screwed contact into a non-base component).
[[nodiscard]] CellDescription build_cell(const model::Assembly& assembly,
                                         const std::string& arm_mjcf_path);

// The arm alone on the table, no tools (for arm-level tests).
[[nodiscard]] CellDescription build_arm_cell(const std::string& arm_mjcf_path);

}  // namespace maintbot::sim
