// R_p, the position controller of the switching controller (paper section VI): a Cartesian pose
// error in the task frame becomes a twist, limited in velocity and acceleration.
#pragma once

#include <array>

#include "maintbot/core/pose.hpp"

namespace maintbot::control {

// Which of the six task-frame axes [x y z rx ry rz] a law drives.
using AxisMask = std::array<bool, 6>;

struct PositionControllerParams {
  double gain_linear = 2.0;               // 1/s, proportional gain on the position error
  double gain_angular = 2.0;              // 1/s, proportional gain on the rotation vector
  double max_linear_velocity = 0.25;      // m/s
  double max_angular_velocity = 1.0;      // rad/s
  double max_linear_acceleration = 1.0;   // m/s²
  double max_angular_acceleration = 4.0;  // rad/s²
};

class PositionController {
 public:
  // Throws InputError for non-positive or non-finite parameters or period.
  void configure(const PositionControllerParams& params, double period);

  // Bumpless start: the next command is reached from `V_K` under the acceleration limit.
  void reset(const Twist& V_K) noexcept { last_ = V_K; }
  void reset_axis(int axis, double velocity) noexcept { last_(axis) = velocity; }

  // One cycle of R_p. `error_K` is [p_KG; rotvec] of the goal G relative to the task frame K,
  // expressed in K (pose_error() rotated into K). Only the axes in `mask` are driven; the others
  // come out zero. The linear and angular parts each follow
  //   v = e/|e| · min(k·|e|, v_max, braking speed for |e| under a_max),
  // then change by at most a_max·T per cycle, so the frame stops at the goal without overshoot.
  [[nodiscard]] Twist update(const Vector6& error_K, const AxisMask& mask) noexcept;

  [[nodiscard]] const PositionControllerParams& params() const noexcept { return params_; }

 private:
  PositionControllerParams params_;
  double period_ = 0.0;
  Twist last_ = Twist::Zero();
};

}  // namespace maintbot::control
