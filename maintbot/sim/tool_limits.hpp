// The simulated tools' own limits, for what needs them outside the cell (the kinematic lower
// bound of a task's time, experiments/lower_bound.hpp). The values are those tools.cpp runs.
#pragma once

namespace maintbot::sim {

struct ToolLimits {
  double finger_speed = 0.0;        // m/s per finger, closing
  double finger_settle_time = 0.0;  // s the fingers must stand still before a grasp is decided
  double changer_lock_time = 0.0;   // s the tool changer needs to lock or unlock once in place
  double spindle_speed = 0.0;       // rad/s the screwdriver's bit is rated for
};

[[nodiscard]] ToolLimits tool_limits();

}  // namespace maintbot::sim
