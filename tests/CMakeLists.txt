# One test executable per module (unit tests link only what they test), plus physics acceptance
# tests. Every test asserts a number that would be wrong if the physics were.
include(GoogleTest)
function(fz_test_exe name dir)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(srcs)
    add_executable(${name} ${srcs})
    target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE FZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                              FZ_BINARY_DIR="${PROJECT_BINARY_DIR}")
    # One thread per test process: ctest runs tests side by side, and oversubscribed OpenMP
    # barriers cost more than they save. Tests of threading set their own thread counts.
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS ${dir} ENVIRONMENT "OMP_NUM_THREADS=1")
  endif()
endfunction()
fz_test_exe(fz_dem_unit_tests unit/dem fz_dem)
fz_test_exe(fz_plug_unit_tests unit/plug fz_plug)
fz_test_exe(fz_coupling_unit_tests unit/coupling fz_app)
# The command-line tests run build/feedzone: building the tests builds it, and a missing binary fails.
add_dependencies(fz_coupling_unit_tests feedzone)
fz_test_exe(fz_physics_tests physics fz_dem)
# The promises of the feedzone binary (folders, locks, signals, refusals): these tests run it.
fz_test_exe(fz_reliability_tests reliability fz_app)
add_dependencies(fz_reliability_tests feedzone)
# The layering (dem/, plug/ <- coupling/ <- app/) read from the include lines; the planted tree's
# two violations must make the same check fail.
add_test(NAME Layering.IncludesFollowTheModules
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_includes.cmake)
add_test(NAME Layering.PlantedViolationsFail
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/layering/planted -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_includes.cmake)
set_tests_properties(Layering.PlantedViolationsFail PROPERTIES
                     PASS_REGULAR_EXPRESSION "dem/bad_wall.hpp includes \"coupling/feed_section.hpp\".*coupling/bad_driver.cpp includes \"app/config/case.hpp\"")
