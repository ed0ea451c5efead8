maintbot_module(experiments
  SOURCES metrics.cpp profile.cpp sim_executor.cpp
  DEPS maintbot::skills maintbot::control maintbot::robot
  PRIVATE_DEPS fmt::fmt)
maintbot_module_tests(experiments DEPS maintbot::sim)
