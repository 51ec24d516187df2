# Install rules for the header-only library and its CMake package.
#
# Included at the end of the top-level CMakeLists.txt. Installs:
#   <prefix>/include/interphase/interphase.hpp            umbrella header
#   <prefix>/include/interphase/{core,kernels}/**/*.hpp   headers, layout kept
#   <prefix>/lib/cmake/interphase/                        interphaseConfig.cmake,
#                                                          ...ConfigVersion.cmake,
#                                                          interphaseTargets.cmake
# The command-line program installs itself (tools/CMakeLists.txt) into <prefix>/bin.
#
# Consumers: find_package(interphase CONFIG REQUIRED)
#            target_link_libraries(app PRIVATE interphase::interphase)

# A project that pulls interphase in with add_subdirectory() usually does not
# want our headers in its own install tree, so the rules default to on only
# when interphase is the top-level project. A parent that re-exports targets
# linking interphase::interphase can set INTERPHASE_INSTALL=ON.
option(INTERPHASE_INSTALL "Generate install rules for the interphase headers and CMake package"
       ${INTERPHASE_TOP_LEVEL})

if(NOT INTERPHASE_INSTALL)
  return()
endif()

include(CMakePackageConfigHelpers)

# The source root is one level above this file; do not rely on PROJECT_SOURCE_DIR
# in case someone includes this file after another project() call.
get_filename_component(_ip_root "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
set(_ip_include_dest "${CMAKE_INSTALL_INCLUDEDIR}/interphase")
set(_ip_cmake_dest "${CMAKE_INSTALL_LIBDIR}/cmake/interphase")

# Umbrella header. Installed unconditionally (not OPTIONAL): a package without
# <interphase/interphase.hpp> breaks the embedding contract, so a missing file
# must fail the install loudly rather than produce a half package.
install(FILES "${_ip_root}/interphase.hpp"
        DESTINATION "${_ip_include_dest}"
        COMPONENT interphase_headers)

# Every header under core/ and kernels/, folder layout preserved. The trailing
# slash-less directory name keeps the folder itself (core/engine/world.hpp ->
# include/interphase/core/engine/world.hpp).
install(DIRECTORY "${_ip_root}/core" "${_ip_root}/kernels"
        DESTINATION "${_ip_include_dest}"
        COMPONENT interphase_headers
        FILES_MATCHING PATTERN "*.hpp")

# The INTERFACE target itself; its install-side include directory is
# ${CMAKE_INSTALL_INCLUDEDIR} (set by the top-level CMakeLists.txt), so
# <interphase/...> resolves under <prefix>/include.
install(TARGETS interphase EXPORT interphaseTargets)

install(EXPORT interphaseTargets
        NAMESPACE interphase::
        FILE interphaseTargets.cmake
        DESTINATION "${_ip_cmake_dest}"
        COMPONENT interphase_headers)

configure_package_config_file(
  "${CMAKE_CURRENT_LIST_DIR}/interphaseConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/cmake/interphaseConfig.cmake"
  INSTALL_DESTINATION "${_ip_cmake_dest}")

# Header-only: the same package serves any architecture. SameMinorVersion
# because the 0.x API may change between minor versions.
write_basic_package_version_file(
  "${PROJECT_BINARY_DIR}/cmake/interphaseConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}"
  COMPATIBILITY SameMinorVersion
  ARCH_INDEPENDENT)

install(FILES
          "${PROJECT_BINARY_DIR}/cmake/interphaseConfig.cmake"
          "${PROJECT_BINARY_DIR}/cmake/interphaseConfigVersion.cmake"
        DESTINATION "${_ip_cmake_dest}"
        COMPONENT interphase_headers)

# The licence travels with every copy of the headers.
install(FILES "${_ip_root}/LICENSE"
        DESTINATION "${CMAKE_INSTALL_DOCDIR}"
        COMPONENT interphase_headers)

unset(_ip_root)
unset(_ip_include_dest)
unset(_ip_cmake_dest)
