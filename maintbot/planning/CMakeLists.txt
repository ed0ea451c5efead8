maintbot_module(planning
  SOURCES plan.cpp sphere.cpp disassembly_space.cpp sdof_graph.cpp sequencer.cpp block_sequencer.cpp
          task_planner.cpp generator.cpp
  DEPS maintbot::model
  PRIVATE_DEPS fmt::fmt)
maintbot_module_tests(planning)
