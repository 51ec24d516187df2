find_package(benchmark 1.7 REQUIRED)

add_executable(bench_engine bench_engine.cpp)
target_link_libraries(bench_engine PRIVATE interphase::interphase interphase_project_flags benchmark::benchmark)

add_executable(bench_strain bench_strain.cpp)
target_link_libraries(bench_strain PRIVATE interphase::interphase interphase_project_flags benchmark::benchmark)

# Thread scaling of a scene file, one thread count taking turns with another (needs the
# command line's scene loader).
if(TARGET interphase_cli)
  add_executable(bench_scene_threads scene_threads.cpp)
  target_link_libraries(bench_scene_threads PRIVATE interphase_cli interphase_project_flags)
endif()
