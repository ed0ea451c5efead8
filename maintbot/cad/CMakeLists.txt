# CAD import (issue 19): STEP and IGES through Open CASCADE, STL, OBJ and glTF through assimp,
# contact and fastener extraction, and the scenario writer. OCCT and assimp stay private to this
# module (no header of theirs in a public header), and the module is not part of the installed
# package (NO_EXPORT), so consumers never need either.
include(${PROJECT_SOURCE_DIR}/cmake/OcctToolkits.cmake)
find_package(assimp REQUIRED CONFIG)

maintbot_module(cad
  SOURCES import.cpp fasteners.cpp overrides.cpp assembly_builder.cpp contact_builder.cpp
          scenario_writer.cpp detail/naming.cpp
          samples.cpp detail/occt_reader.cpp detail/solid_geometry.cpp detail/touches.cpp
          detail/mesh_reader.cpp detail/triangle_mesh.cpp detail/mesh_cylinders.cpp
          detail/mesh_solid.cpp detail/mesh_import.cpp
  DEPS maintbot::model nlohmann_json::nlohmann_json
  PRIVATE_DEPS ${MAINTBOT_OCCT_TOOLKITS} assimp::assimp yaml-cpp fmt::fmt
  NO_EXPORT)
target_include_directories(maintbot_cad SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
# As Debian built OCCT: OCC_CATCH_SIGNALS turns a fault inside its readers into its exception.
target_compile_definitions(maintbot_cad PRIVATE OCC_CONVERT_SIGNALS)
maintbot_module_tests(cad DEPS maintbot::planning fmt::fmt)

# Writes the sample assemblies the tests use to STEP files (the README's import example).
add_executable(maintbot_cad_sample sample_main.cpp)
target_link_libraries(maintbot_cad_sample PRIVATE maintbot::cad)
maintbot_project_options(maintbot_cad_sample)
# The classifier's own test (face_classifier_test.cpp) builds its plates with OCCT.
target_include_directories(maintbot_cad_test SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(maintbot_cad_test PRIVATE ${MAINTBOT_OCCT_TOOLKITS})
