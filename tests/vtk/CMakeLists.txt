# The files of core/io/vtk_xml.hpp as VTK itself reads them: write_vtk_samples writes a .vtp,
# a .vti, a strain grid .vti and a .pvd, and check_vtk_files.py opens them with VTK's XML
# readers and checks counts, dimensions and arrays. Debian's python3-vtk9 provides VTK for the
# system's /usr/bin/python3 only (not for a pyenv or virtual environment's python3), so the
# interpreter is looked for there first; the test is skipped (77) where none imports VTK.
add_executable(write_vtk_samples write_vtk_samples.cpp)
target_link_libraries(write_vtk_samples PRIVATE interphase::interphase interphase_project_flags)

find_program(INTERPHASE_VTK_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(INTERPHASE_VTK_PYTHON NAMES python3)
add_test(NAME vtk_readers
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/run_vtk_readers.sh" "$<TARGET_FILE:write_vtk_samples>"
                 "${INTERPHASE_VTK_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/check_vtk_files.py"
                 "${CMAKE_CURRENT_BINARY_DIR}/samples")
set_tests_properties(vtk_readers PROPERTIES LABELS "io" SKIP_RETURN_CODE 77)

# What a run writes: an interface shear run's fields grid, its ParaView frame and run.pvd.
add_test(NAME vtk_run_outputs
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/check_run_outputs.sh" "$<TARGET_FILE:interphase_exe>"
                 "${INTERPHASE_VTK_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/check_vtk_files.py"
                 "${PROJECT_SOURCE_DIR}/tests/cli/tiny-shear.toml" "${CMAKE_CURRENT_BINARY_DIR}/run")
set_tests_properties(vtk_run_outputs PROPERTIES LABELS "io" SKIP_RETURN_CODE 77)
