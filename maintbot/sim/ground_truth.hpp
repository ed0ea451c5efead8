// The simulator's ground truth: what the cell really is, beyond what its sensors give. It is the
// seam of "Nothing past the sensors" (DESIGN.md): the trial's scorer, the fault injector, the
// replay recorder and tests read it; execution, skills, perception and control never do (they
// get a robot::RobotInterface, and a test checks that they cannot include this header).
#pragma once

#include <string>
#include <vector>

#include "maintbot/core/pose.hpp"

namespace maintbot::sim {

class GroundTruth {
 public:
  virtual ~GroundTruth() = default;

  // Index of a component of the cell by name; throws InputError for an unknown name.
  [[nodiscard]] virtual int component_index(const std::string& name) const = 0;
  [[nodiscard]] virtual Pose component_pose(int component) const = 0;  // X_WC
  // A screwed component's thread: engaged, its axial slide out of the seat (m) and its turn
  // about the thread axis (rad).
  [[nodiscard]] virtual bool thread_engaged(int component) const = 0;
  [[nodiscard]] virtual double thread_travel_m(int component) const = 0;
  [[nodiscard]] virtual double thread_turn_rad(int component) const = 0;
  // The component between the gripper's pads, or on the screwdriver's bit; -1: none.
  [[nodiscard]] virtual int held_component() const noexcept = 0;
  // A retained component (a hose in its port) is latched.
  [[nodiscard]] virtual bool retained(int component) const = 0;
  // |f| of the contact on the tool side, for the safety monitor: the F/T's low-passed
  // mechanical load before noise, bias and spikes, less the static weight of the flange, the
  // mounted tool and the held part (N, in W).
  [[nodiscard]] virtual double contact_force_n() const noexcept = 0;
  // Pose of a named site of the cell (a parked tool's TCP, a marker); throws InputError.
  [[nodiscard]] virtual Pose site_pose(const std::string& site) const = 0;
  // The geometry pairs touching a named body now, as "geom - geom" (empty: nothing touches it);
  // throws InputError for an unknown body.
  [[nodiscard]] virtual std::vector<std::string> contacts_of(const std::string& body) const = 0;
};

}  // namespace maintbot::sim
