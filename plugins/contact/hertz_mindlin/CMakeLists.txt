pelletdem_add_plugin(NAME pelletdem_hertz_mindlin
  SOURCES hertz_mindlin.cpp plugin.cpp
  SCHEMAS ${CMAKE_CURRENT_SOURCE_DIR}/hertz_mindlin.schema.json)
target_link_libraries(pelletdem_hertz_mindlin PRIVATE OpenMP::OpenMP_CXX)
