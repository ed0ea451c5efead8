# libFuzzer harnesses for the assembly, scenario, URDF, mesh and STEP readers (docs/fuzzing.md). A
# separate project so the normal build never needs clang: `cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++`.
cmake_minimum_required(VERSION 3.22)
project(maintbot_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "fuzz/ needs clang++ (libFuzzer): run scripts/install-fuzz-deps and "
                      "configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)

get_filename_component(MAINTBOT_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)

# The code under test, instrumented for coverage and sanitizers; the tests are not part of it.
# yaml-cpp, fmt and spdlog come from Debian and are not instrumented.
file(GLOB loader_sources CONFIGURE_DEPENDS ${MAINTBOT_ROOT}/maintbot/core/*.cpp
     ${MAINTBOT_ROOT}/maintbot/model/*.cpp)
set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

add_library(maintbot_fuzz_loader STATIC ${loader_sources})
target_include_directories(maintbot_fuzz_loader PUBLIC ${MAINTBOT_ROOT})
target_link_libraries(maintbot_fuzz_loader PUBLIC Eigen3::Eigen fmt::fmt PRIVATE yaml-cpp
                                                   spdlog::spdlog)
target_compile_options(maintbot_fuzz_loader PRIVATE -fsanitize=fuzzer-no-link ${sanitizers})

# A harness: fuzz/<name>.cpp linked with libFuzzer against the instrumented library `lib`.
function(maintbot_fuzz_harness name lib)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${lib})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${sanitizers})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer ${sanitizers})
endfunction()

maintbot_fuzz_harness(assembly_fuzz maintbot_fuzz_loader)
maintbot_fuzz_harness(scenario_fuzz maintbot_fuzz_loader)

# The URDF reader (issue 20) with the chain types it fills; urdfdom, console_bridge and TinyXML
# come from Debian (liburdfdom-dev), uninstrumented.
find_package(urdfdom REQUIRED CONFIG)
add_library(maintbot_fuzz_urdf STATIC ${MAINTBOT_ROOT}/maintbot/robot/urdf_reader.cpp
            ${MAINTBOT_ROOT}/maintbot/robot/robot_description.cpp
            ${MAINTBOT_ROOT}/maintbot/robot/kinematics.cpp)
target_include_directories(maintbot_fuzz_urdf PUBLIC ${MAINTBOT_ROOT})
target_link_libraries(maintbot_fuzz_urdf PUBLIC maintbot_fuzz_loader PRIVATE urdfdom::urdfdom_model)
target_compile_options(maintbot_fuzz_urdf PRIVATE -fsanitize=fuzzer-no-link ${sanitizers})
maintbot_fuzz_harness(urdf_fuzz maintbot_fuzz_urdf)

# The mesh reader's maintbot side (issue 19): scene walk, weld, shells, closedness, cylinder fit.
# assimp comes from Debian (libassimp-dev), uninstrumented; OCCT is not part of it.
find_package(assimp REQUIRED CONFIG)
add_library(maintbot_fuzz_mesh STATIC ${MAINTBOT_ROOT}/maintbot/cad/detail/mesh_reader.cpp
            ${MAINTBOT_ROOT}/maintbot/cad/detail/triangle_mesh.cpp
            ${MAINTBOT_ROOT}/maintbot/cad/detail/mesh_cylinders.cpp)
target_include_directories(maintbot_fuzz_mesh PUBLIC ${MAINTBOT_ROOT})
target_link_libraries(maintbot_fuzz_mesh PUBLIC maintbot_fuzz_loader PRIVATE assimp::assimp)
target_compile_options(maintbot_fuzz_mesh PRIVATE -fsanitize=fuzzer-no-link ${sanitizers})
maintbot_fuzz_harness(mesh_fuzz maintbot_fuzz_mesh)

# The STEP reader's maintbot side (issue 19): the whole import, OCCT's reading included. The cad
# module's sources are instrumented; OCCT (libocct-*-dev) and assimp are Debian's, uninstrumented.
include(${MAINTBOT_ROOT}/cmake/OcctToolkits.cmake)
find_package(nlohmann_json REQUIRED)
file(GLOB cad_sources CONFIGURE_DEPENDS ${MAINTBOT_ROOT}/maintbot/cad/*.cpp
     ${MAINTBOT_ROOT}/maintbot/cad/detail/*.cpp)
list(FILTER cad_sources EXCLUDE REGEX "sample_main\\.cpp$")
add_library(maintbot_fuzz_cad STATIC ${cad_sources})
target_include_directories(maintbot_fuzz_cad PUBLIC ${MAINTBOT_ROOT})
target_include_directories(maintbot_fuzz_cad SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_compile_definitions(maintbot_fuzz_cad PRIVATE OCC_CONVERT_SIGNALS)
target_link_libraries(maintbot_fuzz_cad PUBLIC maintbot_fuzz_loader nlohmann_json::nlohmann_json
                      PRIVATE ${MAINTBOT_OCCT_TOOLKITS} assimp::assimp yaml-cpp)
target_compile_options(maintbot_fuzz_cad PRIVATE -fsanitize=fuzzer-no-link ${sanitizers})
maintbot_fuzz_harness(step_fuzz maintbot_fuzz_cad)
