// The joint-space PI-PI cascade of the paper's robot (section V-C: "a standard PI-PI cascaded
// controller designed in the robot joint space"): a PI position loop produces the velocity
// reference for a PI velocity loop that produces motor torque, at 1 kHz. Plain maths over Eigen:
// configure() sizes everything, update() never allocates or throws.
#pragma once

#include <Eigen/Core>

#include "maintbot/robot/kinematics.hpp"

namespace maintbot::sim {

struct CascadeGains {
  robot::VectorX kp_position;  // 1/s
  robot::VectorX ki_position;  // 1/s^2
  robot::VectorX kp_velocity;  // N m s/rad
  robot::VectorX ki_velocity;  // N m/rad
};

// Gains from each joint's effective inertia I (kg m^2, rotor armature included) for a velocity
// loop of bandwidth w_v (rad/s): kp_v = I w_v with its PI zero a fifth of a decade below
// (ki_v = kp_v w_v / 5), and a position loop five times slower (kp_p = w_v / 5, ki_p = kp_p^2 / 5)
// so the loops stay separated.
[[nodiscard]] CascadeGains cascade_gains_for_inertia(const robot::VectorX& inertia,
                                                     double velocity_bandwidth);

enum class CascadeStatus { kOk, kSaturated };

class JointCascade {
 public:
  // max_acceleration (rad/s^2) ramps the commanded velocity as the drives' set-point generator.
  void configure(const CascadeGains& gains, const robot::JointLimits& limits, double period_s,
                 double max_acceleration);
  // Holds `q` from now on. The velocity integrator is preloaded with `tau_hold` (the torque that
  // holds the arm there, e.g. gravity) as a drive does when it takes over from the brakes.
  void reset(const robot::VectorX& q, const robot::VectorX& tau_hold) noexcept;

  // qd_command is the commanded joint velocity (ramped, clamped to the velocity limits, integrated
  // into the position reference, which is clamped to the position limits). Writes tau.
  [[nodiscard]] CascadeStatus update(const robot::VectorX& q, const robot::VectorX& qd,
                                     const robot::VectorX& qd_command,
                                     robot::VectorX& tau) noexcept;

  [[nodiscard]] const robot::VectorX& position_reference() const noexcept { return q_ref_; }

  // The cascade's memory (ramped command, reference, integrators): what SimulatedRobot's
  // snapshot() needs to continue bit for bit. The gains and limits come from configure().
  struct State {
    robot::VectorX v_ff, q_ref, position_integral, velocity_integral;
  };
  [[nodiscard]] State state() const {
    return {v_ff_, q_ref_, position_integral_, velocity_integral_};
  }
  void set_state(const State& state);  // throws ScenarioError when the sizes do not match

 private:
  CascadeGains gains_;
  robot::JointLimits limits_;
  double dt_ = 1e-3;
  double max_acceleration_ = 10.0;
  robot::VectorX v_ff_;
  robot::VectorX q_ref_;
  robot::VectorX position_integral_;
  robot::VectorX velocity_integral_;
};

}  // namespace maintbot::sim
