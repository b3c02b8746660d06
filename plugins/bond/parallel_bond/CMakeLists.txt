pelletdem_add_plugin(NAME pelletdem_parallel_bond
  SOURCES parallel_bond.cpp
  SCHEMAS ${PROJECT_SOURCE_DIR}/schemas/plugins/parallel_bond.schema.json)
target_link_libraries(pelletdem_parallel_bond PRIVATE OpenMP::OpenMP_CXX)
