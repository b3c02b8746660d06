# Fuzz targets, one per parser (docs in tests/fuzz/README.md). Every build makes
# fuzz_replay_<target>, which runs the seed corpus and every crash found so far
# (tests/fuzz/corpus/<target>/) as a ctest; with PELLETDEM_FUZZ=ON (clang, the `fuzz`
# preset, `make fuzz`) the libFuzzer binaries fuzz_<target> are built too.
set(PELLETDEM_FUZZ_TARGETS scenario packing_csv measured_curve checkpoint)
if(PELLETDEM_FUZZ)
  # What `make fuzz` builds: the fuzzers and the built-in plugins they load.
  add_custom_target(pelletdem_fuzz)
  add_dependencies(pelletdem_fuzz pelletdem_hertz_mindlin pelletdem_timoshenko_beam
    pelletdem_parallel_bond pelletdem_plane pelletdem_lattice pelletdem_cylinder_packing)
endif()
foreach(target IN LISTS PELLETDEM_FUZZ_TARGETS)
  add_executable(fuzz_replay_${target} fuzz_${target}.cpp replay_main.cpp)
  target_link_libraries(fuzz_replay_${target} PRIVATE pelletdem::internal)
  target_compile_definitions(fuzz_replay_${target} PRIVATE
    PELLETDEM_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  pelletdem_target_warnings(fuzz_replay_${target})
  add_test(NAME fuzz_corpus_${target}
    COMMAND fuzz_replay_${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  if(PELLETDEM_FUZZ)
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE pelletdem::internal)
    target_compile_definitions(fuzz_${target} PRIVATE PELLETDEM_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    add_dependencies(pelletdem_fuzz fuzz_${target})
  endif()
endforeach()
