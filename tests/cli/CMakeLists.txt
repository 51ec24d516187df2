# One file per command (cli_support.hpp holds what they share), compiled as one translation unit:
# each includes the command-line library, and compiling them apart would take several times as
# long. So one file's own names must not clash with another's; -DCMAKE_UNITY_BUILD=OFF compiles
# them one by one, which checks that each includes what it uses.
add_executable(
  test_cli
  test_input.cpp
  test_run.cpp
  test_orient.cpp
  test_strain.cpp
  test_fields.cpp
  test_bands.cpp
  test_sweep.cpp
  test_report.cpp
  test_grains.cpp
  test_reference.cpp)
if(NOT DEFINED CMAKE_UNITY_BUILD)
  set_target_properties(test_cli PROPERTIES UNITY_BUILD ON)
endif()
set_target_properties(test_cli PROPERTIES UNITY_BUILD_BATCH_SIZE 0)
target_link_libraries(test_cli PRIVATE interphase_cli interphase_project_flags Catch2::Catch2WithMain)
# The sweep test runs its cases with the real program.
add_dependencies(test_cli interphase_exe)
target_compile_definitions(test_cli PRIVATE INTERPHASE_PROGRAM_PATH="$<TARGET_FILE:interphase_exe>"
                                           INTERPHASE_TINY_SHEAR="${CMAKE_CURRENT_SOURCE_DIR}/tiny-shear.toml"
                                           INTERPHASE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Long tests ([slow]) run apart, so the sanitizer stage can leave them out.
add_test(NAME cli COMMAND test_cli "~[slow]")
add_test(NAME cli_slow COMMAND test_cli "[slow]")
set_tests_properties(cli_slow PROPERTIES LABELS "slow")
