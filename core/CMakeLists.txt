pelletdem_embed_text(scenario_schema_src ${PROJECT_SOURCE_DIR}/schemas/scenario.schema.json pelletdem_schema_scenario)
pelletdem_embed_text(packing_schema_src ${PROJECT_SOURCE_DIR}/schemas/packing_spec.schema.json pelletdem_schema_packing_spec)
pelletdem_embed_text(sweep_schema_src ${PROJECT_SOURCE_DIR}/schemas/sweep.schema.json pelletdem_schema_sweep)
pelletdem_embed_text(calibration_schema_src ${PROJECT_SOURCE_DIR}/schemas/calibration.schema.json pelletdem_schema_calibration)

# The version and the commit it was built from, for --version and summary.json.
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} rev-parse --short=12 HEAD
                OUTPUT_VARIABLE PELLETDEM_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE git_rc ERROR_QUIET)
if(NOT git_rc EQUAL 0 OR PELLETDEM_GIT_COMMIT STREQUAL "")
  set(PELLETDEM_GIT_COMMIT "unknown")
endif()
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/study/src/build_info.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp @ONLY)

# Three layers, each compiled with only the headers below it, so the include graph runs one way:
# study/ (scenario, protocols, outputs, sweeps) -> kernel/ (the step loop) -> sdk/ (what a plugin
# sees). The compiler refuses a kernel file that includes a study header, and plugins, which see
# only sdk/, one that includes either. One shared library holds all three.
set(PELLETDEM_SDK_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/sdk/include)

