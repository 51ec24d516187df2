# The `interphase` command line: a static library (so that tests can call it in-process) and
# the program built from it.
find_package(tomlplusplus REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# The scene files' schemas (tools/scene), one translation unit per scene kind: a library of
# its own, which needs toml++ but not CLI11 or nlohmann-json, for the benchmarks as well.
add_library(interphase_scene_files STATIC
  scene/scene_loader.cpp
  scene/generic_scene_schema.cpp
  scene/interface_shear_schema.cpp
  scene/scene_overrides.cpp
)
target_include_directories(interphase_scene_files PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/scene")
target_link_libraries(interphase_scene_files
  PUBLIC
    interphase::interphase
    tomlplusplus::tomlplusplus
  PRIVATE
    interphase_project_flags)

set(INTERPHASE_CLI_SOURCES
  cli/scene_reference.cpp
  cli/cli.cpp
  cli/run_scene.cpp
  cli/run_interface_shear.cpp
  cli/figures.cpp
  cli/orient_command.cpp
  cli/fields_command.cpp
  cli/strain_command.cpp
  cli/bands_command.cpp
  cli/band_outputs.cpp
  cli/sweep_file.cpp
  cli/sweep_tables.cpp
  cli/reproduction_report.cpp
  cli/sweep_command.cpp
)

add_library(interphase_cli STATIC ${INTERPHASE_CLI_SOURCES})
# Runs draw their figures with the scripts of tools/plot: installed beside the program, or
# from this source tree for the build tree's program.
set_source_files_properties(cli/figures.cpp PROPERTIES
  COMPILE_DEFINITIONS "INTERPHASE_SOURCE_PLOT_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/plot\"")
target_include_directories(interphase_cli PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/cli")
target_link_libraries(interphase_cli
  PUBLIC
    interphase_scene_files
    interphase::interphase
    tomlplusplus::tomlplusplus
    CLI11::CLI11
    nlohmann_json::nlohmann_json
  PRIVATE
    interphase_project_flags)

add_executable(interphase_exe cli/main.cpp)
set_target_properties(interphase_exe PROPERTIES
  OUTPUT_NAME interphase
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(interphase_exe PRIVATE interphase_cli interphase_project_flags)

install(TARGETS interphase_exe RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES plot/interface_shear.py plot/particles.py plot/strain_map.py plot/bands.py plot/sweep.py plot/reproduction.py DESTINATION ${CMAKE_INSTALL_DATADIR}/interphase/plot)
