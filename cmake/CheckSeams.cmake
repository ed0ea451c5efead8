# The architecture's seams as a test (issue 16, DESIGN.md), run by ctest as `cmake -P` with
# SOURCE_DIR. Fails naming every file that crosses one:
#  1. MuJoCo only inside sim: no file outside maintbot/sim includes a MuJoCo header or a
#     sim-private header (maintbot/sim/detail/), tests of other modules included; sim's public
#     headers include neither.
#  2. Nothing past the sensors: execution, skills, control, perception, motion, planning, model,
#     robot, core and ros2 include no sim header at all outside their tests, so the simulator's
#     ground truth (sim/ground_truth.hpp) cannot reach them; only experiments, the CLI and tests
#     see it.
if(NOT DEFINED SOURCE_DIR)
  message(FATAL_ERROR "CheckSeams.cmake needs -DSOURCE_DIR=...")
endif()
set(violations "")
file(GLOB_RECURSE sources RELATIVE ${SOURCE_DIR} ${SOURCE_DIR}/maintbot/*.hpp
     ${SOURCE_DIR}/maintbot/*.cpp ${SOURCE_DIR}/examples/*.cpp ${SOURCE_DIR}/benchmarks/*.cpp)
set(sensor_side execution skills control perception motion planning model robot core ros2)
foreach(file IN LISTS sources)
  file(STRINGS ${SOURCE_DIR}/${file} includes REGEX "^[ \t]*#[ \t]*include")
  set(CMAKE_MATCH_1 "")
  string(REGEX MATCH "^maintbot/([a-z_0-9]+)/" _ ${file})
  set(module ${CMAKE_MATCH_1})
  set(sim_private FALSE)
  if(file MATCHES "^maintbot/sim/(detail/|test/|[a-z_0-9]+\\.cpp$)")
    set(sim_private TRUE)
  endif()
  foreach(line IN LISTS includes)
    if(line MATCHES "<mujoco/" OR line MATCHES "maintbot/sim/detail/")
      if(NOT sim_private)
        list(APPEND violations "${file}: ${line} (MuJoCo is private to sim's sources and tests)")
      endif()
    endif()
    if(line MATCHES "\"maintbot/sim/" AND NOT file MATCHES "/test/")
      list(FIND sensor_side "${module}" at)
      if(at GREATER_EQUAL 0)
        list(APPEND violations
             "${file}: ${line} (module ${module} sees only robot::RobotInterface, never the sim)")
      endif()
    endif()
  endforeach()
endforeach()
list(LENGTH sources checked)
if(violations)
  list(JOIN violations "\n  " text)
  message(FATAL_ERROR "seams crossed:\n  ${text}")
endif()
message("seams hold in ${checked} files")
