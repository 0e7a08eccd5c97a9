# fz_dem: the DEM engine. Knows nothing of plug/ or coupling/.
file(GLOB_RECURSE FZ_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(fz_dem STATIC ${FZ_DEM_SOURCES})
target_link_libraries(fz_dem PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
