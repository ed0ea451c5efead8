maintbot_module(experiments
  SOURCES metrics.cpp
  DEPS maintbot::skills
  PRIVATE_DEPS fmt::fmt)
maintbot_module_tests(experiments)
