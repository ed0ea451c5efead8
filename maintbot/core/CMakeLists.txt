maintbot_module(core
  SOURCES error.cpp pose.cpp log.cpp data_dir.cpp files.cpp
  DEPS Eigen3::Eigen fmt::fmt
  PRIVATE_DEPS spdlog::spdlog)
maintbot_module_tests(core)
