find_package(benchmark 1.7 REQUIRED)

add_executable(bench_engine bench_engine.cpp)
target_link_libraries(bench_engine PRIVATE interphase::interphase interphase_project_flags benchmark::benchmark)

add_executable(bench_strain bench_strain.cpp)
target_link_libraries(bench_strain PRIVATE interphase::interphase interphase_project_flags benchmark::benchmark)

# Thread scaling of a scene file, one thread count taking turns with another (needs the scene
# files' library, tools/scene; CLI11 and nlohmann-json for its own options and JSON line).
if(TARGET interphase_scene_files)
  find_package(CLI11 CONFIG REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  add_executable(bench_scene_threads scene_threads.cpp)
  target_link_libraries(bench_scene_threads PRIVATE interphase_scene_files interphase_project_flags CLI11::CLI11
                                                    nlohmann_json::nlohmann_json)
endif()
if(TARGET bench_scene_threads AND INTERPHASE_BUILD_TESTS)
  # Smoke tests (no timing asserted): it runs a generic scene and prints its JSON line (each
  # configuration's row, the copies in lockstep last but the line's crossing between two CPUs,
  # which needs two), and it refuses an interface shear scene with a message.
  add_test(NAME bench_scene_threads_smoke
           COMMAND bench_scene_threads "${PROJECT_SOURCE_DIR}/tools/scenes/settling.toml" --steps 20 --chunk 10)
  set_tests_properties(bench_scene_threads_smoke PROPERTIES
    PASS_REGULAR_EXPRESSION "\"efficiency\":[0-9.e+-]+,(\"of_all_cpus_busy\":[0-9.e+-]+,\"of_lockstep_copies\":[0-9.e+-]+,)?\"particle_steps_per_second\":[0-9.e+-]+,\"speedup_fastest_cpu\":[^}]*},{\"all_cpus_busy\":true,\"particle_steps_per_second\":[0-9.e+-]+,[^}]*},{\"all_cpus_busy\":true,\"lockstep\":true,\"of_all_cpus_busy\":[0-9.e+-]+,\"particle_steps_per_second\":[0-9.e+-]+[^}]*},{\"cpus\":\\[[0-9]+,[0-9]+\\],\"line_transfer_ns\":\\[[0-9.e+-]+,[0-9.e+-]+\\]}]")
  add_test(NAME bench_scene_threads_refuses_shear
           COMMAND bench_scene_threads "${PROJECT_SOURCE_DIR}/tools/scenes/demo.toml")
  set_tests_properties(bench_scene_threads_refuses_shear PROPERTIES
    PASS_REGULAR_EXPRESSION "demo.toml: an interface shear scene prepares its sample first")
endif()
