// The safety filter every command passes (STYLE.md, after libfranka's rate limiting): Cartesian
// and joint velocity and acceleration limits, joint position limits, a contact-force limit that
// stops the motion, rejection of non-finite values and a watchdog on sensor age.
//
// A stop commands zero velocity at once and is not rate-limited: it hands the deceleration to the
// robot's joint PI-PI cascade (paper section VI), as a protective stop does. After a stop the
// filter's history is zero, so restarting is acceleration-limited from rest.
#pragma once

#include "maintbot/control/control_status.hpp"
#include "maintbot/control/limits.hpp"

namespace maintbot::control {

struct SafetyLimits {
  double max_linear_velocity = 0.25;      // m/s, tool-frame origin
  double max_angular_velocity = 1.0;      // rad/s
  double max_linear_acceleration = 2.0;   // m/s²
  double max_angular_acceleration = 8.0;  // rad/s²
  double max_contact_force = 80.0;        // N, |f| of the bias-free wrench
  double max_contact_torque = 10.0;       // N·m, |τ| about the tool-frame origin
  double max_joint_state_age = 0.05;      // s: 2.5 periods at 50 Hz
  double max_wrench_age = 0.05;           // s
  double max_feature_age = 0.2;           // s: 4 frames of the 20 Hz vision (paper VI-B)
};

// Time stamps of the latest sensor data, all on the controller clock (seconds).
struct SensorStamps {
  double now = 0.0;
  double joint_state = 0.0;
  double wrench = 0.0;
  double features = 0.0;
  bool features_needed = false;  // only visual servoing needs fresh images
};

class SafetyFilter {
 public:
  // Throws InputError for non-positive or non-finite limits or period, or invalid joint limits.
  void configure(const SafetyLimits& limits, const JointLimits& joints, double period);

  // Forgets the previous commands (they become zero).
  void reset() noexcept;

  // Watchdog: kStoppedStaleSensor when a stamp is older than its bound (a NaN age counts as
  // stale), else kOk.
  [[nodiscard]] ControlStatus check_sensors(const SensorStamps& stamps) const noexcept;

  // kStoppedForceLimit when |f| or |τ| of the bias-free wrench F_T exceeds its bound,
  // kStoppedNonFinite for a non-finite wrench, else kOk.
  [[nodiscard]] ControlStatus check_contact(const Wrench& F_T) const noexcept;

  // Scales V_WT (about the tool-frame origin, in W) into the velocity limits, then its change
  // since the previous call into the acceleration limits, both preserving the twist's direction.
  // A non-finite V_WT becomes zero with kStoppedNonFinite. Returns kLimited when scaled.
  [[nodiscard]] ControlStatus limit_twist(Twist& V_WT) noexcept;

  // Same for joint velocities qd at positions q, with the joint-position limits as braking
  // bounds (limits.hpp); position limits take priority over the acceleration limit in the one
  // case where both cannot hold (q moved outside what the commands predicted).
  [[nodiscard]] ControlStatus limit_joint_velocity(const JointVector& q, JointVector& qd) noexcept;

  // Zero commands and history.
  void stop(Twist& V_WT, JointVector& qd) noexcept;

  [[nodiscard]] const SafetyLimits& limits() const noexcept { return limits_; }
  [[nodiscard]] const JointLimits& joint_limits() const noexcept { return joints_; }
  [[nodiscard]] double period() const noexcept { return period_; }

 private:
  SafetyLimits limits_;
  JointLimits joints_;
  double period_ = 0.0;
  Twist last_twist_ = Twist::Zero();
  JointVector last_qd_ = JointVector::Zero(kNumJoints);
};

}  // namespace maintbot::control
