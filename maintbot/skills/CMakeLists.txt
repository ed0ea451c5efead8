maintbot_module(skills
  SOURCES primitive.cpp world_state.cpp decomposition.cpp interpreter.cpp interpreter_geometry.cpp
    primitive_factories.cpp belief_update.cpp recovery.cpp process.cpp sequence_walker.cpp
    dry_run.cpp
  DEPS maintbot::planning
  PRIVATE_DEPS fmt::fmt)
maintbot_module_tests(skills)