# The SDK hash in every plugin's build stamp: a digest of the SDK headers, so a plugin compiled
# against other headers is refused at load. Editing an SDK header re-runs this step (the headers
# are configure dependencies: the glob alone would re-check only which files exist).
file(GLOB PELLETDEM_SDK_HEADERS CONFIGURE_DEPENDS ${PELLETDEM_SDK_INCLUDE}/pelletdem/*.hpp)
list(SORT PELLETDEM_SDK_HEADERS)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PELLETDEM_SDK_HEADERS})
set(sdk_digest_input "")
foreach(header IN LISTS PELLETDEM_SDK_HEADERS)
  file(SHA256 ${header} header_digest)
  get_filename_component(header_name ${header} NAME)
  string(APPEND sdk_digest_input "${header_name}:${header_digest}\n")
endforeach()
string(SHA256 sdk_digest "${sdk_digest_input}")
string(SUBSTRING ${sdk_digest} 0 16 PELLETDEM_SDK_HASH)
set(PELLETDEM_SDK_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/sdk_generated)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/sdk/sdk_hash.hpp.in
  ${PELLETDEM_SDK_GENERATED}/pelletdem/sdk_hash.hpp @ONLY)
set(PELLETDEM_SDK_GENERATED ${PELLETDEM_SDK_GENERATED} PARENT_SCOPE)
set(PELLETDEM_KERNEL_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/kernel/include)
set(PELLETDEM_STUDY_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/study/include)

function(pelletdem_layer NAME)
  cmake_parse_arguments(L "" "" "INCLUDES;SOURCES;PRIVATE_LIBS" ${ARGN})
  add_library(${NAME} OBJECT ${L_SOURCES})
  set_target_properties(${NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON
    CXX_VISIBILITY_PRESET default VISIBILITY_INLINES_HIDDEN OFF)
  target_include_directories(${NAME} PRIVATE ${L_INCLUDES})
  target_compile_definitions(${NAME} PRIVATE BOOST_DLL_USE_STD_FS)
  target_link_libraries(${NAME} PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json Boost::headers
    OpenMP::OpenMP_CXX ${L_PRIVATE_LIBS})
  pelletdem_target_warnings(${NAME})
endfunction()

pelletdem_layer(pelletdem_sdk_objects
  INCLUDES ${PELLETDEM_SDK_INCLUDE} ${PELLETDEM_SDK_GENERATED}
  SOURCES
  sdk/src/bond_stability.cpp
  sdk/src/bond_store.cpp
  sdk/src/contact_batch.cpp
  sdk/src/materials.cpp
  sdk/src/particle_store.cpp
  sdk/src/plugin_api.cpp)
pelletdem_layer(pelletdem_kernel_objects
  INCLUDES ${PELLETDEM_SDK_INCLUDE} ${PELLETDEM_SDK_GENERATED} ${PELLETDEM_KERNEL_INCLUDE}
  SOURCES
  kernel/src/bond_creation.cpp
  kernel/src/integrator.cpp
  kernel/src/neighbor_list.cpp
  kernel/src/orientation_kernel.cpp
  kernel/src/pair_geometry.cpp
  kernel/src/particle_screen.cpp
  kernel/src/plate_detection.cpp
  kernel/src/simulation.cpp
  kernel/src/simulation_state.cpp
  kernel/src/spatial_order.cpp
  kernel/src/timestep.cpp)
# The pair-geometry and orientation kernels vectorise (AVX-512 / AVX2 variants chosen at run
# time): sqrt must not set errno, and no variant may contract, so every variant rounds as the
# scalar form does.
set_source_files_properties(kernel/src/pair_geometry.cpp kernel/src/orientation_kernel.cpp
  PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off")
pelletdem_layer(pelletdem_study_objects
  INCLUDES ${PELLETDEM_SDK_INCLUDE} ${PELLETDEM_SDK_GENERATED} ${PELLETDEM_KERNEL_INCLUDE}
    ${PELLETDEM_STUDY_INCLUDE}
  PRIVATE_LIBS spdlog::spdlog PkgConfig::NLOPT
  SOURCES
  ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp
  study/src/calibration_run.cpp
  study/src/checkpoint_file.cpp
  study/src/calibration_spec.cpp
  study/src/compression_analysis.cpp
  study/src/compression_protocol.cpp
  study/src/impact_protocol.cpp
  study/src/design.cpp
  study/src/fragment_input.cpp
  study/src/experiment_targets.cpp
  study/src/experiment_overlay.cpp
  study/src/fragments.cpp
  study/src/gnuplot_plot.cpp
  study/src/interruption.cpp
  study/src/json_file.cpp
  study/src/measured_curve.cpp
  study/src/output_cadence.cpp
  study/src/output_directory.cpp
  study/src/packing_csv.cpp
  study/src/lammps_data.cpp
  study/src/pellet_copies.cpp
  study/src/packing_report.cpp
  study/src/packing_spec.cpp
  study/src/plugin_registry.cpp
  study/src/progress_display.cpp
  study/src/thread_governor.cpp
  study/src/protocol.cpp
  study/src/run_driver.cpp
  study/src/run_status.cpp
  study/src/safe_text.cpp
  study/src/scenario.cpp
  study/src/scenario_build.cpp
  study/src/scenario_definition.cpp
  study/src/schema_validation.cpp
  study/src/stress_strain_plot.cpp
  study/src/sweep_execution.cpp
  study/src/sweep_spec.cpp
  study/src/sweep_tables.cpp
  study/src/vtk_reader.cpp
  study/src/vtk_writer.cpp
  study/src/vtp_file.cpp
  ${scenario_schema_src}
  ${packing_schema_src}
  ${sweep_schema_src}
  ${calibration_schema_src})
target_include_directories(pelletdem_study_objects SYSTEM PRIVATE ${VALIJSON_INCLUDE_DIR})
# valijson's JSON-pointer code, inlined where a schema's $ref is fetched, trips GCC 12's false
# -Wrestrict positive in libstdc++ string code (GCC bug 105329); a pragma cannot reach it.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set_source_files_properties(study/src/schema_validation.cpp PROPERTIES COMPILE_OPTIONS -Wno-restrict)
endif()

add_library(pelletdem_core SHARED
  $<TARGET_OBJECTS:pelletdem_sdk_objects>
  $<TARGET_OBJECTS:pelletdem_kernel_objects>
  $<TARGET_OBJECTS:pelletdem_study_objects>)
add_library(pelletdem::core ALIAS pelletdem_core)
set_target_properties(pelletdem_core PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME core)
# What links pelletdem::core (a plugin, in the tree or installed) sees the SDK only.
target_include_directories(pelletdem_core PUBLIC
  $<BUILD_INTERFACE:${PELLETDEM_SDK_INCLUDE}>
  $<BUILD_INTERFACE:${PELLETDEM_SDK_GENERATED}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(pelletdem_core PUBLIC BOOST_DLL_USE_STD_FS)
target_link_libraries(pelletdem_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Boost::headers OpenMP::OpenMP_CXX ${CMAKE_DL_LIBS}
  PRIVATE spdlog::spdlog Boost::filesystem PkgConfig::NLOPT)

# The applications and tests in this tree use the kernel and study layers too (never installed).
add_library(pelletdem_internal INTERFACE)
add_library(pelletdem::internal ALIAS pelletdem_internal)
target_include_directories(pelletdem_internal INTERFACE
  ${PELLETDEM_KERNEL_INCLUDE} ${PELLETDEM_STUDY_INCLUDE})
target_link_libraries(pelletdem_internal INTERFACE pelletdem_core)
