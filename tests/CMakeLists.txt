find_package(Catch2 2.13 REQUIRED)

add_subdirectory(unit)
add_subdirectory(cli)
add_subdirectory(packaging)
add_subdirectory(vtk)

# Every C++ file as clang-format-14 writes it with .clang-format (skipped without clang-format-14).
add_test(NAME format COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/format/check_format.sh" "${PROJECT_SOURCE_DIR}")
set_tests_properties(format PROPERTIES LABELS "format" SKIP_RETURN_CODE 77)

# Every relative link of README.md and docs/ leads to a file of the tree (and a heading in it).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME docs_links COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/docs/check_links.py" "${PROJECT_SOURCE_DIR}")
  set_tests_properties(docs_links PROPERTIES LABELS "format")
endif()

# The Slurm job array that `interphase sweep --emit slurm` writes, run on a single-node Slurm
# started by the script (skipped without root or slurm-wlm).
add_test(NAME slurm_sweep COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/slurm/run_emitted_sweep.sh" "$<TARGET_FILE:interphase_exe>")
set_tests_properties(slurm_sweep PROPERTIES LABELS "slow;slurm" SKIP_RETURN_CODE 77 TIMEOUT 600)
# Fuzzing needs Clang's libFuzzer: the clang preset builds and runs the targets.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_subdirectory(fuzz)
endif()
