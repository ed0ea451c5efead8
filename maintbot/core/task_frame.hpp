// The task frame TF ∈ {world, tcp, tool_i, rgbd} of a hybrid move (paper section V-A): one type
// for the skill primitives that name it and the controller that acts in it.
#pragma once

#include <string_view>

namespace maintbot {

enum class TaskFrame { kWorld, kTcp, kTool, kRgbd };

[[nodiscard]] constexpr std::string_view to_string(TaskFrame frame) {
  switch (frame) {
    case TaskFrame::kWorld:
      return "world";
    case TaskFrame::kTcp:
      return "tcp";
    case TaskFrame::kTool:
      return "tool";
    case TaskFrame::kRgbd:
      return "rgbd";
  }
  return "?";
}

}  // namespace maintbot
