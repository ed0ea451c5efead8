// What the gripper's own drive says about a grasp, as on a real parallel gripper: how far apart
// the fingers stopped and how hard they push. A grasp holds by friction alone, so whether a part
// is held, and whether it slipped out, is read from these (never from the simulator).
#pragma once

#include "maintbot/robot/robot_interface.hpp"

namespace maintbot::execution {

struct GripSensing {
  // Fingers closed nearer than this have nothing between them (every graspable part is wider).
  double empty_opening_m = 0.002;
  // A held part has slipped out when the fingers have closed this much further since the grasp
  // (they follow the part's flank as it slides out, then meet).
  double slip_closure_m = 0.003;
  // A squeeze below this share of the force limit is not a stalled grip (still closing).
  double min_force_share = 0.8;
};

// The fingers have stopped on something and squeeze it with the force limit `grip_force_n`.
[[nodiscard]] bool grips_part(const robot::ToolStatus& tool, double grip_force_n,
                              const GripSensing& sensing = {}) noexcept;

// A part gripped with the fingers `opening_at_grasp_m` apart and the force limit `grip_force_n`
// is gone from between them, or no longer squeezed (the drive's effort has dropped: a part then
// held by nothing but its contacts is not held).
[[nodiscard]] bool grip_lost(const robot::ToolStatus& tool, double opening_at_grasp_m,
                             double grip_force_n, const GripSensing& sensing = {}) noexcept;

}  // namespace maintbot::execution
