#include "maintbot/execution/profile.hpp"

#include "maintbot/core/error.hpp"

namespace maintbot::execution {

ExecutionProfile make_profile(std::string_view name) {
  ExecutionProfile p;
  p.name = std::string(name);
  control::SwitchingControllerParams& c = p.controller;
  if (name == "paper") {
    // Section VI: 50 Hz main controller, admittance m = 5, d = 250, c = 500, IBVS k = 0.125.
    p.control_period = 0.02;
    c.ibvs.gain = 0.125;
    c.position.gain_linear = 1.0;
    c.position.gain_angular = 1.0;
    c.position.max_linear_velocity = 0.10;
    c.position.max_angular_velocity = 0.5;
    c.position.max_linear_acceleration = 0.5;
    c.position.max_angular_acceleration = 2.0;
    p.screwdriver_speed = 3.0;
    // IBVS at k = 0.125 1/s closes a 1 px band from a few millimetres of localization error in
    // ln(e0/e)/k ≈ 25-35 s: the 30 s default would cut it off.
    p.skills.timeout_fine = 60.0;
    // Held axes: about a damper (0.05 mm/s per N, 2.5 ms lag) so the loop through a 2e4–3e5 N/m
    // chain and the 20 ms period stays damped; the paper's m, d, c ring there.
    p.held_admittance = {Vector6::Constant(0.05), Vector6::Constant(50.0),
                         Vector6::Constant(20000.0)};
  } else if (name == "fast") {
    // The same laws at 1 kHz; a stiffer admittance (faster approach at the same forces) and a
    // higher visual-servoing gain, which the 20 Hz camera and the 1 kHz loop keep stable.
    p.control_period = 0.001;
    c.admittance.mass = Vector6::Constant(1.0);
    c.admittance.damping = Vector6::Constant(60.0);
    c.admittance.stiffness = Vector6::Constant(200.0);
    c.ibvs.gain = 1.5;
    // No IBVS gain schedule (gain_near): it lowers Fig. 8's noise floor (docs/control.md), but
    // with it the 7-axis cooling_lubricant trial (PandaTrial, seed 2) fails its assembly.
    c.position.gain_linear = 4.0;
    c.position.gain_angular = 4.0;
    c.position.max_linear_velocity = 0.40;
    c.position.max_angular_velocity = 1.5;
    c.position.max_linear_acceleration = 2.0;
    c.position.max_angular_acceleration = 8.0;
    c.safety.max_linear_velocity = 0.45;
    c.safety.max_angular_velocity = 1.8;
    c.safety.max_joint_state_age = 0.01;
    c.safety.max_wrench_age = 0.01;
    p.screwdriver_speed = 20.0;  // the spindle's rated speed
    p.skills.turn_rate = 20.0;
    // Held axes: about a damper (0.2 mm/s per N, 4 ms lag); with the 80 rad/s joint velocity
    // loop and the F/T filter the loop through a 2e4–3e5 N/m chain keeps its poles left of
    // −4 1/s, where m = 1, d = 60, c = 200 grows (docs/control.md).
    p.held_admittance = {Vector6::Constant(0.02), Vector6::Constant(20.0),
                         Vector6::Constant(5000.0)};
  } else {
    throw InputError({}, "unknown profile '" + std::string(name) + "' (expected paper or fast)",
                     std::string(name));
  }
  // Tilt axes: the same law with the torque/angular-velocity ratio scaled by a 0.1 m lever
  // (τ = F·L, ω = v/L, so m, d, c shrink by L²): a 1 N·m moment turns the wrist as fast as 10 N
  // moves it.
  constexpr double kLever2 = 0.1 * 0.1;
  for (control::AdmittanceParams* law : {&c.admittance, &p.held_admittance}) {
    for (int axis = 3; axis < 6; ++axis) {
      law->mass[axis] = kLever2 * law->mass[0];
      law->damping[axis] = kLever2 * law->damping[0];
      law->stiffness[axis] = kLever2 * law->stiffness[0];
    }
  }
  c.period = p.control_period;
  return p;
}

control::JointLimits arm_joint_limits(const robot::Kinematics& kinematics,
                                      const ExecutionProfile& profile) {
  const robot::JointLimits& arm = kinematics.limits();
  const auto n = arm.lower.size();
  if (n > control::kMaxJoints) throw InputError({}, "an arm of more than 8 joints");
  control::JointLimits limits;
  limits.position_min = arm.lower;
  limits.position_max = arm.upper;
  limits.velocity_max = arm.velocity;
  // The arm's own acceleration limits where it states them (a drives file), else the profile's.
  limits.acceleration_max = arm.acceleration.size() == n
                                ? control::JointVector(arm.acceleration)
                                : control::JointVector::Constant(
                                      n, profile.controller.joints.acceleration_max.maxCoeff());
  return limits;
}

}  // namespace maintbot::execution
