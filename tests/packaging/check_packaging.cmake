# Driver for the packaging tests; run as `cmake -DPKG_MODE=... -P check_packaging.cmake`.
#
# PKG_MODE=find_package      install PKG_PROJECT_BINARY_DIR into PKG_PREFIX, check
#                            the installed layout, then build and run the consumer
#                            with find_package(interphase) from that prefix.
# PKG_MODE=add_subdirectory  build and run the consumer with
#                            add_subdirectory(PKG_INTERPHASE_SOURCE).
#
# Every step captures its output and stops with FATAL_ERROR (non-zero exit, so
# CTest reports a failure) showing that output, so a broken package is visible
# in the CTest log without rerunning anything by hand.

cmake_minimum_required(VERSION 3.20)

foreach(_var PKG_MODE PKG_GENERATOR PKG_CXX_COMPILER PKG_CONSUMER_SOURCE PKG_WORK_DIR)
  if(NOT DEFINED ${_var} OR "${${_var}}" STREQUAL "")
    message(FATAL_ERROR "check_packaging.cmake: ${_var} is not set")
  endif()
endforeach()

# Run one command; on failure print everything it said and stop.
function(pkg_run step)
  execute_process(COMMAND ${ARGN}
    RESULT_VARIABLE _rc
    OUTPUT_VARIABLE _out
    ERROR_VARIABLE _out)   # same variable: stdout and stderr interleaved
  if(NOT _rc EQUAL 0)
    string(REPLACE ";" " " _cmd "${ARGN}")
    # NOTICE prints the captured text verbatim; FATAL_ERROR would re-wrap it.
    message(NOTICE "---- output of '${step}' ----\n${_out}\n---- end of output ----")
    message(FATAL_ERROR
      "packaging test step '${step}' failed (exit ${_rc}); its output is above.\n"
      "command: ${_cmd}")
  endif()
  set(PKG_LAST_OUTPUT "${_out}" PARENT_SCOPE)
  message(STATUS "ok: ${step}")
endfunction()

# Stop with a message, printing the related captured output verbatim first.
function(pkg_fail what output)
  message(NOTICE "---- related output ----\n${output}\n---- end of output ----")
  message(FATAL_ERROR "${what}")
endfunction()

# Build type for the consumer: the parent's configuration, Release if none.
set(_config "${PKG_BUILD_CONFIG}")
if(_config STREQUAL "")
  set(_config Release)
endif()

# Start from nothing each time so a stale cache or old install cannot hide a bug.
file(REMOVE_RECURSE "${PKG_WORK_DIR}")
file(MAKE_DIRECTORY "${PKG_WORK_DIR}")
set(_consumer_build "${PKG_WORK_DIR}/consumer-build")

# Configure arguments shared by both modes: the parent's toolchain.
set(_configure_args
  -S "${PKG_CONSUMER_SOURCE}"
  -B "${_consumer_build}"
  -G "${PKG_GENERATOR}"
  "-DCMAKE_CXX_COMPILER=${PKG_CXX_COMPILER}"
  "-DCMAKE_CXX_FLAGS=${PKG_CXX_FLAGS}"
  "-DCMAKE_BUILD_TYPE=${_config}"
  # Only the prefix we name may answer find_package(interphase): no user or
  # system package registry left over from some other install.
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
  -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)
if(NOT "${PKG_MAKE_PROGRAM}" STREQUAL "")
  list(APPEND _configure_args "-DCMAKE_MAKE_PROGRAM=${PKG_MAKE_PROGRAM}")
endif()
if(NOT "${PKG_EIGEN3_DIR}" STREQUAL "" AND NOT PKG_EIGEN3_DIR MATCHES "NOTFOUND$")
  list(APPEND _configure_args "-DEigen3_DIR=${PKG_EIGEN3_DIR}")
endif()
if(NOT "${PKG_EXPECTED_VERSION}" STREQUAL "")
  list(APPEND _configure_args "-DINTERPHASE_EXPECTED_VERSION=${PKG_EXPECTED_VERSION}")
endif()

