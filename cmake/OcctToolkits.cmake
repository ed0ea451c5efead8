# The Open CASCADE toolkits maintbot's CAD import uses, as library files, in
# MAINTBOT_OCCT_TOOLKITS (maintbot/cad and the fuzz project's STEP harness).
# OpenCASCADE_LIBRARIES lists Draw toolkits that are absent without libocct-draw-dev, and the
# imported toolkit targets name libtbb.so, absent without libtbb-dev: the toolkits themselves, as
# files (each shared library carries its own dependencies).
find_package(OpenCASCADE REQUIRED CONFIG)
set(maintbot_occt_toolkits TKXDESTEP TKXDEIGES TKSTEP TKSTEPBase TKIGES TKXSBase TKXCAF TKCAF
                           TKLCAF TKCDF TKVCAF TKMesh TKSTL TKBO TKBool TKPrim TKShHealing
                           TKTopAlgo TKGeomAlgo TKBRep TKGeomBase TKG3d TKG2d TKMath TKernel)
set(MAINTBOT_OCCT_TOOLKITS)
foreach(toolkit IN LISTS maintbot_occt_toolkits)
  find_library(MAINTBOT_OCCT_${toolkit} ${toolkit} PATHS ${OpenCASCADE_LIBRARY_DIR} NO_DEFAULT_PATH
               REQUIRED)
  list(APPEND MAINTBOT_OCCT_TOOLKITS ${MAINTBOT_OCCT_${toolkit}})
endforeach()
