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
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/src/build_info.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp @ONLY)

add_library(pelletdem_core SHARED
  ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp
  src/bond_creation.cpp
  src/bond_stability.cpp
  src/bond_store.cpp
  src/calibration_run.cpp
  src/calibration_spec.cpp
  src/compression_analysis.cpp
  src/compression_protocol.cpp
  src/design.cpp
  src/contact_batch.cpp
  src/integrator.cpp
  src/json_file.cpp
  src/interruption.cpp
  src/materials.cpp
  src/measured_curve.cpp
  src/model_comparison.cpp
  src/neighbor_list.cpp
  src/output_directory.cpp
  src/packing_csv.cpp
  src/packing_report.cpp
  src/packing_spec.cpp
  src/particle_store.cpp
  src/plugin_api.cpp
  src/plugin_registry.cpp
  src/protocol.cpp
  src/run_driver.cpp
  src/safe_text.cpp
  src/scenario.cpp
  src/schema_validation.cpp
  src/simulation.cpp
  src/spatial_order.cpp
  src/sweep_execution.cpp
  src/sweep_spec.cpp
  src/sweep_tables.cpp
  src/timestep.cpp
  src/vtk_writer.cpp
  ${scenario_schema_src}
  ${packing_schema_src}
  ${sweep_schema_src}
  ${calibration_schema_src})
add_library(pelletdem::core ALIAS pelletdem_core)
set_target_properties(pelletdem_core PROPERTIES
  CXX_VISIBILITY_PRESET default VISIBILITY_INLINES_HIDDEN OFF
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME core)
target_include_directories(pelletdem_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(pelletdem_core SYSTEM PRIVATE ${VALIJSON_INCLUDE_DIR})
target_compile_definitions(pelletdem_core PUBLIC BOOST_DLL_USE_STD_FS)
target_link_libraries(pelletdem_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Boost::headers OpenMP::OpenMP_CXX ${CMAKE_DL_LIBS}
  PRIVATE spdlog::spdlog Boost::filesystem PkgConfig::NLOPT)
pelletdem_target_warnings(pelletdem_core)
