# Running skill primitives on any robot::RobotInterface through the switching controller
# (DESIGN.md: execution). Knows nothing of the simulator: its tests run it on the MuJoCo cell.
maintbot_module(execution
  SOURCES profile.cpp setpoints.cpp stop_condition.cpp grip.cpp robot_executor.cpp control_loop.cpp routing.cpp
          transfer.cpp transfer_planner.cpp task.cpp relocalization.cpp
  DEPS maintbot::skills maintbot::planning maintbot::control maintbot::robot maintbot::perception
       maintbot::motion
  PRIVATE_DEPS fmt::fmt spdlog::spdlog)
maintbot_module_tests(execution DEPS maintbot::sim maintbot::experiments)
