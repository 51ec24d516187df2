# libFuzzer targets for the readers of outside input: the scene loader, the snapshot CSV reader
# and the LAMMPS dump reader, built with Clang (-fsanitize=fuzzer,address,undefined). Each
# runs for INTERPHASE_FUZZ_SECONDS from the seed corpus in corpus/<target>/ (new inputs go to
# the build tree), then over every file in regressions/<target>/ (inputs that once failed).
set(INTERPHASE_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs under ctest")
set(_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

function(interphase_fuzz_target name corpus)
  add_executable(fuzz_${name} fuzz_${name}.cpp ${ARGN})
  target_compile_options(fuzz_${name} PRIVATE ${_fuzz_flags})
  target_link_options(fuzz_${name} PRIVATE ${_fuzz_flags})
  target_link_libraries(fuzz_${name} PRIVATE interphase::interphase interphase_project_flags)
  set(_work "${CMAKE_CURRENT_BINARY_DIR}/corpus-${name}")
  file(MAKE_DIRECTORY "${_work}")
  add_test(NAME fuzz_${name}
           COMMAND fuzz_${name} -max_total_time=${INTERPHASE_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=4096
                   -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/crash-${name}- "${_work}" "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus}")
  set_tests_properties(fuzz_${name} PROPERTIES LABELS "fuzz")
  file(GLOB _regressions "${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}/*")
  if(_regressions)
    add_test(NAME fuzz_${name}_regressions COMMAND fuzz_${name} ${_regressions})
    set_tests_properties(fuzz_${name}_regressions PROPERTIES LABELS "fuzz")
  endif()
endfunction()

# The scene library's sources (tools/scene) are compiled into the target rather than linked
# from interphase_scene_files, so that they carry the fuzzer's instrumentation.
find_package(tomlplusplus REQUIRED)
set(_scene "${PROJECT_SOURCE_DIR}/tools/scene")
interphase_fuzz_target(scene scene "${_scene}/scene_loader.cpp" "${_scene}/generic_scene_schema.cpp"
                       "${_scene}/interface_shear_schema.cpp" "${_scene}/scene_overrides.cpp")
target_include_directories(fuzz_scene PRIVATE "${_scene}")
target_link_libraries(fuzz_scene PRIVATE tomlplusplus::tomlplusplus)
interphase_fuzz_target(snapshot snapshot)
interphase_fuzz_target(lammps lammps)
