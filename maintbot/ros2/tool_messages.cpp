#include "maintbot/ros2/tool_messages.hpp"

#include <array>
#include <utility>

#include "maintbot/core/error.hpp"

namespace maintbot::ros2 {
namespace {

constexpr std::array<std::pair<robot::ToolAction, const char*>, 7> kActions{{
    {robot::ToolAction::kAttach, "attach"},
    {robot::ToolAction::kRelease, "release"},
    {robot::ToolAction::kOpenGripper, "open_gripper"},
    {robot::ToolAction::kCloseGripper, "close_gripper"},
    {robot::ToolAction::kTurn, "turn"},
    {robot::ToolAction::kStopTurn, "stop_turn"},
    {robot::ToolAction::kDisengage, "disengage"},
}};
constexpr std::array<std::pair<robot::ToolActivity, const char*>, 4> kActivities{{
    {robot::ToolActivity::kIdle, "idle"},
    {robot::ToolActivity::kBusy, "busy"},
    {robot::ToolActivity::kDone, "done"},
    {robot::ToolActivity::kFailed, "failed"},
}};

template <class Enum, std::size_t N>
const char* name_of(const std::array<std::pair<Enum, const char*>, N>& table, Enum value) {
  for (const auto& [e, name] : table) {
    if (e == value) return name;
  }
  return "?";
}

template <class Enum, std::size_t N>
Enum value_of(const std::array<std::pair<Enum, const char*>, N>& table, const std::string& name,
              const char* field) {
  for (const auto& [e, n] : table) {
    if (name == n) return e;
  }
  throw InputError({}, std::string("tool message: unknown ") + field + " '" + name + "'", field);
}

template <class T>
T field(const nlohmann::json& j, const char* name) {
  if (!j.is_object() || !j.contains(name)) {
    throw InputError({}, std::string("tool message: missing '") + name + "'", name);
  }
  try {
    return j.at(name).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw InputError({}, std::string("tool message: '") + name + "' has the wrong type", name);
  }
}

}  // namespace

nlohmann::json pose_to_json(const Pose& X) {
  nlohmann::json j = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) j.push_back(X.matrix()(r, c));
  }
  return j;
}

Pose pose_from_json(const nlohmann::json& j) {
  if (!j.is_array() || j.size() != 12) {
    throw InputError({}, "pose: expected 12 numbers (the rows of [R | p])");
  }
  Pose X = Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      if (!j[static_cast<std::size_t>(4 * r + c)].is_number()) {
        throw InputError({}, "pose: expected 12 numbers (the rows of [R | p])");
      }
      X.matrix()(r, c) = j[static_cast<std::size_t>(4 * r + c)].get<double>();
    }
  }
  return X;
}

nlohmann::json tool_command_to_json(const robot::ToolCommand& command) {
  return {{"action", name_of(kActions, command.action)},
          {"tool", command.tool},
          {"direction", command.direction == robot::TurnDirection::kLoosen ? "loosen" : "tighten"},
          {"speed_rad_s", command.speed_rad_s},
          {"torque_limit_nm", command.torque_limit_nm},
          {"angle_rad", command.angle_rad}};
}

robot::ToolCommand tool_command_from_json(const nlohmann::json& j) {
  robot::ToolCommand c;
  c.action = value_of(kActions, field<std::string>(j, "action"), "action");
  c.tool = field<std::string>(j, "tool");
  const std::string direction = field<std::string>(j, "direction");
  if (direction != "loosen" && direction != "tighten") {
    throw InputError({}, "tool message: direction '" + direction + "' (loosen or tighten)",
                     "direction");
  }
  c.direction =
      direction == "loosen" ? robot::TurnDirection::kLoosen : robot::TurnDirection::kTighten;
  c.speed_rad_s = field<double>(j, "speed_rad_s");
  c.torque_limit_nm = field<double>(j, "torque_limit_nm");
  c.angle_rad = field<double>(j, "angle_rad");
  return c;
}

nlohmann::json tool_status_to_json(const robot::ToolStatus& s) {
  return {{"mounted_tool", s.mounted_tool},
          {"X_FT", pose_to_json(s.X_FT)},
          {"activity", name_of(kActivities, s.activity)},
          {"message", s.message},
          {"gripper_closed", s.gripper_closed},
          {"gripper_opening_m", s.gripper_opening_m},
          {"gripper_force_n", s.gripper_force_n},
          {"bit_engaged", s.bit_engaged},
          {"bit_angle_rad", s.bit_angle_rad},
          {"bit_torque_nm", s.bit_torque_nm},
          {"bit_stalled", s.bit_stalled}};
}

robot::ToolStatus tool_status_from_json(const nlohmann::json& j) {
  robot::ToolStatus s;
  s.mounted_tool = field<std::string>(j, "mounted_tool");
  s.X_FT = pose_from_json(field<nlohmann::json>(j, "X_FT"));
  s.activity = value_of(kActivities, field<std::string>(j, "activity"), "activity");
  s.message = field<std::string>(j, "message");
  s.gripper_closed = field<bool>(j, "gripper_closed");
  s.gripper_opening_m = field<double>(j, "gripper_opening_m");
  s.gripper_force_n = field<double>(j, "gripper_force_n");
  s.bit_engaged = field<bool>(j, "bit_engaged");
  s.bit_angle_rad = field<double>(j, "bit_angle_rad");
  s.bit_torque_nm = field<double>(j, "bit_torque_nm");
  s.bit_stalled = field<bool>(j, "bit_stalled");
  return s;
}

}  // namespace maintbot::ros2
