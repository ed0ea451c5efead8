# Helpers shared by every module: one library target per module, warnings as errors on
# project code only (never on third-party headers), tests discovered by CTest.

function(maintbot_project_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Werror)
  if(MAINTBOT_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# maintbot_module(<name> SOURCES ... [DEPS ...] [PRIVATE_DEPS ...] [NO_EXPORT])
# Creates maintbot_<name> with the alias maintbot::<name>; the repository root is the include root
# ("maintbot/<module>/<file>.hpp"). Unless NO_EXPORT, `cmake --install` puts the library in the
# package's export set, where find_package(maintbot CONFIG) gives it as maintbot::<name>.
function(maintbot_module name)
  cmake_parse_arguments(ARG "NO_EXPORT" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target maintbot_${name})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(maintbot::${name} ALIAS ${target})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  maintbot_project_options(${target})
  if(NOT ARG_NO_EXPORT)
    install(TARGETS ${target} EXPORT maintbotTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  endif()
endfunction()

# maintbot_module_tests(<name> [DEPS ...]): one test binary per module from test/*_test.cpp.
function(maintbot_module_tests name)
  if(NOT MAINTBOT_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*_test.cpp)
  if(NOT test_sources)
    return()
  endif()
  set(target maintbot_${name}_test)
  add_executable(${target} ${test_sources})
  target_link_libraries(${target} PRIVATE maintbot::${name} ${ARG_DEPS} GTest::gtest_main
                                          GTest::gmock)
  target_compile_definitions(${target} PRIVATE
    MAINTBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MAINTBOT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/data")
  maintbot_project_options(${target})
  gtest_discover_tests(${target} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 120
                       PROPERTIES LABELS ${name})
endfunction()
