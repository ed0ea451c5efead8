// What a cell tells the robot that connects to it (topic maintbot/cell_info, latched, JSON in
// std_msgs/String): the arm's kinematic chain as the cell simulates it (the DDS robot uses this
// one, not a second model), the control period, joint and component names, the camera's
// intrinsics, the tools' coupling offsets and the trial the cell was drawn for.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "maintbot/robot/kinematics.hpp"
#include "maintbot/robot/robot_interface.hpp"

namespace maintbot::ros2 {

struct CellInfo {
  std::string scenario;
  std::uint64_t seed = 0;
  int trial = 0;
  std::string profile;
  std::string perception;
  double control_period_s = 0.0;
  std::vector<std::string> joint_names;
  std::vector<std::string> component_names;
  robot::CameraIntrinsics intrinsics;
  std::optional<robot::SerialChain> chain;
  std::vector<Pose> tool_offsets_X_KT;  // per tool of the scenario, in its order
};

// The info of a cell serving `robot` (its kinematics must be a robot::SerialChain).
[[nodiscard]] CellInfo describe_cell(const robot::RobotInterface& robot);

[[nodiscard]] nlohmann::json cell_info_to_json(const CellInfo& info);
// Throws InputError naming the missing or malformed field.
[[nodiscard]] CellInfo cell_info_from_json(const nlohmann::json& j);

}  // namespace maintbot::ros2
