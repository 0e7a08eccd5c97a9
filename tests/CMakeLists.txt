# One unit-test executable per module (each links only what it tests), the DEM's physics
# acceptance tests, and the integration tests. Every test asserts a number that would be wrong if
# the physics were.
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
# unit/: one module each, from typed inputs (no case files, no program runs). integration/:
# whole cases (a TOML case read into a scene, or the feedzone program run on one), and the
# binary's promises (folders, locks, signals, refusals, the case fuzzer). physics/: the DEM's
# acceptance tests. Files are named test_<idea>.cpp.
fz_test_exe(fz_dem_unit_tests unit/dem fz_dem)
fz_test_exe(fz_plug_unit_tests unit/plug fz_plug)
fz_test_exe(fz_coupling_unit_tests unit/coupling fz_coupling)
fz_test_exe(fz_app_unit_tests unit/app fz_app)
fz_test_exe(fz_physics_tests physics fz_dem)
# The integration tests run build/feedzone: building them builds it, and a missing binary fails.
fz_test_exe(fz_integration_tests integration fz_app)
add_dependencies(fz_integration_tests feedzone)
# The layering (dem/, plug/ <- coupling/ <- app/) read from the include lines; the planted tree's
# two violations must make the same check fail.
add_test(NAME Layering.IncludesFollowTheModules
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_includes.cmake)
add_test(NAME Layering.PlantedViolationsFail
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/layering/planted -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_includes.cmake)
set_tests_properties(Layering.PlantedViolationsFail PROPERTIES
                     PASS_REGULAR_EXPRESSION "dem/bad_wall.hpp includes \"coupling/feed_section.hpp\".*coupling/bad_driver.cpp includes \"app/config/case.hpp\"")
# The report and study scripts (scripts/*.py) are run by hand on long studies, not by ctest: at
# least each must compile, so that a report is not found broken only when its study has finished.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  file(GLOB fz_scripts CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scripts/*.py)
  add_test(NAME Scripts.EveryPythonScriptCompiles
           COMMAND ${Python3_EXECUTABLE} -c
                   "import sys; [compile(open(f, encoding='utf-8').read(), f, 'exec') for f in sys.argv[1:]]"
                   ${fz_scripts})
endif()
