# fz_dem: the DEM engine. Knows nothing of plug/ or coupling/.
file(GLOB_RECURSE FZ_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(fz_dem STATIC ${FZ_DEM_SOURCES})
target_link_libraries(fz_dem PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
# The contact laws' batch loops (dem/contact/contact_batch.hpp) vectorise only when the compiler
# may evaluate both sides of a select: no floating-point traps are enabled anywhere, and values
# are unchanged by this flag (it is not -ffast-math: no reassociation, no contraction).
target_compile_options(fz_dem PRIVATE -fno-trapping-math)
