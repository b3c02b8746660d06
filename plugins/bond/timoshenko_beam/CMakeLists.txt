pelletdem_add_plugin(NAME pelletdem_timoshenko_beam
  SOURCES timoshenko_beam.cpp beam_kernel.cpp plugin.cpp
  SCHEMAS ${PROJECT_SOURCE_DIR}/schemas/plugins/timoshenko_beam.schema.json)
target_link_libraries(pelletdem_timoshenko_beam PRIVATE OpenMP::OpenMP_CXX)
# The bond kernel vectorises (AVX-512 / AVX2 clones dispatched at load time): sqrt must not set
# errno, and no clone may contract a*b+c into an FMA, so every clone rounds identically.
set_source_files_properties(beam_kernel.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off")
# The scalar paths (output ratios, break records, energies) share the kernel's formulas
# (beam_law.hpp) and must round as it does, on a build whose flags would allow FMA too.
set_source_files_properties(timoshenko_beam.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
