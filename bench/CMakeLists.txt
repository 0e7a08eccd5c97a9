# Micro-benchmarks (not tests). Enable from the top level with add_subdirectory(bench).
add_executable(flight_distance_bench flight_distance_bench.cpp)
target_link_libraries(flight_distance_bench PRIVATE fz_dem)
