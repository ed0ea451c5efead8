// Time per mode (DESIGN.md, "Time per mode"): every control cycle is charged to exactly one of
// t_path (all axes position-controlled), t_vsc (any axis visually servoed), t_ftc (any axis
// force-controlled) or t_n (the robot stands still: tool commands, grasping, tare).
#pragma once

#include "maintbot/skills/executor.hpp"

namespace maintbot::execution {

enum class CycleMode { kIdle, kPath, kFtc, kVsc };

// Visual servoing outranks force control: a cycle with both is a vsc cycle (the camera leads).
[[nodiscard]] constexpr CycleMode cycle_mode(bool moving, bool visual, bool force) noexcept {
  if (!moving) return CycleMode::kIdle;
  if (visual) return CycleMode::kVsc;
  if (force) return CycleMode::kFtc;
  return CycleMode::kPath;
}

constexpr void charge(skills::ModeTimes& times, CycleMode mode, double period_s) noexcept {
  double* const clocks[] = {&times.idle, &times.path, &times.ftc, &times.vsc};  // CycleMode's order
  *clocks[static_cast<int>(mode)] += period_s;
}

}  // namespace maintbot::execution
