// How a maintbot DDS endpoint joins the wire (docs/ros2.md): the ROS 2 namespace, the DDS domain,
// the one network interface it binds to (loopback unless named) and its time limits.
#pragma once

#include <string>

namespace maintbot::ros2 {

struct WireOptions {
  std::string ns = "maintbot";        // ROS 2 namespace of the cell's topics, without slashes
  int domain_id = 0;                  // ROS_DOMAIN_ID
  std::string interface_address;      // IPv4 address of the interface to use; empty: 127.0.0.1 only
  double discovery_timeout_s = 10.0;  // DdsRobot: no cell on the namespace within this → error
  double reply_timeout_s = 5.0;       // no answer from the peer within this: it is gone
  // DdsRobot: the score the cell sends once the run is over. Nothing waits on it in real time,
  // and a loaded machine's cell took longer than reply_timeout_s once (Ros2Cli in .ci/run).
  double score_timeout_s = 30.0;
  // DdsRobot: with no state for this long after a step was requested, it commands zero velocity
  // (once per such period). 0: one control period.
  double watchdog_s = 0.0;
};

// "rt/<ns>/<name>": ROS 2's DDS topic name of /<ns>/<name>.
[[nodiscard]] std::string topic_name(const WireOptions& options, const std::string& name);

// The topics (ROS 2 names below the namespace; docs/ros2.md lists them with types and QoS).
namespace topics {
inline constexpr const char* kJointStates = "joint_states";
inline constexpr const char* kWrench = "force_torque_sensor_broadcaster/wrench";
inline constexpr const char* kVelocityCommand = "forward_velocity_controller/commands";
inline constexpr const char* kToolCommand = "tool/command";
inline constexpr const char* kToolResult = "tool/result";
inline constexpr const char* kCellInfo = "maintbot/cell_info";
inline constexpr const char* kCellStep = "maintbot/cell_step";
inline constexpr const char* kStepRequest = "maintbot/step_request";
inline constexpr const char* kScoreRequest = "maintbot/score_request";
inline constexpr const char* kScore = "maintbot/score";
inline constexpr const char* kOperator = "maintbot/operator";  // "pause", "resume", "abort"
inline constexpr const char* kCameraInfo = "camera/camera_info";
inline constexpr const char* kClock = "rt/clock";  // global, as ROS 2's /clock
inline constexpr const char* kTf = "rt/tf";
inline constexpr const char* kTfStatic = "rt/tf_static";
}  // namespace topics

}  // namespace maintbot::ros2
