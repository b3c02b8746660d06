find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Test-only plugin libraries for the loader tests (never installed).
add_subdirectory(fixtures)
add_subdirectory(fuzz)

# The tests mirror the tree: kernel/, study/, plugins/<name>/ and properties/ (the property
# suite run over every bond model).
add_executable(pelletdem_tests
  test_main.cpp
  test_support.cpp
  kernel/test_momentum.cpp
  kernel/test_contact_scatter.cpp
  kernel/test_state_restore.cpp
  kernel/test_neighbor_list.cpp
  kernel/test_bond_creation.cpp
  kernel/test_domain.cpp
  kernel/test_spatial_order.cpp
  kernel/test_bond_loop.cpp
  kernel/test_balanced_split.cpp
  kernel/test_bond_load_sums.cpp
  kernel/test_plate_detection.cpp
  kernel/test_pair_geometry.cpp
  kernel/test_particle_screen.cpp
  kernel/test_kick_drift.cpp
  kernel/test_orientation.cpp
  study/test_schema_validation.cpp
  study/test_plugin_loading.cpp
  study/test_packing_csv.cpp
  study/test_lammps_data.cpp
  study/test_pellet_copies.cpp
  study/test_run_limits.cpp
  study/test_compression.cpp
  study/test_output_cadence.cpp
  study/test_stress_strain_plot.cpp
  study/test_vtp_encoding.cpp
  study/test_output_safety.cpp
  study/test_sweep.cpp
  study/test_thread_governor.cpp
  study/test_scenario_definition.cpp
  study/test_checkpoint.cpp
  study/test_combined_timestep.cpp
  study/test_fragments.cpp
  study/test_impact.cpp
  plugins/hertz_mindlin/test_hertz_mindlin.cpp
  plugins/hertz_mindlin/test_restitution.cpp
  plugins/hertz_mindlin/test_tangential.cpp
  plugins/hertz_mindlin/test_rolling.cpp
  plugins/hertz_mindlin/test_contact_timestep.cpp
  plugins/hertz_mindlin/test_pair_kernel.cpp
  plugins/hertz_mindlin/test_step_limit_kernel.cpp
  plugins/hertz_mindlin/test_wall_kernel.cpp
  plugins/timoshenko_beam/test_bond_elastic.cpp
  plugins/timoshenko_beam/test_bond_breakage.cpp
  plugins/timoshenko_beam/test_bond_dynamics.cpp
  plugins/timoshenko_beam/test_beam_kernel.cpp
  plugins/parallel_bond/test_parallel_bond.cpp
  plugins/cylinder_packing/test_cylinder_packing.cpp
  properties/test_bond_properties.cpp
  properties/test_golden_loads.cpp
  properties/test_contact_properties.cpp
  ${PROJECT_SOURCE_DIR}/plugins/bond/timoshenko_beam/beam_kernel.cpp
  ${PROJECT_SOURCE_DIR}/plugins/contact/hertz_mindlin/pair_kernel.cpp
  ${PROJECT_SOURCE_DIR}/plugins/contact/hertz_mindlin/step_limit_kernel.cpp
  ${PROJECT_SOURCE_DIR}/plugins/contact/hertz_mindlin/wall_kernel.cpp)
