pelletdem_add_plugin(NAME pelletdem_plane
  SOURCES plane.cpp
  SCHEMAS ${CMAKE_CURRENT_SOURCE_DIR}/plane.schema.json)
