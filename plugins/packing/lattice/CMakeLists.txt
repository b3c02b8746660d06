pelletdem_add_plugin(NAME pelletdem_lattice
  SOURCES lattice.cpp
  SCHEMAS ${CMAKE_CURRENT_SOURCE_DIR}/lattice.schema.json)