target_link_libraries(pelletdem_tests PRIVATE pelletdem::internal Catch2::Catch2)
target_include_directories(pelletdem_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # test_support.hpp
# The bond kernel and the Hertz-Mindlin pair, wall and step-limit kernels are also compiled
# into the tests (to call each instruction-set variant), with the plugins' own flags.
target_include_directories(pelletdem_tests PRIVATE ${PROJECT_SOURCE_DIR}/plugins/bond/timoshenko_beam
  ${PROJECT_SOURCE_DIR}/plugins/contact/hertz_mindlin)
set_source_files_properties(${PROJECT_SOURCE_DIR}/plugins/bond/timoshenko_beam/beam_kernel.cpp
  ${PROJECT_SOURCE_DIR}/plugins/contact/hertz_mindlin/pair_kernel.cpp
  ${PROJECT_SOURCE_DIR}/plugins/contact/hertz_mindlin/step_limit_kernel.cpp
  ${PROJECT_SOURCE_DIR}/plugins/contact/hertz_mindlin/wall_kernel.cpp
  PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off")
target_compile_definitions(pelletdem_tests PRIVATE
  PELLETDEM_TEST_FIXTURE_DIR="${CMAKE_CURRENT_BINARY_DIR}/fixtures"
  PELLETDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PELLETDEM_BINARY_DIR="${PROJECT_BINARY_DIR}")
set_target_properties(pelletdem_tests PROPERTIES BUILD_RPATH "${CMAKE_BINARY_DIR}/lib")
pelletdem_target_warnings(pelletdem_tests)
add_dependencies(pelletdem_tests pelletdem_cylinder_packing pelletdem_parallel_bond pelletdem_timoshenko_beam pelletdem_hertz_mindlin pelletdem_plane pelletdem_lattice pelletdem_test_fixtures)
# A case that hangs (a deadlock) fails after 30 minutes instead of stalling the run.
catch_discover_tests(pelletdem_tests PROPERTIES TIMEOUT 1800)

# The bond ranges when the OpenMP team is smaller than the ranges asked for (a thread then runs
# several ranges in turn, and the kept-aside loads' chain must not wait on itself): libgomp
# caps the team at OMP_THREAD_LIMIT but not omp_get_max_threads, so 3 and 5 threads give 2.
add_test(NAME bond_ranges_small_team COMMAND pelletdem_tests "[bond][threads]~[kernel]" --warn NoTests)
set_tests_properties(bond_ranges_small_team PROPERTIES ENVIRONMENT OMP_THREAD_LIMIT=2 TIMEOUT 300)

# Slow studies: Catch2 cases tagged [.long] are hidden from the default run and collected here.
add_test(NAME long_studies COMMAND pelletdem_tests "[long]")
set_tests_properties(long_studies PROPERTIES LABELS long)

# End-to-end CLI checks (the binary as a user runs it).
add_test(NAME cli_end_to_end
  COMMAND ${CMAKE_COMMAND} -E env bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_end_to_end.sh
          $<TARGET_FILE:pelletdem> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_out)

# Sweeps and calibration from the command line; the MPI sweep against the local one.
add_test(NAME sweep_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_cli.sh $<TARGET_FILE:pelletdem> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/sweep_work)
add_test(NAME validate_shipped_scenarios
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validate_shipped_scenarios.sh $<TARGET_FILE:pelletdem>
          ${PROJECT_SOURCE_DIR})
# The VTK series read back with Debian's VTK Python reader (python3-vtk9, from install-deps);
# Debian's own interpreter, where that module lives (a pyenv python3 first in PATH has none).
find_program(PELLETDEM_DEBIAN_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME vtk_series_reader
  COMMAND ${PELLETDEM_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/vtk_series_check.py
          $<TARGET_FILE:pelletdem> ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/sweep/small_pellet_uniaxial.json
          ${CMAKE_CURRENT_BINARY_DIR}/vtk_check)
# The ParaView script renders a run headless where ParaView and Xvfb are installed (optional:
# they are large; skipped, exit 77, elsewhere). Serial: beside other tests Xvfb connections failed.
add_test(NAME paraview_script
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/paraview_script_check.sh $<TARGET_FILE:pelletdem>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/paraview_check)
set_tests_properties(paraview_script PROPERTIES SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
# The scenario schema with the plugin schemas it links, read by Debian's python3-jsonschema.
add_test(NAME schema_plugin_links
  COMMAND ${PELLETDEM_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/schema_links_check.py
          ${PROJECT_SOURCE_DIR})
add_test(NAME cross_run_figures
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/cross_run_figures_check.py ${PROJECT_SOURCE_DIR}/scripts
          ${CMAKE_CURRENT_BINARY_DIR}/cross_run_figures)
# import pelletdem (python/), by pytest, where the module is built.
if(PELLETDEM_PYTHON_DIR)
  add_test(NAME python_module
    COMMAND ${PELLETDEM_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
            ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_module PROPERTIES ENVIRONMENT
    "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${PELLETDEM_PYTHON_DIR};PELLETDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR};PELLETDEM_TEST_WORK=${CMAKE_CURRENT_BINARY_DIR}/python_work")
endif()
add_test(NAME impact_breakage_fit
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/impact_breakage_fit.py
          ${PROJECT_SOURCE_DIR}/scripts/impact_breakage_study.py)
if(PELLETDEM_MPI)
  add_test(NAME sweep_mpi
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_cli.sh $<TARGET_FILE:pelletdem> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/sweep_mpi_work ${PELLETDEM_MPIEXEC})
  set_tests_properties(sweep_mpi PROPERTIES RUN_SERIAL TRUE)
endif()

# The plugin SDK: install, build the out-of-tree example plugin, load it by name.
add_test(NAME sdk_out_of_tree_plugin
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sdk_example.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/sdk_work)

# The fast subset of the model-comparison suite (the full suite: scenarios/comparison/full.json).
add_test(NAME comparison_fast_subset
  COMMAND $<TARGET_FILE:pelletdem> compare ${PROJECT_SOURCE_DIR}/scenarios/comparison/fast.json
          --out ${CMAKE_CURRENT_BINARY_DIR}/comparison_fast --overwrite)
set_tests_properties(comparison_fast_subset PROPERTIES LABELS comparison
  FAIL_REGULAR_EXPRESSION "\\| fail")  # every row of the fast subset passes, for both models

# Smoke run of the benchmark (no timing asserts; the figures live in docs/performance.md).
add_test(NAME bench_smoke
  COMMAND $<TARGET_FILE:pelletdem> bench --steps 5 --repeats 1 --workloads b c
          --scenarios ${PROJECT_SOURCE_DIR}/scenarios/paper --json ${CMAKE_CURRENT_BINARY_DIR}/bench_smoke.json)

# The include graph of core/ runs one way (study -> kernel -> sdk); plugins see the SDK only.
add_test(NAME include_layers
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_include_layers.py ${PROJECT_SOURCE_DIR})