if(PKG_MODE STREQUAL "find_package")
  foreach(_var PKG_PROJECT_BINARY_DIR PKG_PREFIX)
    if("${${_var}}" STREQUAL "")
      message(FATAL_ERROR "check_packaging.cmake: ${_var} is not set")
    endif()
  endforeach()

  # 1. Install the tree that was already built (ctest runs after the build).
  set(_install_args --install "${PKG_PROJECT_BINARY_DIR}" --prefix "${PKG_PREFIX}")
  if(NOT PKG_BUILD_CONFIG STREQUAL "")
    list(APPEND _install_args --config "${PKG_BUILD_CONFIG}")
  endif()
  pkg_run("cmake --install" "${CMAKE_COMMAND}" ${_install_args})

  # 2. The installed layout the contract promises.
  foreach(_file
      include/interphase/interphase.hpp
      include/interphase/core/version.hpp)
    if(NOT EXISTS "${PKG_PREFIX}/${_file}")
      pkg_fail("installed package lacks ${_file} under ${PKG_PREFIX}" "${PKG_LAST_OUTPUT}")
    endif()
  endforeach()
  file(GLOB _config_files "${PKG_PREFIX}/*/cmake/interphase/interphaseConfig.cmake"
                          "${PKG_PREFIX}/*/*/cmake/interphase/interphaseConfig.cmake")
  if(NOT _config_files)
    message(FATAL_ERROR "no lib*/cmake/interphase/interphaseConfig.cmake under ${PKG_PREFIX}")
  endif()
  if(PKG_CHECK_EXE)
    set(_exe "${PKG_PREFIX}/bin/interphase")
    if(NOT EXISTS "${_exe}")
      pkg_fail("installed package lacks bin/interphase under ${PKG_PREFIX}" "${PKG_LAST_OUTPUT}")
    endif()
    pkg_run("bin/interphase --version" "${_exe}" --version)
    message(STATUS "bin/interphase --version: ${PKG_LAST_OUTPUT}")
  endif()
  if(NOT "${PKG_PYTHON}" STREQUAL "")
    # The Python package from the prefix alone: import it and step a scene of the source tree.
    set(_site "${PKG_PREFIX}/lib/python3/dist-packages")
    if(NOT EXISTS "${_site}/interphase/__init__.py")
      pkg_fail("installed package lacks lib/python3/dist-packages/interphase under ${PKG_PREFIX}" "")
    endif()
    pkg_run("import interphase from the prefix" "${CMAKE_COMMAND}" -E env "PYTHONPATH=${_site}"
            PYTHONDONTWRITEBYTECODE=1 "${PKG_PYTHON}" "${PKG_SOURCE_DIR}/tests/packaging/check_python_package.py"
            "${PKG_SOURCE_DIR}/tools/scenes/settling.toml")
    if(NOT PKG_LAST_OUTPUT MATCHES "^${PKG_PREFIX}/lib/python3/dist-packages/interphase/__init__.py ")
      pkg_fail("interphase was imported from elsewhere than ${_site}" "${PKG_LAST_OUTPUT}")
    endif()
    message(STATUS "python3 -c 'import interphase': ${PKG_LAST_OUTPUT}")
  endif()

  # 3. Configure the consumer against the prefix, and prove it used the
  # installed config file, not the source or build tree.
  pkg_run("configure consumer (find_package)" "${CMAKE_COMMAND}" ${_configure_args}
    -DUSE_SUBDIRECTORY=OFF
    "-DCMAKE_PREFIX_PATH=${PKG_PREFIX}")
  set(_configure_output "${PKG_LAST_OUTPUT}")
  string(REGEX MATCH "interphase_DIR=[^\n]*" _dir_line "${_configure_output}")
  message(STATUS "${_dir_line}")
  file(REAL_PATH "${PKG_PREFIX}" _prefix_real)
  string(REGEX REPLACE "^interphase_DIR=" "" _found_dir "${_dir_line}")
  if(_found_dir STREQUAL "")
    pkg_fail("consumer did not report interphase_DIR" "${_configure_output}")
  endif()
  file(REAL_PATH "${_found_dir}" _found_real)
  string(FIND "${_found_real}/" "${_prefix_real}/" _at)
  if(NOT _at EQUAL 0)
    pkg_fail("find_package(interphase) used ${_found_dir}, not the install under ${PKG_PREFIX}"
             "${_configure_output}")
  endif()

elseif(PKG_MODE STREQUAL "add_subdirectory")
  if("${PKG_INTERPHASE_SOURCE}" STREQUAL "")
    message(FATAL_ERROR "check_packaging.cmake: PKG_INTERPHASE_SOURCE is not set")
  endif()
  pkg_run("configure consumer (add_subdirectory)" "${CMAKE_COMMAND}" ${_configure_args}
    -DUSE_SUBDIRECTORY=ON
    "-DINTERPHASE_SOURCE=${PKG_INTERPHASE_SOURCE}")
  # Not top level, so interphase must not have pulled in its own programs.
  if(EXISTS "${_consumer_build}/interphase-build/tools"
     OR EXISTS "${_consumer_build}/interphase-build/tests"
     OR EXISTS "${_consumer_build}/interphase-build/bench")
    message(FATAL_ERROR "add_subdirectory(interphase) configured its tools/tests/bench; "
                        "they should be off when interphase is not the top-level project")
  endif()

else()
  message(FATAL_ERROR "check_packaging.cmake: unknown PKG_MODE '${PKG_MODE}'")
endif()

# 4. Build and run the consumer.
pkg_run("build consumer" "${CMAKE_COMMAND}" --build "${_consumer_build}" --config "${_config}")
set(_app "${_consumer_build}/app")
if(NOT EXISTS "${_app}")
  set(_app "${_consumer_build}/${_config}/app")   # multi-config generators
endif()
pkg_run("run consumer" "${_app}")
string(STRIP "${PKG_LAST_OUTPUT}" _app_out)
message(STATUS "consumer says: ${_app_out}")
if(NOT "${PKG_EXPECTED_VERSION}" STREQUAL "")
  string(FIND "${_app_out}" "${PKG_EXPECTED_VERSION}" _at)   # literal, not a regex
  if(_at EQUAL -1)
    message(FATAL_ERROR "consumer printed '${_app_out}', expected version ${PKG_EXPECTED_VERSION}")
  endif()
endif()
message(STATUS "packaging test ${PKG_MODE}: passed")
