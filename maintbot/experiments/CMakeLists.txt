maintbot_module(experiments
  SOURCES metrics.cpp profile.cpp sim_executor.cpp trial.cpp campaign.cpp
  DEPS maintbot::skills maintbot::control maintbot::robot
  PRIVATE_DEPS maintbot::planning maintbot::sim fmt::fmt spdlog::spdlog Threads::Threads)
maintbot_module_tests(experiments DEPS maintbot::sim)
