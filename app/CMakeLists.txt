# fz_app: the application around the three libraries: the case (config/), the DEM scene built
# from it (scene/), what a run observes (observe/) and writes (output/), the runs (run/), and the
# command line (cli/); and the feedzone executable.
file(GLOB_RECURSE FZ_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER FZ_APP_SOURCES EXCLUDE REGEX ".*/main\\.cpp$")
add_library(fz_app STATIC ${FZ_APP_SOURCES})
target_include_directories(fz_app PUBLIC ${PROJECT_BINARY_DIR}/generated)
target_compile_definitions(fz_app PRIVATE FZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(fz_app PUBLIC fz_coupling fz_dem fz_plug tomlplusplus::tomlplusplus
                                    CLI11::CLI11 fmt::fmt hdf5::hdf5 nlohmann_json::nlohmann_json)
add_executable(feedzone cli/main.cpp)
target_link_libraries(feedzone PRIVATE fz_app)
set_target_properties(feedzone PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
