#include "maintbot/execution/grip.hpp"

namespace maintbot::execution {

bool grips_part(const robot::ToolStatus& tool, double grip_force_n,
                const GripSensing& sensing) noexcept {
  return tool.gripper_closed && tool.gripper_opening_m > sensing.empty_opening_m &&
         tool.gripper_force_n >= sensing.min_force_share * grip_force_n;
}

bool grip_lost(const robot::ToolStatus& tool, double opening_at_grasp_m, double grip_force_n,
               const GripSensing& sensing) noexcept {
  return !tool.gripper_closed || tool.gripper_opening_m <= sensing.empty_opening_m ||
         opening_at_grasp_m - tool.gripper_opening_m > sensing.slip_closure_m ||
         tool.gripper_force_n < sensing.min_force_share * grip_force_n;
}

}  // namespace maintbot::execution
