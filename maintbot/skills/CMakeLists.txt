maintbot_module(skills
  SOURCES primitive.cpp world_state.cpp rules.cpp interpreter.cpp dry_run.cpp
  DEPS maintbot::planning
  PRIVATE_DEPS fmt::fmt)
maintbot_module_tests(skills)
