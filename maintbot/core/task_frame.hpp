// The task frame TF ∈ {world, tcp, tool_i, rgbd} of a hybrid move (paper section V-A): one type
// for the skill primitives that name it and the controller that acts in it.
#pragma once

#include <array>
#include <string_view>

#include "maintbot/core/enum_names.hpp"

namespace maintbot {

enum class TaskFrame { kWorld, kTcp, kTool, kRgbd };

[[nodiscard]] constexpr std::string_view to_string(TaskFrame frame) {
  constexpr std::array<std::string_view, 4> kNames{"world", "tcp", "tool", "rgbd"};
  return name_of(frame, kNames);
}

}  // namespace maintbot
