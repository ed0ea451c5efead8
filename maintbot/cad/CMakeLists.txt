# CAD import (issue 19): STEP and IGES through Open CASCADE, STL, OBJ and glTF through assimp,
# contact and fastener extraction, and the scenario writer. OCCT and assimp stay private to this
# module (no header of theirs in a public header), and the module is not part of the installed
# package (NO_EXPORT), so consumers never need either.
find_package(OpenCASCADE REQUIRED CONFIG)
find_package(assimp REQUIRED CONFIG)
# OpenCASCADE_LIBRARIES lists Draw toolkits that are absent without libocct-draw-dev, and the
# imported toolkit targets name libtbb.so, absent without libtbb-dev: the toolkits this module
# uses, as files (each shared library carries its own dependencies).
set(occt_toolkits TKXDESTEP TKXDEIGES TKSTEP TKSTEPBase TKIGES TKXSBase TKXCAF TKCAF
                           TKLCAF TKCDF TKVCAF TKMesh TKSTL TKBO TKBool TKPrim TKShHealing
                           TKTopAlgo TKGeomAlgo TKBRep TKGeomBase TKG3d TKG2d TKMath TKernel)
set(MAINTBOT_OCCT_TOOLKITS)
foreach(toolkit IN LISTS occt_toolkits)
  find_library(MAINTBOT_OCCT_${toolkit} ${toolkit} PATHS ${OpenCASCADE_LIBRARY_DIR} NO_DEFAULT_PATH
               REQUIRED)
  list(APPEND MAINTBOT_OCCT_TOOLKITS ${MAINTBOT_OCCT_${toolkit}})
endforeach()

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
maintbot_module_tests(cad DEPS maintbot::planning fmt::fmt)

# Writes the sample assemblies the tests use to STEP files (the README's import example).
add_executable(maintbot_cad_sample sample_main.cpp)
target_link_libraries(maintbot_cad_sample PRIVATE maintbot::cad)
maintbot_project_options(maintbot_cad_sample)
# The classifier's own test (face_classifier_test.cpp) builds its plates with OCCT.
target_include_directories(maintbot_cad_test SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(maintbot_cad_test PRIVATE ${MAINTBOT_OCCT_TOOLKITS})
