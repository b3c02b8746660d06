pelletdem_add_plugin(NAME pelletdem_cylinder_packing
  SOURCES
    end_face_settling.cpp
    growth_relaxation.cpp
    packing_check.cpp
    pair_list.cpp
    parameters.cpp
    plugin.cpp
    poisson_disk.cpp
    radius_distribution.cpp
    radius_expansion.cpp
  SCHEMAS ${PROJECT_SOURCE_DIR}/schemas/plugins/cylinder_packing.schema.json)
