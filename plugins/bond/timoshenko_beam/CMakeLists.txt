pelletdem_add_plugin(NAME pelletdem_timoshenko_beam
  SOURCES timoshenko_beam.cpp plugin.cpp
  SCHEMAS ${PROJECT_SOURCE_DIR}/schemas/plugins/timoshenko_beam.schema.json)
target_link_libraries(pelletdem_timoshenko_beam PRIVATE OpenMP::OpenMP_CXX)
