# One Google Benchmark program per module: benchmarks/<module>_bench.cpp links maintbot::<module>
# (and, through it, everything that module depends on).
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source IN LISTS bench_sources)
  get_filename_component(stem ${source} NAME_WE)
  string(REGEX REPLACE "_bench$" "" module ${stem})
  if(NOT TARGET maintbot::${module})
    message(FATAL_ERROR "benchmarks/${stem}.cpp: no module target maintbot::${module}")
  endif()
  add_executable(bench_${module} ${source})
  target_link_libraries(bench_${module} PRIVATE maintbot::${module} benchmark::benchmark)
  maintbot_project_options(bench_${module})
endforeach()
# The sim benchmarks set up tasks with sim's test helpers (maintbot/sim/test/sim_test_support.hpp),
# which read MuJoCo's state as sim's own tests do.
find_package(mujoco REQUIRED)
target_link_libraries(bench_sim PRIVATE mujoco::mujoco)
