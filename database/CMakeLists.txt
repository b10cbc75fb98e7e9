# Result files and the hydrodynamic database: HDF5 (kept inside hdf5.cpp), the panel method's result
# files and its checkpoint (observers of bem::Sweep).
find_package(HDF5 REQUIRED COMPONENTS C HL)
add_library(breach_database src/hdf5.cpp src/bem_checkpoint.cpp src/bem_files.cpp src/bemio.cpp src/wamit.cpp src/hydro_db.cpp src/interpolation.cpp src/export.cpp src/refine.cpp)
target_include_directories(breach_database PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(breach_database PUBLIC breach_bem breach_core nlohmann_json::nlohmann_json PRIVATE breach_build_flags HDF5::HDF5 ${HDF5_HL_LIBRARIES})
