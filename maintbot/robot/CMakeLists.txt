maintbot_module(robot
  SOURCES kinematics.cpp robot_interface.cpp inverse_kinematics.cpp
  DEPS maintbot::core Eigen3::Eigen)
maintbot_module_tests(robot)
