add_executable(test_cli test_cli.cpp)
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
