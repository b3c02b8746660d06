# Warnings as errors on pelletdem's own targets (not on dependencies).
function(pelletdem_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Werror)
  # GCC 12 reports false -Wrestrict positives inside libstdc++ string code at -O2/-O3
  # (GCC bug 105329); keep the warning visible but not fatal.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-error=restrict)
  endif()
  # A clang fuzzing build (PELLETDEM_FUZZ) reports but does not stop on warnings gcc does not give.
  if(PELLETDEM_FUZZ)
    target_compile_options(${target} PRIVATE -Wno-error -Wno-unknown-pragmas)
  endif()
endfunction()
