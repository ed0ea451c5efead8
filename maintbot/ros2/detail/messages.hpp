// Inside the ros2 module only: the generated ROS 2 types and the conversions both ends share
// (stamps from simulated time, the lockstep's sync request).
#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include "builtin_interfaces/msg/Time.h"
#include "builtin_interfaces/msg/TimePubSubTypes.h"
#include "geometry_msgs/msg/WrenchStamped.h"
#include "geometry_msgs/msg/WrenchStampedPubSubTypes.h"
#include "maintbot_msgs/msg/CellStep.h"
#include "maintbot_msgs/msg/CellStepPubSubTypes.h"
#include "rosgraph_msgs/msg/Clock.h"
#include "rosgraph_msgs/msg/ClockPubSubTypes.h"
#include "sensor_msgs/msg/JointState.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"
#include "std_msgs/msg/Float64MultiArray.h"
#include "std_msgs/msg/Float64MultiArrayPubSubTypes.h"
#include "std_msgs/msg/String.h"
#include "std_msgs/msg/StringPubSubTypes.h"

namespace maintbot::ros2::detail {

using Stamp = builtin_interfaces::msg::dds_::Time_;
using JointStateMsg = sensor_msgs::msg::dds_::JointState_;
using JointStateType = sensor_msgs::msg::dds_::JointState_PubSubType;
using WrenchMsg = geometry_msgs::msg::dds_::WrenchStamped_;
using WrenchType = geometry_msgs::msg::dds_::WrenchStamped_PubSubType;
using VelocityMsg = std_msgs::msg::dds_::Float64MultiArray_;
using VelocityType = std_msgs::msg::dds_::Float64MultiArray_PubSubType;
using StringMsg = std_msgs::msg::dds_::String_;
using StringType = std_msgs::msg::dds_::String_PubSubType;
using CellStepMsg = maintbot_msgs::msg::dds_::CellStep_;
using CellStepType = maintbot_msgs::msg::dds_::CellStep_PubSubType;
using StepRequestMsg = maintbot_msgs::msg::dds_::StepRequest_;
using StepRequestType = maintbot_msgs::msg::dds_::StepRequest_PubSubType;
using ClockMsg = rosgraph_msgs::msg::dds_::Clock_;
using ClockType = rosgraph_msgs::msg::dds_::Clock_PubSubType;

// A step request with this step asks the cell to send its current state again (the robot
// connecting, or catching up after a lost sample).
inline constexpr std::uint64_t kSyncStep = std::numeric_limits<std::uint64_t>::max();

// Seconds and nanoseconds of simulated time (rounded to the nanosecond).
[[nodiscard]] Stamp to_stamp(double time_s);
[[nodiscard]] inline bool older(const Stamp& a, const Stamp& b) {
  return a.sec() != b.sec() ? a.sec() < b.sec() : a.nanosec() < b.nanosec();
}
[[nodiscard]] inline bool same(const Stamp& a, const Stamp& b) {
  return a.sec() == b.sec() && a.nanosec() == b.nanosec();
}

[[nodiscard]] inline StringMsg string_message(const std::string& text) {
  StringMsg m;
  m.data(text);
  return m;
}

}  // namespace maintbot::ros2::detail
