find_package(CGAL REQUIRED)
# CGAL is confined to boolean.cpp, lid.cpp and remesh.cpp (slow translation units, -frounding-math kept private).
add_library(breach_hrm_boolean STATIC src/boolean.cpp src/lid.cpp src/remesh.cpp)
target_include_directories(breach_hrm_boolean PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(breach_hrm_boolean PUBLIC breach_meshtool breach_core PRIVATE CGAL::CGAL breach_build_flags)

add_library(breach_hrm src/damage.cpp src/auto_lid.cpp)
target_include_directories(breach_hrm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(breach_hrm PUBLIC breach_meshtool breach_core PRIVATE breach_hrm_boolean breach_build_flags)
