# The library's unit tests: one folder per room of the library, one file per concept, named after
# the header it tests (docs/developer/architecture.md names the rooms). support/ holds what the
# files share: test worlds, assemblies, impacts, units and the closeness matchers.
#
# Tags. Every test carries the tag of its room and those of the cross-cutting ones that apply:
#   [kernels]    kernels/: contact laws against analytic solutions, the pair kernel
#   [engine]     core/engine/: lists, walls, World's integration, energy, threads, checkpoints, precision
#   [scene]      core/scene/: rough surfaces, the interface shear box
#   [strain]     core/strain/: strain fields from two snapshots
#   [fields]     core/fields/: coarse-grained continuum fields of a snapshot and its contacts
#   [io]         core/io/: snapshot readers, strain grid writers
#   [analysis]   core/analysis/: shear bands, band orientation, stress peaks
#   [omp]        runs OpenMP regions on several threads and checks they agree with one thread
#   [simd]       checks every instruction set the kernels dispatch to against the others
#   [stability]  time step limits and extreme geometries (size ratios, crowded cells, corners)
#   [precision]  the precision policies (double, mixed, float) against each other
#   [slow]       long: run as unit_slow, left out by the sanitizer stage
# The tests of one file: test_unit -# "[#test_owner]".

set(test_unit_sources
    kernels/test_epsd_rolling.cpp
    kernels/test_hertz_normal.cpp
    kernels/test_mass_model.cpp
    kernels/test_mindlin_tangential.cpp
    kernels/test_pair_kernel.cpp
    kernels/test_viscous_damping.cpp
    engine/test_any_world.cpp
    engine/test_checkpoint.cpp
    engine/test_conservation.cpp
    engine/test_diagnostics.cpp
    engine/test_extreme_geometries.cpp
    engine/test_integration.cpp
    engine/test_load_balance.cpp
    engine/test_neighbour_list.cpp
    engine/test_neighbour_rebuild.cpp
    engine/test_precision.cpp
    engine/test_time_step.cpp
    engine/test_wall_contacts.cpp
    engine/test_world_threads.cpp
    scene/test_interface_shear.cpp
    scene/test_surface.cpp
    strain/test_dilation.cpp
    strain/test_field.cpp
    strain/test_finite_difference.cpp
    strain/test_mask.cpp
    strain/test_measure.cpp
    strain/test_nearest_method.cpp
    strain/test_osullivan_method.cpp
    strain/test_owner.cpp
    strain/test_spacing.cpp
    strain/test_strain_threads.cpp
    strain/test_tensor.cpp
    fields/test_continuum_fields.cpp
    io/test_contacts_csv.cpp
    io/test_grid_writer.cpp
    io/test_vtk_xml.cpp
    io/test_snapshot_reader.cpp
    analysis/test_band_orientation.cpp
    analysis/test_band_measures.cpp
    analysis/test_band_study.cpp
    analysis/test_ensemble_statistics.cpp
    analysis/test_field_bands.cpp
    analysis/test_method_sharpness.cpp
    analysis/test_shear_band.cpp
    analysis/test_stress_peak.cpp)

# The shared headers of support/ (#include "closeness.hpp"); they need Catch2, and all but
# closeness.hpp need the library.
add_library(interphase_test_support INTERFACE)
target_include_directories(interphase_test_support INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}/support")

add_executable(test_unit ${test_unit_sources})
target_link_libraries(test_unit PRIVATE interphase::interphase interphase_project_flags interphase_test_support
                                        Catch2::Catch2WithMain)
# Each folder compiles as one translation unit (a unity build by folder): every file includes
# the whole engine, and compiling each alone would take several times as long. So a file's own
# names (its anonymous namespace, its using-declarations) must not clash with those of another
# file in its folder; what files share goes to support/. A file outside the folders compiles
# alone. -DCMAKE_UNITY_BUILD=OFF compiles file by file, which checks that each includes what
# it uses.
if(NOT DEFINED CMAKE_UNITY_BUILD)
  set_target_properties(test_unit PROPERTIES UNITY_BUILD ON)
endif()
set_target_properties(test_unit PROPERTIES UNITY_BUILD_MODE GROUP)
foreach(source IN LISTS test_unit_sources)
  get_filename_component(folder "${source}" DIRECTORY)
  if(folder)
    set_source_files_properties("${source}" PROPERTIES UNITY_GROUP "${folder}")
  endif()
endforeach()

# Long tests ([slow]) run apart, so the sanitizer stage can leave them out.
add_test(NAME unit COMMAND test_unit "~[slow]")
add_test(NAME unit_slow COMMAND test_unit "[slow]")
set_tests_properties(unit PROPERTIES LABELS "unit")
set_tests_properties(unit_slow PROPERTIES LABELS "unit;slow")
# Under ThreadSanitizer (the tsan preset) the tests that run OpenMP regions on two threads also
# run on their own: the whole suite takes minutes there, and the rest stays mostly below
# parallel_threshold, single-threaded. Those are the [omp] tests and the rooms that compute
# strain fields, whose loops fork from a few thousand points on: strain, io and analysis.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=thread")
  add_test(NAME unit_omp COMMAND test_unit "[omp],[strain],[io],[analysis]")
  set_tests_properties(unit_omp PROPERTIES LABELS "unit;omp")
endif()
