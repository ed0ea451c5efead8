// The compiled cell behind a SimulatedRobot, for sim's own tests that check the physics against
// MuJoCo's state directly. Sim-private: nothing outside sim (and its tests) includes it.
#pragma once

#include "maintbot/sim/detail/mujoco_support.hpp"
#include "maintbot/sim/simulated_robot.hpp"

namespace maintbot::sim {

struct MujocoAccess {
  [[nodiscard]] static const mjModel* model(const SimulatedRobot& robot) noexcept;
  // Writable for tests that set up a state by hand (the robot's own sensors follow on step()).
  [[nodiscard]] static mjData* data(const SimulatedRobot& robot) noexcept;
};

}  // namespace maintbot::sim
