# dem/: the fixed-step engine, scheme families, the table method.
# It must not depend on reference/ (only on table files and trajectories).
file(GLOB DEMLAB_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(demlab_dem STATIC ${DEMLAB_DEM_SOURCES})
target_link_libraries(demlab_dem PUBLIC demlab_common PRIVATE demlab_warnings)
# OpenMP for the many-body loops (dem/omp.hpp): GCC's libgomp comes with the
# compiler; a compiler without it builds them serially.
find_package(OpenMP)
if(OpenMP_CXX_FOUND)
  target_link_libraries(demlab_dem PUBLIC OpenMP::OpenMP_CXX)
endif()
