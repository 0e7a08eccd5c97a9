# fz_coupling: the DEM <-> plug coupling proper: the plug-onset detector (transition/), the
# hand-off of the DEM's interface values to the plug model (handoff/), and the one-/two-way
# feed-section driver. It takes typed inputs and knows nothing of the application (app/).
file(GLOB_RECURSE FZ_COUPLING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(fz_coupling STATIC ${FZ_COUPLING_SOURCES})
target_link_libraries(fz_coupling PUBLIC fz_dem fz_plug fmt::fmt nlohmann_json::nlohmann_json)
