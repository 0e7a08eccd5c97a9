# feedzone: DEM of the loose pellets in an extruder's first turns, a Darnell–Mol plug model
# downstream, and the coupling that finds the transition between them.
cmake_minimum_required(VERSION 3.25)
project(feedzone VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FZ_WERROR "Treat warnings as errors" OFF)
option(FZ_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(FZ_NATIVE "Tune for this machine's CPU (-march=native)" OFF)

# A missing dependency is a configure error that names the Debian package to install.
macro(fz_require pkg target debian)
  find_package(${pkg} ${ARGN} QUIET)
  if(NOT TARGET ${target})
    message(FATAL_ERROR "feedzone needs ${pkg} (CMake target ${target}). "
                        "On Debian 12: apt-get install ${debian}   (or run scripts/setup.sh)")
  endif()
endmacro()

fz_require(Eigen3 Eigen3::Eigen libeigen3-dev 3.4 NO_MODULE)
fz_require(SUNDIALS SUNDIALS::cvode libsundials-dev)
fz_require(GSL GSL::gsl libgsl-dev)
fz_require(HDF5 hdf5::hdf5 libhdf5-dev COMPONENTS C)
fz_require(GTest GTest::gtest libgtest-dev)
fz_require(tomlplusplus tomlplusplus::tomlplusplus libtomlplusplus-dev)
fz_require(CLI11 CLI11::CLI11 libcli11-dev)
fz_require(fmt fmt::fmt libfmt-dev)
fz_require(nlohmann_json nlohmann_json::nlohmann_json nlohmann-json3-dev)
fz_require(OpenMP OpenMP::OpenMP_CXX "libgomp1 (part of g++)")

add_compile_options(-Wall -Wextra)
# sqrt and friends as single instructions: nothing in feedzone reads errno after a math call.
add_compile_options(-fno-math-errno)
if(FZ_WERROR)
  add_compile_options(-Werror)
endif()
if(FZ_NATIVE)
  add_compile_options(-march=native)
endif()
if(FZ_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# The repository root is the include root: #include "dem/walls/plane.hpp".
include_directories(${PROJECT_SOURCE_DIR})
configure_file(app/version.hpp.in ${PROJECT_BINARY_DIR}/generated/app/version.hpp @ONLY)

add_subdirectory(dem)
add_subdirectory(plug)
add_subdirectory(coupling)
add_subdirectory(app)

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
