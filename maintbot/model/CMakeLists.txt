maintbot_module(model
  SOURCES assembly.cpp geometry_check.cpp loader.cpp summary.cpp
  DEPS maintbot::core
  PRIVATE_DEPS yaml-cpp fmt::fmt)
maintbot_module_tests(model DEPS fmt::fmt)
