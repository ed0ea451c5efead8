cmake_minimum_required(VERSION 3.22)
project(maintbot VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MAINTBOT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MAINTBOT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(MAINTBOT_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)

# Third-party packages, all from Debian (scripts/install-deps).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

include(GNUInstallDirs)
include(cmake/MaintbotModule.cmake)

if(MAINTBOT_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  enable_testing()
endif()

# Modules in data-flow order (DESIGN.md); each declares its own dependencies.
set(MAINTBOT_MODULES core model cad planning skills control robot sim perception motion execution experiments report journal video
                     ros2 cli)
foreach(module IN LISTS MAINTBOT_MODULES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/maintbot/${module}/CMakeLists.txt)
    add_subdirectory(maintbot/${module})
  endif()
endforeach()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/examples/CMakeLists.txt)
  add_subdirectory(examples)
endif()

if(MAINTBOT_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()

# The installed package (issue 16): libraries, headers, the CLI, scenarios and robots under the
# prefix; find_package(maintbot CONFIG) gives the exported targets maintbot::core ...
# maintbot::journal. examples/consumer is a project outside this build that uses them.
include(CMakePackageConfigHelpers)
set(MAINTBOT_DATA_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/maintbot)
install(DIRECTORY maintbot/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/maintbot
        FILES_MATCHING PATTERN "*.hpp"
        PATTERN "test" EXCLUDE PATTERN "detail" EXCLUDE PATTERN "viewer" EXCLUDE PATTERN "cli" EXCLUDE
        PATTERN "video" EXCLUDE PATTERN "cad" EXCLUDE PATTERN "ros2" EXCLUDE)
install(DIRECTORY scenarios robots DESTINATION ${MAINTBOT_DATA_INSTALL_DIR})
install(FILES LICENSE README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(EXPORT maintbotTargets NAMESPACE maintbot::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/maintbot)
configure_package_config_file(cmake/maintbotConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/maintbotConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/maintbot
  PATH_VARS MAINTBOT_DATA_INSTALL_DIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/maintbotConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/maintbotConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/maintbotConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/maintbot)

if(MAINTBOT_BUILD_TESTS)
  # MuJoCo only inside sim; the ground truth out of reach of everything that would drive a real
  # arm (cmake/CheckSeams.cmake).
  add_test(NAME Seams.MujocoOnlyInsideSimAndNoSimOnTheSensorSide
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -P ${PROJECT_SOURCE_DIR}/cmake/CheckSeams.cmake)
  # The installed package as a user gets it: installed into a fresh prefix, the consumer project
  # configured against it with find_package, built and run (cmake/TestConsumer.cmake).
  add_test(NAME PackageConsumer.InstalledPackageBuildsAndRunsTheConsumer
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                   -DCONSUMER_DIR=${PROJECT_SOURCE_DIR}/examples/consumer
                   -DWORK_DIR=${CMAKE_BINARY_DIR}/package-test
                   -P ${PROJECT_SOURCE_DIR}/cmake/TestConsumer.cmake)
  set_tests_properties(PackageConsumer.InstalledPackageBuildsAndRunsTheConsumer PROPERTIES
    LABELS package TIMEOUT 600
    PASS_REGULAR_EXPRESSION "roughPos on the consumer's robot: success")
endif()
