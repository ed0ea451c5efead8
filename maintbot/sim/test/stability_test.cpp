// The simulation guard (issue 17, "a trial that goes unstable ends as a device failure in
// seconds"): a diverged step is an error that names when it happened, not a silent reset of the
// cell that the run would go on from.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "sim_test_support.hpp"

namespace maintbot::sim {
namespace {

using test::scenario_cell;

// Runs `steps` steps; returns the error's text, empty when every step was stable.
std::string run_steps(SimulatedRobot& robot, int steps) {
  try {
    for (int i = 0; i < steps; ++i) robot.step();
  } catch (const SimulationError& e) {
    return e.what();
  }
  return {};
}

TEST(SimStability, ANonFiniteStateEndsTheRunNamingTheTime) {
  for (const char* scenario : {"peg_in_hole", "valve"}) {
    SimulatedRobot robot(scenario_cell(scenario));
    EXPECT_EQ(run_steps(robot, 200), "") << scenario;  // 0.2 s standing: stable
    const double t = robot.time_s();
    MujocoAccess::data(robot)->qvel[0] = std::numeric_limits<double>::quiet_NaN();
    const std::string error = run_steps(robot, 1);
    EXPECT_NE(error.find("unstable at t = " + std::to_string(t).substr(0, 5)), std::string::npos)
        << scenario << ": " << error;
  }
}

TEST(SimStability, ABodyFasterThanAnythingInTheCellEndsTheRun) {
  // 1000 rad/s on the first arm joint (its drives reach 2 rad/s and change its speed by well
  // under 1 rad/s in a 1 ms step): no joint or part of the cell moves faster than a few m/s or
  // 6 rad/s (the bit), so a step that produces it has diverged.
  SimulatedRobot robot(scenario_cell("peg_in_hole"));
  MujocoAccess::data(robot)->qvel[0] = 1000.0;
  const std::string error = run_steps(robot, 1);
  EXPECT_NE(error.find("moves at"), std::string::npos) << error;
}

}  // namespace
}  // namespace maintbot::sim
