# The installed-package test (issue 16): `cmake --install` of this build into a fresh prefix,
# then examples/consumer configured against that prefix alone (find_package(maintbot CONFIG)),
# built and run. Run by ctest as `cmake -P`, with BUILD_DIR, CONSUMER_DIR and WORK_DIR.
foreach(var BUILD_DIR CONSUMER_DIR WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "TestConsumer.cmake needs -D${var}=...")
  endif()
endforeach()
set(prefix ${WORK_DIR}/prefix)
set(consumer_build ${WORK_DIR}/consumer-build)
file(REMOVE_RECURSE ${WORK_DIR})

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${err}")
  endif()
endfunction()

run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(installed bin/maintbot lib/cmake/maintbot/maintbotConfig.cmake
        share/maintbot/scenarios/valve/assembly.yaml share/maintbot/robots/lwa4p/lwa4p.xml
        include/maintbot/planning/task_planner.hpp)
  if(NOT EXISTS ${prefix}/${installed})
    message(FATAL_ERROR "the install lacks ${installed}")
  endif()
endforeach()
# The installed tool finds its data beside it, not in the source tree.
run(${CMAKE_COMMAND} -E env --unset=MAINTBOT_DATA_DIR ${prefix}/bin/maintbot plan valve)
run(${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${consumer_build} -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix})
run(${CMAKE_COMMAND} --build ${consumer_build} -j 2)
run(${consumer_build}/maintbot_consumer)
file(REMOVE_RECURSE ${WORK_DIR})
