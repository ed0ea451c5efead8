maintbot_module(report
  SOURCES svg.cpp report.cpp read.cpp
  DEPS maintbot::experiments nlohmann_json::nlohmann_json
  PRIVATE_DEPS fmt::fmt)
maintbot_module_tests(report)
