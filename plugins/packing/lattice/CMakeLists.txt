pelletdem_add_plugin(NAME pelletdem_lattice
  SOURCES lattice.cpp
  SCHEMAS ${PROJECT_SOURCE_DIR}/schemas/plugins/lattice.schema.json)
