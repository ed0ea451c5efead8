# Path planning for rough positioning: its own module (not files in `planning`) so that it can
# depend on robot and perception, which sit below planning in the data flow, and so that it
# never conflicts with the task planner's files.
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)
find_package(Boost REQUIRED COMPONENTS serialization filesystem system)

maintbot_module(motion
  SOURCES arm_geometry.cpp collision_checker.cpp timed_path.cpp path_planner.cpp
  DEPS maintbot::robot maintbot::perception fcl
  PRIVATE_DEPS ${OMPL_LIBRARIES} Boost::serialization Boost::filesystem Boost::system)
target_include_directories(maintbot_motion SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
maintbot_module_tests(motion DEPS maintbot::sim)
