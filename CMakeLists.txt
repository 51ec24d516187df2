cmake_minimum_required(VERSION 3.20)

# The version lives in core/version.hpp alone; read it from there.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/core/version.hpp" _ip_version_lines
     REGEX "#define INTERPHASE_VERSION_(MAJOR|MINOR|PATCH) ")
foreach(_line IN LISTS _ip_version_lines)
  string(REGEX MATCH "INTERPHASE_VERSION_([A-Z]+) ([0-9]+)" _m "${_line}")
  set(_ip_${CMAKE_MATCH_1} ${CMAKE_MATCH_2})
endforeach()

project(interphase
  VERSION ${_ip_MAJOR}.${_ip_MINOR}.${_ip_PATCH}
  DESCRIPTION "Header-only 2D DEM engine for the direct interface shear test and its shear bands"
  LANGUAGES CXX)

include(GNUInstallDirs)

set(INTERPHASE_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(INTERPHASE_TOP_LEVEL ON)
endif()

option(INTERPHASE_BUILD_TOOLS "Build the interphase command-line program" ${INTERPHASE_TOP_LEVEL})
option(INTERPHASE_BUILD_TESTS "Build the Catch2 tests" ${INTERPHASE_TOP_LEVEL})
option(INTERPHASE_BUILD_BENCH "Build the Google Benchmark suites" ${INTERPHASE_TOP_LEVEL})
option(INTERPHASE_BUILD_PYTHON "Build the Python package (pybind11)" ${INTERPHASE_TOP_LEVEL})
option(INTERPHASE_NATIVE "Compile this project's own programs for the build machine's CPU (-march=native)" OFF)
option(INTERPHASE_WERROR "Treat warnings in this project's own code as errors" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
if(INTERPHASE_BUILD_PYTHON AND NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  # Debian's pybind11 and numpy belong to /usr/bin/python3; a pyenv or virtual environment's
  # python3 first on the PATH has neither. The Python package and its packaging test use it.
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(OpenMP REQUIRED COMPONENTS CXX)

# ---------------------------------------------------------------------------
# The header-only library. Headers live in core/ and kernels/ and are included
# as <interphase/...>; in the build tree a link include/interphase -> source
# root provides that prefix, the install copies the headers under it.
# ---------------------------------------------------------------------------
set(_ip_build_include "${PROJECT_BINARY_DIR}/include")
file(MAKE_DIRECTORY "${_ip_build_include}")
if(NOT EXISTS "${_ip_build_include}/interphase")
  file(CREATE_LINK "${PROJECT_SOURCE_DIR}" "${_ip_build_include}/interphase" SYMBOLIC)
endif()

add_library(interphase INTERFACE)
add_library(interphase::interphase ALIAS interphase)
target_compile_features(interphase INTERFACE cxx_std_20)
target_include_directories(interphase INTERFACE
  $<BUILD_INTERFACE:${_ip_build_include}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(interphase INTERFACE Eigen3::Eigen OpenMP::OpenMP_CXX)
# The contact kernels vectorise only if sqrt need not set errno and if a conversion between
# float and double may be computed for a lane that does not use it (GCC will not if-convert an
# operation that "could trap" under the default -ftrapping-math; the float kernel of
# MixedPrecision then runs scalar). These are the two code-generation flags the library passes
# on to its users (no -O, no -march): neither changes a computed value; C++ code does not read
# errno after <cmath> calls, and nothing here unmasks floating-point traps. Without them the
# kernel loops stay scalar.
target_compile_options(interphase INTERFACE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno -fno-trapping-math>)

# Flags for this project's own targets only; never forced on consumers.
add_library(interphase_project_flags INTERFACE)
target_compile_options(interphase_project_flags INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)
if(INTERPHASE_NATIVE)
  target_compile_options(interphase_project_flags INTERFACE -march=native)
endif()
if(INTERPHASE_WERROR)
  target_compile_options(interphase_project_flags INTERFACE $<$<CXX_COMPILER_ID:GNU,Clang>:-Werror>)
endif()

if(INTERPHASE_BUILD_TOOLS OR INTERPHASE_BUILD_TESTS)
  add_subdirectory(tools)
endif()
if(INTERPHASE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(INTERPHASE_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(INTERPHASE_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(cmake/install.cmake)
