add_library(breach_meshtool
  src/io.cpp
  src/io_gdf_nemoh.cpp
  src/check.cpp
  src/repair.cpp
  src/generate.cpp
  src/render.cpp
  src/hydrostatics.cpp
  src/hull_validation.cpp
  src/equilibrium.cpp
  src/gz.cpp)
target_include_directories(breach_meshtool PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(breach_meshtool
  PUBLIC breach_core
  PRIVATE assimp::assimp embree PNG::PNG breach_build_flags)
