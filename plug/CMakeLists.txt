# fz_plug: plug-flow solids-conveying models. Knows nothing of dem/ or coupling/.
file(GLOB_RECURSE FZ_PLUG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(fz_plug STATIC ${FZ_PLUG_SOURCES})
target_link_libraries(fz_plug PUBLIC GSL::gsl PRIVATE SUNDIALS::cvode)
