# The Python package `interphase` (pybind11): the compiled module _interphase beside the pure
# Python files, in the build tree's python/interphase/ (importable with PYTHONPATH=build/python)
# and installed under <prefix>/lib/python3/dist-packages/interphase/, for the interpreter the
# top-level CMakeLists.txt chooses (Debian's, where it exists).
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)

set(_ip_package "${PROJECT_BINARY_DIR}/python/interphase")
# NO_EXTRAS: no link-time optimisation (minutes of a 2-core build for no measured gain here).
pybind11_add_module(_interphase MODULE NO_EXTRAS module.cpp engine_bindings.cpp)
set_target_properties(_interphase PROPERTIES CXX_VISIBILITY_PRESET hidden)
# The command line's library runs scenes and band analyses for interphase.run and .bands, so
# both give what `interphase run` and `interphase bands` give; linked into a shared module, it
# and the scene files' library are compiled position-independent.
set_target_properties(interphase_cli interphase_scene_files PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(_interphase PRIVATE interphase_cli interphase::interphase interphase_project_flags)
set_target_properties(_interphase PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${_ip_package}")

set(_ip_python_files __init__.py __init__.pyi py.typed)
foreach(f IN LISTS _ip_python_files)
  configure_file("interphase/${f}" "${_ip_package}/${f}" COPYONLY)
endforeach()

set(INTERPHASE_PYTHON_INSTALL_DIR "lib/python3/dist-packages/interphase"
    CACHE STRING "Where `cmake --install` puts the Python package")
install(TARGETS _interphase LIBRARY DESTINATION "${INTERPHASE_PYTHON_INSTALL_DIR}")
list(TRANSFORM _ip_python_files PREPEND "interphase/")
install(FILES ${_ip_python_files} DESTINATION "${INTERPHASE_PYTHON_INSTALL_DIR}")

if(INTERPHASE_BUILD_TESTS)
  add_test(NAME python COMMAND "${Python_EXECUTABLE}" -m pytest -q -p no:cacheprovider
                               "${PROJECT_SOURCE_DIR}/tests/python")
  set_tests_properties(
    python PROPERTIES ENVIRONMENT
                      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;INTERPHASE_PROGRAM=$<TARGET_FILE:interphase_exe>"
                      LABELS "python")
endif()
