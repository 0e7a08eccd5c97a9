# fz_coupling: case files, the DEM <-> plug hand-off, reports; and the feedzone executable.
file(GLOB_RECURSE FZ_COUPLING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER FZ_COUPLING_SOURCES EXCLUDE REGEX ".*/main\\.cpp$")
add_library(fz_coupling STATIC ${FZ_COUPLING_SOURCES})
target_include_directories(fz_coupling PUBLIC ${PROJECT_BINARY_DIR}/generated)
target_compile_definitions(fz_coupling PRIVATE FZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(fz_coupling PUBLIC fz_dem fz_plug tomlplusplus::tomlplusplus CLI11::CLI11
                                         fmt::fmt hdf5::hdf5 nlohmann_json::nlohmann_json)
add_executable(feedzone main.cpp)
target_link_libraries(feedzone PRIVATE fz_coupling)
set_target_properties(feedzone PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
