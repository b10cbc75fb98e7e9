# The hydrodynamic database: HDF5 files (so far the writer and reader the BEM results use).
find_package(HDF5 REQUIRED COMPONENTS C)
add_library(breach_database src/hdf5.cpp)
target_include_directories(breach_database PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(breach_database PUBLIC breach_core PRIVATE breach_build_flags HDF5::HDF5)
