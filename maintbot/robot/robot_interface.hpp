// The one interface between maintbot and a robot cell (DESIGN.md: robot). The skills interpreter
// and the control module see only this: joint state, the wrist wrench, camera observations, tool
// commands and a joint velocity command, plus the arm's kinematics. The embedded MuJoCo cell
// (sim::SimulatedRobot) implements it; a real robot would implement it behind a fieldbus.
//
// Conventions: world frame W; spatial vectors [linear; angular]; every pose uses Drake's
// monogram names (X_WC: camera C in W). Camera frame C is the optical frame: x right, y down,
// z along the optical axis (OpenCV convention).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "maintbot/core/camera.hpp"
#include "maintbot/core/pose.hpp"
#include "maintbot/robot/kinematics.hpp"

namespace maintbot::robot {

struct JointState {
  double time_s = 0.0;
  VectorX q;    // rad
  VectorX qd;   // rad/s
  VectorX tau;  // motor torques applied in the last cycle, N m
};

// The camera model is core's (core/camera.hpp).
using CameraIntrinsics = maintbot::CameraIntrinsics;

// One marker point of a component as the camera sees it.
struct ImagePoint {
  int component = -1;                            // index into RobotInterface::component_names()
  int marker = -1;                               // index of the marker on that component
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();  // pixels
  double depth_m = 0.0;                          // z in the camera frame
};

// The latest point-feature frame of the eye-in-hand camera (20 Hz in the simulated cell).
struct CameraFrame {
  double time_s = 0.0;
  std::uint64_t sequence = 0;      // increments on every delivered frame; dropped frames skip
  Pose X_WC = Pose::Identity();    // camera pose when the frame was taken
  std::vector<ImagePoint> points;  // visible (in image, unoccluded) markers only
};

// An RGB-D image: rgb row-major from the top-left pixel, 3 bytes a pixel; depth_m the metric z
// in C per pixel (0 where nothing was hit).
struct RgbdImage {
  double time_s = 0.0;
  CameraIntrinsics intrinsics;
  Pose X_WC = Pose::Identity();
  std::vector<std::uint8_t> rgb;
  std::vector<float> depth_m;
};

enum class ToolAction {
  kAttach,        // couple `tool` at the rack: the flange must be at its coupling pose
  kRelease,       // decouple the mounted tool (leave it wherever it is)
  kOpenGripper,   // open the parallel gripper, letting go of anything held
  kCloseGripper,  // close until the fingers stall; holds what they closed on
  kTurn,          // screwdriver: turn the bit (engages a screw head when aligned)
  kStopTurn,      // screwdriver: stop turning, keep a held screw on the bit
  kDisengage,     // screwdriver: let go of a screw held on the bit
};

enum class TurnDirection { kLoosen, kTighten };  // right-hand threads: loosen = CCW from the head

struct ToolCommand {
  ToolAction action = ToolAction::kOpenGripper;
  std::string tool;  // for kAttach: the tool's name ("gripper", "screwdriver")
  TurnDirection direction = TurnDirection::kLoosen;
  double speed_rad_s = 3.0;      // bit speed for kTurn
  double torque_limit_nm = 2.0;  // clutch torque for kTurn (clamped to the tool's maximum)
  double angle_rad = 0.0;        // kTurn stops after this angle; 0 = until kStopTurn or stall
};

// A tool command with the defaults above.
[[nodiscard]] inline ToolCommand tool_command(ToolAction action, std::string tool = {}) {
  ToolCommand command;
  command.action = action;
  command.tool = std::move(tool);
  return command;
}

enum class CommandResult { kAccepted, kRejected };

enum class ToolActivity { kIdle, kBusy, kDone, kFailed };

struct ToolStatus {
  std::string mounted_tool;                     // empty when the flange is bare
  Pose X_FT = Pose::Identity();                 // TCP of the mounted tool in the flange frame F
  ToolActivity activity = ToolActivity::kIdle;  // of the last tool command
  std::string message;                          // why the last command failed, if it did
  // Gripper: what its drive measures (a real gripper knows how far apart its fingers are and how
  // hard they push, not what is between them).
  bool gripper_closed = false;
  double gripper_opening_m = 0.0;
  double gripper_force_n = 0.0;  // squeeze per finger (the drive's effort)
  // Screwdriver.
  bool bit_engaged = false;
  double bit_angle_rad = 0.0;  // turned since the last kTurn started
  double bit_torque_nm = 0.0;  // applied by the clutch
  bool bit_stalled = false;    // the clutch slipped at its torque limit
};

class RobotInterface {
 public:
  virtual ~RobotInterface() = default;

  [[nodiscard]] virtual const Kinematics& kinematics() const noexcept = 0;
  [[nodiscard]] virtual std::span<const std::string> component_names() const noexcept = 0;
  [[nodiscard]] virtual const CameraIntrinsics& camera_intrinsics() const noexcept = 0;
  [[nodiscard]] virtual double control_period_s() const noexcept = 0;
  [[nodiscard]] virtual double time_s() const noexcept = 0;

  // Copies the measured joint state into `out` (resized on first use only).
  virtual void read_joint_state(JointState& out) const = 0;
  // Wrench F_S that the tool side (tool, held part and whatever they touch) exerts on the wrist
  // F/T sensor, expressed in the sensor frame S about its origin: a hanging tool of mass m pulls
  // with m g along gravity. Raw sensor values (bias and noise included); tare above this layer.
  [[nodiscard]] virtual Wrench wrist_wrench() const noexcept = 0;
  // When the wrench returned by wrist_wrench() was sampled (robot clock); the watchdog compares it
  // with time_s(). A robot whose sensor is sampled every step may keep the default.
  [[nodiscard]] virtual double wrist_wrench_time_s() const noexcept { return time_s(); }
  // Latest point-feature frame; false if none has arrived yet.
  virtual bool read_camera(CameraFrame& out) const = 0;
  // Renders an RGB-D image now (slow: for perception, not in control loops); nullopt when the
  // cell has no renderer.
  [[nodiscard]] virtual std::optional<RgbdImage> capture_rgbd() = 0;

  // Joint velocity command held until replaced; rejected when not finite or of the wrong size.
  // The robot clamps it to its velocity and position limits.
  [[nodiscard]] virtual CommandResult command_joint_velocity(const VectorX& qd) noexcept = 0;
  [[nodiscard]] virtual CommandResult command_tool(const ToolCommand& command) = 0;
  [[nodiscard]] virtual ToolStatus tool_status() const = 0;

  // Waits for (real robot) or simulates (sim) one control period.
  virtual void step() = 0;

  // Helpers on top of kinematics() and the current joint state.
  [[nodiscard]] Pose tcp_pose() const;
  [[nodiscard]] Pose camera_pose() const;
  void tcp_jacobian(Matrix6X& J) const;
  void camera_jacobian(Matrix6X& J) const;
  // Steps until `seconds` of robot time have passed.
  void run_for(double seconds);

 protected:
  // The measured joint positions without copying (implementations own them).
  [[nodiscard]] virtual const VectorX& joint_positions() const noexcept = 0;

 private:
  friend class RobotDecorator;  // robot_decorator.hpp: forwards joint_positions() too
};

}  // namespace maintbot::robot
