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

include(cmake/MaintbotModule.cmake)

if(MAINTBOT_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  enable_testing()
endif()

# Modules in data-flow order (DESIGN.md); each declares its own dependencies.
set(MAINTBOT_MODULES core model planning skills control robot sim perception motion experiments report journal video
                     cli)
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
