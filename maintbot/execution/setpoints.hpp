// A skill primitive's hybrid move translated into what the switching controller runs: its
// parameters for the AP (speed cap, the in-contact admittance on held axes, the camera mount)
// and its set-point (frame, law per axis, goal pose, desired wrench, desired image features).
#pragma once

#include <cstddef>
#include <vector>

#include "maintbot/control/switching_controller.hpp"
#include "maintbot/execution/profile.hpp"
#include "maintbot/model/assembly.hpp"
#include "maintbot/robot/robot_interface.hpp"
#include "maintbot/skills/primitive.hpp"
#include "maintbot/skills/world_state.hpp"

namespace maintbot::execution {

[[nodiscard]] control::AxisControl to_axis_control(skills::ControlMode mode) noexcept;

// The profile's controller with the AP's speed cap and the held axes' admittance; `X_TC`: the
// camera in the TCP frame. The wrench is handed over in T (X_TS, X_TL identity).
[[nodiscard]] control::SwitchingControllerParams controller_params(const ExecutionProfile& profile,
                                                                   const skills::HybridMove& hm,
                                                                   const Pose& X_TC);

// The set-point of `hm` for a TCP turned by `phi` about its own z (the tool's symmetry turn).
[[nodiscard]] control::Setpoint setpoint_of(const skills::HybridMove& hm, double phi);

// A marker that may guide a fine positioning, with its desired normalized image point.
struct ServoMarker {
  int component = -1;  // assembly index
  int marker = -1;
  control::PointFeature desired;
};

// The markers a fine positioning servos on: each seen from the pre-pose X_WCam with the real
// camera mount at its component's believed pose; the servoed component's first, then those of
// every other component in place, so the servo keeps three points when the tool hides some.
[[nodiscard]] std::vector<ServoMarker> servo_markers(const model::Assembly& assembly,
                                                     const skills::WorldState& world,
                                                     std::size_t servoed, const Pose& X_WCam);

// The robot tool command for the AP's τ on the mounted tool kind; false when τ is no robot tool
// command (a wrist stroke, a tare, nothing). `screwdriver_speed`: rad/s of the bit.
[[nodiscard]] bool tool_command_of(const skills::SkillPrimitive& ap,
                                   const model::Assembly& assembly, double screwdriver_speed,
                                   robot::ToolCommand& out);

}  // namespace maintbot::execution
