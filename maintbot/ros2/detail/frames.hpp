// Inside the ros2 module only: what a ROS 2 user expects beside the state topics (docs/ros2.md):
// the camera's CameraInfo and the cell's TF frames.
#pragma once

#include "geometry_msgs/msg/TransformStamped.h"
#include "maintbot/robot/robot_interface.hpp"
#include "maintbot/ros2/detail/messages.hpp"
#include "sensor_msgs/msg/CameraInfo.h"
#include "sensor_msgs/msg/CameraInfoPubSubTypes.h"
#include "tf2_msgs/msg/TFMessage.h"
#include "tf2_msgs/msg/TFMessagePubSubTypes.h"

namespace maintbot::ros2::detail {

using CameraInfoMsg = sensor_msgs::msg::dds_::CameraInfo_;
using CameraInfoType = sensor_msgs::msg::dds_::CameraInfo_PubSubType;
using TfMsg = tf2_msgs::msg::dds_::TFMessage_;
using TfType = tf2_msgs::msg::dds_::TFMessage_PubSubType;

// Frame names (REP 103/105 style): world, base_link, flange, ft_sensor, camera_optical_frame
// (x right, y down, z forward), tcp (the mounted tool's centre point).
inline constexpr const char* kWorldFrame = "world";
inline constexpr const char* kBaseFrame = "base_link";
inline constexpr const char* kFlangeFrame = "flange";
inline constexpr const char* kForceTorqueFrame = "ft_sensor";
inline constexpr const char* kCameraFrame = "camera_optical_frame";
inline constexpr const char* kTcpFrame = "tcp";

// The pinhole camera without distortion: K, R = I, P = [K | 0], plumb_bob with zero d.
[[nodiscard]] CameraInfoMsg camera_info(const robot::CameraIntrinsics& K, const Stamp& stamp);

[[nodiscard]] geometry_msgs::msg::dds_::TransformStamped_ transform(const Pose& X_PC,
                                                                    const char* parent,
                                                                    const char* child,
                                                                    const Stamp& stamp);

// The fixed frames: world → base_link, flange → ft_sensor, flange → camera_optical_frame.
[[nodiscard]] TfMsg static_frames(const robot::SerialChain& chain);
// The moving ones at joint positions q: base_link → flange, flange → tcp (tool X_FT).
[[nodiscard]] TfMsg moving_frames(const robot::SerialChain& chain, const robot::VectorX& q,
                                  const Pose& X_FT, const Stamp& stamp);

}  // namespace maintbot::ros2::detail
