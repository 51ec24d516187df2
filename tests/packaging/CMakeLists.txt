# Packaging tests: does the installed CMake package, and does add_subdirectory,
# give a consumer a working interphase::interphase? Both run a small consumer
# project (consumer/) through a separate CMake configure + build + run, driven
# by check_packaging.cmake (cmake -P), so a failure shows the captured output.
#
# Labelled "packaging" so the sanitizer run can skip them (ctest -LE packaging):
# they test the build system, not the code, and only add rebuild time there.

get_filename_component(_ip_repo_root "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)

# The parent's toolchain and flags, handed to the consumer so it is built the
# same way as the project (same generator, same compiler).
set(_ip_pkg_common
  -DPKG_GENERATOR=${CMAKE_GENERATOR}
  -DPKG_MAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
  -DPKG_CXX_COMPILER=${CMAKE_CXX_COMPILER}
  -DPKG_CXX_FLAGS=${CMAKE_CXX_FLAGS}
  -DPKG_BUILD_CONFIG=$<CONFIG>
  -DPKG_EXPECTED_VERSION=${PROJECT_VERSION}
  -DPKG_CONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
  -DPKG_EIGEN3_DIR=${Eigen3_DIR})

# (a) install the already-built tree into a scratch prefix, then find_package it.
# cmake/install.cmake (which defines the INTERPHASE_INSTALL option) is included
# after tests/, so unless the user set it already, use the default it will get.
if(DEFINED INTERPHASE_INSTALL)
  set(_ip_pkg_install ${INTERPHASE_INSTALL})
else()
  set(_ip_pkg_install ${INTERPHASE_TOP_LEVEL})
endif()
if(_ip_pkg_install)
  set(_ip_check_exe OFF)
  if(TARGET interphase_exe)
    set(_ip_check_exe ON)   # the command line is part of the package: check bin/interphase
  endif()
  set(_ip_check_python "")
  if(INTERPHASE_BUILD_PYTHON AND DEFINED Python_EXECUTABLE)
    set(_ip_check_python "${Python_EXECUTABLE}")  # and the Python package: import it from the prefix
  endif()
  add_test(NAME packaging_find_package
    COMMAND ${CMAKE_COMMAND}
      -DPKG_MODE=find_package
      ${_ip_pkg_common}
      -DPKG_PROJECT_BINARY_DIR=${PROJECT_BINARY_DIR}
      -DPKG_PREFIX=${CMAKE_CURRENT_BINARY_DIR}/find_package/prefix
      -DPKG_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/find_package
      -DPKG_CHECK_EXE=${_ip_check_exe}
      -DPKG_PYTHON=${_ip_check_python}
      -DPKG_SOURCE_DIR=${_ip_repo_root}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/check_packaging.cmake)
  set_tests_properties(packaging_find_package PROPERTIES LABELS packaging TIMEOUT 1200)
endif()

# (b) pull the source tree in with add_subdirectory().
add_test(NAME packaging_add_subdirectory
  COMMAND ${CMAKE_COMMAND}
    -DPKG_MODE=add_subdirectory
    ${_ip_pkg_common}
    -DPKG_INTERPHASE_SOURCE=${_ip_repo_root}
    -DPKG_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/add_subdirectory
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_packaging.cmake)
set_tests_properties(packaging_add_subdirectory PROPERTIES LABELS packaging TIMEOUT 1200)
