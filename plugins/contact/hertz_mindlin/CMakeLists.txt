pelletdem_add_plugin(NAME pelletdem_hertz_mindlin
  SOURCES hertz_mindlin.cpp plugin.cpp
  SCHEMAS ${PROJECT_SOURCE_DIR}/schemas/plugins/hertz_mindlin.schema.json)
target_link_libraries(pelletdem_hertz_mindlin PRIVATE OpenMP::OpenMP_CXX)
