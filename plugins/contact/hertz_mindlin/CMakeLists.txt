pelletdem_add_plugin(NAME pelletdem_hertz_mindlin
  SOURCES hertz_mindlin.cpp pair_kernel.cpp step_limit_kernel.cpp wall_kernel.cpp plugin.cpp
  SCHEMAS ${PROJECT_SOURCE_DIR}/schemas/plugins/hertz_mindlin.schema.json)
target_link_libraries(pelletdem_hertz_mindlin PRIVATE OpenMP::OpenMP_CXX)
# The pair, wall and step-limit kernels vectorise (AVX-512 / AVX2 variants chosen at run
# time): sqrt must not set errno, and no variant may contract a*b+c into an FMA, so every
# variant rounds identically.
set_source_files_properties(pair_kernel.cpp step_limit_kernel.cpp wall_kernel.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off")
