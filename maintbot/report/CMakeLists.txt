# The replay viewer (issue 22): three.js from the npm registry (versions pinned by the lockfile),
# bundled by esbuild into one classic script, assembled into the library (viewer_blob.S).
find_program(MAINTBOT_NPM npm REQUIRED)
set(viewer_src ${CMAKE_CURRENT_SOURCE_DIR}/viewer)
set(viewer_build ${CMAKE_CURRENT_BINARY_DIR}/viewer)
set(viewer_js ${viewer_build}/viewer.js)
file(GLOB viewer_sources CONFIGURE_DEPENDS ${viewer_src}/src/*.js)
file(MAKE_DIRECTORY ${viewer_build})
add_custom_command(
  OUTPUT ${viewer_build}/node_modules/.package-lock.json
  COMMAND ${CMAKE_COMMAND} -E copy ${viewer_src}/package.json ${viewer_src}/package-lock.json
          ${viewer_build}
  COMMAND ${MAINTBOT_NPM} ci --no-audit --no-fund --loglevel=error
  WORKING_DIRECTORY ${viewer_build}
  DEPENDS ${viewer_src}/package.json ${viewer_src}/package-lock.json
  COMMENT "npm ci: three.js and esbuild for the replay viewer"
  VERBATIM)
add_custom_command(
  OUTPUT ${viewer_js}
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${viewer_src}/src ${viewer_build}/src
  COMMAND ${viewer_build}/node_modules/.bin/esbuild src/main.js --bundle --format=iife --minify
          --target=es2020 --log-level=warning --outfile=viewer.js
  WORKING_DIRECTORY ${viewer_build}
  DEPENDS ${viewer_build}/node_modules/.package-lock.json ${viewer_sources}
  COMMENT "esbuild: bundling the replay viewer"
  VERBATIM)
add_custom_target(maintbot_viewer DEPENDS ${viewer_js})
enable_language(ASM)
set_source_files_properties(viewer_blob.S PROPERTIES
  OBJECT_DEPENDS ${viewer_js}
  COMPILE_DEFINITIONS "MAINTBOT_VIEWER_JS=\"${viewer_js}\"")

maintbot_module(report
  SOURCES svg.cpp report.cpp read.cpp replay.cpp viewer_blob.S
  DEPS maintbot::experiments nlohmann_json::nlohmann_json
  PRIVATE_DEPS fmt::fmt)
add_dependencies(maintbot_report maintbot_viewer)
maintbot_module_tests(report)
