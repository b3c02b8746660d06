pelletdem_add_plugin(NAME pelletdem_plane
  SOURCES plane.cpp
  SCHEMAS ${PROJECT_SOURCE_DIR}/schemas/plugins/plane.schema.json)
