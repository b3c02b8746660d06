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
  SCHEMAS ${CMAKE_CURRENT_SOURCE_DIR}/cylinder_packing.schema.json)
