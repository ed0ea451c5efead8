# The command-line tool: the only place that catches every error and maps it to an exit code.
add_library(maintbot_cli_lib STATIC commands.cpp run_command.cpp merge_command.cpp progress.cpp trial_store.cpp
                                   video_output.cpp validate_command.cpp plan_command.cpp program_command.cpp
                                   import_command.cpp serve_cell_command.cpp)
add_library(maintbot::cli ALIAS maintbot_cli_lib)
target_include_directories(maintbot_cli_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(maintbot_cli_lib PUBLIC maintbot::model maintbot::cad maintbot::planning maintbot::skills maintbot::experiments maintbot::report maintbot::journal maintbot::video maintbot::ros2 nlohmann_json::nlohmann_json
                                       PRIVATE CLI11::CLI11 fmt::fmt spdlog::spdlog)
maintbot_project_options(maintbot_cli_lib)

add_executable(maintbot main.cpp)
target_link_libraries(maintbot PRIVATE maintbot::cli)
maintbot_project_options(maintbot)
install(TARGETS maintbot RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(MAINTBOT_BUILD_TESTS)
  # End-to-end checks of the command line contract (exit codes, stdout/stderr separation).
  file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*_test.cpp)
  add_executable(maintbot_cli_test ${cli_tests})
  target_link_libraries(maintbot_cli_test PRIVATE maintbot::cli GTest::gtest_main GTest::gmock)
  target_compile_definitions(maintbot_cli_test PRIVATE
    MAINTBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MAINTBOT_EXE="$<TARGET_FILE:maintbot>"
    MAINTBOT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/maintbot/model/test/data")
  maintbot_project_options(maintbot_cli_test)
  add_dependencies(maintbot_cli_test maintbot)
  gtest_discover_tests(maintbot_cli_test WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       DISCOVERY_TIMEOUT 120 PROPERTIES LABELS cli)
endif()

if(MAINTBOT_BUILD_TESTS)
  # Issue 23: the Slurm campaign on a single-node cluster the test starts and stops; alone, since
  # the cluster's ports and the CPUs are the machine's.
  add_executable(maintbot_cluster_test test/cluster/slurm_campaign_test.cpp)
  target_link_libraries(maintbot_cluster_test PRIVATE maintbot::cli GTest::gtest_main GTest::gmock)
  target_compile_definitions(maintbot_cluster_test PRIVATE
    MAINTBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MAINTBOT_EXE="$<TARGET_FILE:maintbot>")
  maintbot_project_options(maintbot_cluster_test)
  add_dependencies(maintbot_cluster_test maintbot)
  gtest_discover_tests(maintbot_cluster_test WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       DISCOVERY_TIMEOUT 120
                       PROPERTIES LABELS cluster RESOURCE_LOCK slurm TIMEOUT 600)
endif()

if(MAINTBOT_BUILD_TESTS)
  # Issue 22: report.html's replay viewer in headless Chromium, judged from its pixels; alone,
  # since Chromium starting takes both cores.
  add_executable(maintbot_browser_test test/browser/replay_browser_test.cpp)
  target_link_libraries(maintbot_browser_test PRIVATE maintbot::cli GTest::gtest_main GTest::gmock)
  target_compile_definitions(maintbot_browser_test PRIVATE
    MAINTBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  maintbot_project_options(maintbot_browser_test)
  gtest_discover_tests(maintbot_browser_test WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       DISCOVERY_TIMEOUT 120
                       PROPERTIES LABELS browser RESOURCE_LOCK chromium TIMEOUT 600)
endif()
