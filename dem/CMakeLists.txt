# fz_dem: the DEM engine. Knows nothing of plug/ or coupling/.
file(GLOB_RECURSE FZ_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The contact laws' lanes are compiled once per instruction set (below), not as part of the glob.
list(REMOVE_ITEM FZ_DEM_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/contact/contact_lanes_isa.cpp)
add_library(fz_dem STATIC ${FZ_DEM_SOURCES})
target_link_libraries(fz_dem PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
# The contact laws' batch loops (dem/contact/contact_batch.hpp) vectorise only when the compiler
# may evaluate both sides of a select: no floating-point traps are enabled anywhere, and values
# are unchanged by this flag (it is not -ffast-math: no reassociation, no contraction).
target_compile_options(fz_dem PRIVATE -fno-trapping-math)

# dem/contact/contact_lanes.hpp: the lanes for generic x86-64 and, on x86-64, also for
# x86-64-v3 (AVX2) and x86-64-v4 (AVX-512), chosen at run time from what the CPU reports. No
# contraction into fused multiply-adds (-ffp-contract=off): every variant gives the same bits.
set(FZ_LANE_SETS generic)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  list(APPEND FZ_LANE_SETS avx2 avx512)
  target_compile_definitions(fz_dem PRIVATE FZ_LANES_X86=1)
endif()
set(FZ_LANE_MARCH_generic "")
set(FZ_LANE_MARCH_avx2 -march=x86-64-v3)
set(FZ_LANE_MARCH_avx512 -march=x86-64-v4)
foreach(set IN LISTS FZ_LANE_SETS)
  add_library(fz_dem_lanes_${set} OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/contact/contact_lanes_isa.cpp)
  target_link_libraries(fz_dem_lanes_${set} PRIVATE Eigen3::Eigen OpenMP::OpenMP_CXX)
  target_compile_definitions(fz_dem_lanes_${set} PRIVATE FZ_LANE_NS=lanes_${set})
  target_compile_options(fz_dem_lanes_${set} PRIVATE -fno-trapping-math -ffp-contract=off
                                                     ${FZ_LANE_MARCH_${set}})
  target_sources(fz_dem PRIVATE $<TARGET_OBJECTS:fz_dem_lanes_${set}>)
endforeach()
