// The tool's command and status on the wire (topics tool/command, tool/result, and the status in
// maintbot/cell_step): JSON in std_msgs/String. The one place that maps robot::ToolCommand and
// robot::ToolStatus field by field, so a change of those structs is adapted here only.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "maintbot/robot/robot_interface.hpp"

namespace maintbot::ros2 {

// A pose as 12 numbers, the rows of [R | p]: exact, unlike a quaternion round trip.
[[nodiscard]] nlohmann::json pose_to_json(const Pose& X);
[[nodiscard]] Pose pose_from_json(const nlohmann::json& j);

[[nodiscard]] nlohmann::json tool_command_to_json(const robot::ToolCommand& command);
// Throws InputError naming the field when `j` is not a tool command.
[[nodiscard]] robot::ToolCommand tool_command_from_json(const nlohmann::json& j);

[[nodiscard]] nlohmann::json tool_status_to_json(const robot::ToolStatus& status);
[[nodiscard]] robot::ToolStatus tool_status_from_json(const nlohmann::json& j);

}  // namespace maintbot::ros2
