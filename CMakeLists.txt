# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(pelletdem VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PELLETDEM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PELLETDEM_BUILD_TESTS "Build the test suite" ON)
option(PELLETDEM_FUZZ "Build the libFuzzer targets (clang; the fuzz preset, make fuzz)" OFF)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(PelletdemWarnings)
include(PelletdemEmbed)

# One output layout for the build tree and the install tree:
#   bin/pelletdem, lib/libpelletdem_core.so, lib/pelletdem/plugins/*.so
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(PELLETDEM_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/lib/pelletdem/plugins)
set(PELLETDEM_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/pelletdem/plugins)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

if(PELLETDEM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PELLETDEM_FUZZ needs clang (cmake --preset fuzz)")
  endif()
  # Coverage instrumentation everywhere, so libFuzzer sees the parsers' branches.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(PELLETDEM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # GCC 12 reports false maybe-uninitialized warnings inside <regex> (valijson) when optimising
  # with the sanitizers; keep them visible but not fatal in this build only.
  add_compile_options(-Wno-error=maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PkgConfig REQUIRED)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt_cxx)  # the calibration optimisers

# MPI spreads sweep and calibration runs over ranks (mpirun -n K pelletdem sweep ...).
option(PELLETDEM_MPI "Build the CLI with MPI (Open MPI) for sweeps across machines" ON)
if(PELLETDEM_MPI)
  find_package(MPI COMPONENTS CXX)
  if(NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "PELLETDEM_MPI is ON but no MPI was found: run scripts/install-deps.sh "
                        "(Open MPI from Debian) or configure with -DPELLETDEM_MPI=OFF")
  endif()
  find_program(PELLETDEM_MPIEXEC NAMES mpirun mpiexec HINTS ${MPIEXEC_EXECUTABLE})
endif()

find_path(VALIJSON_INCLUDE_DIR valijson/validator.hpp
  HINTS ${CMAKE_CURRENT_SOURCE_DIR}/.deps/valijson/usr/include REQUIRED)

add_subdirectory(core)
include(PelletdemPlugin)
add_subdirectory(plugins)
add_subdirectory(apps)
option(PELLETDEM_PYTHON "Build the Python module (import pelletdem; needs pybind11)" ON)
if(PELLETDEM_PYTHON AND NOT PELLETDEM_SANITIZE AND NOT PELLETDEM_FUZZ)
  add_subdirectory(python)
endif()

if(PELLETDEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# --- Install: the CLI, the core library, headers, built-in plugins, schemas, and a CMake
# package so an out-of-tree plugin does find_package(pelletdem) + pelletdem_add_plugin().
include(CMakePackageConfigHelpers)
install(TARGETS pelletdem_core EXPORT pelletdemTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# Only the SDK layer is installed: what a plugin may include.
install(DIRECTORY core/sdk/include/pelletdem DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PELLETDEM_SDK_GENERATED}/pelletdem/sdk_hash.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pelletdem)
install(TARGETS pelletdem RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The built-in plugins and their schemas: installed by pelletdem_add_plugin (cmake/PelletdemPlugin.cmake).
install(DIRECTORY schemas/ DESTINATION ${CMAKE_INSTALL_DATADIR}/pelletdem/schemas)
install(EXPORT pelletdemTargets NAMESPACE pelletdem:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pelletdem)
configure_package_config_file(cmake/pelletdemConfig.cmake.in ${CMAKE_BINARY_DIR}/pelletdemConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pelletdem PATH_VARS PELLETDEM_PLUGIN_INSTALL_DIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/pelletdemConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/pelletdemConfig.cmake ${CMAKE_BINARY_DIR}/pelletdemConfigVersion.cmake
              cmake/PelletdemPlugin.cmake cmake/PelletdemEmbed.cmake cmake/embed_text.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pelletdem)
