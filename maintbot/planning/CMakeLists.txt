maintbot_module(planning
  SOURCES plan.cpp
  DEPS maintbot::model)
maintbot_module_tests(planning)
