pelletdem_add_plugin(NAME pelletdem_parallel_bond
  SOURCES parallel_bond.cpp
  SCHEMAS ${CMAKE_CURRENT_SOURCE_DIR}/parallel_bond.schema.json)
target_link_libraries(pelletdem_parallel_bond PRIVATE OpenMP::OpenMP_CXX)
