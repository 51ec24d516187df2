add_executable(test_unit test_contact.cpp test_engine.cpp test_scene.cpp test_orientation.cpp test_strain.cpp test_bands.cpp)
target_link_libraries(test_unit PRIVATE interphase::interphase interphase_project_flags Catch2::Catch2WithMain)
# Long tests ([slow]) run apart, so the sanitizer stage can leave them out.
add_test(NAME unit COMMAND test_unit "~[slow]")
add_test(NAME unit_slow COMMAND test_unit "[slow]")
set_tests_properties(unit PROPERTIES LABELS "unit")
set_tests_properties(unit_slow PROPERTIES LABELS "unit;slow")
# Under ThreadSanitizer (the tsan preset) the tests that run the OpenMP regions on two threads
# also run on their own: the whole suite takes minutes there, and the rest stays mostly below
# parallel_threshold, single-threaded.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=thread")
  add_test(NAME unit_omp COMMAND test_unit "[omp],[strain]")
  set_tests_properties(unit_omp PROPERTIES LABELS "unit;omp")
endif()
