# pelletdem_add_plugin(NAME <target> SOURCES <files...> SCHEMAS <schema files...>
#                      [DESTINATION <dir>] [NO_INSTALL])
#
# Builds a pelletdem plugin: a shared library linked against the core, with
# hidden visibility (only the plugin table is exported) and each listed schema
# embedded as `pelletdem_schema_<basename>` (a null-terminated JSON string).
# Used by the built-in plugins and, through the installed CMake package, by
# out-of-tree plugins.
#
# It also installs what it builds: the library into DESTINATION (default: the
# built-in plugins' directory in this project, `<libdir>/pelletdem/plugins` of the
# install prefix out of tree; a directory on PELLETDEM_PLUGIN_PATH, or pelletdem's own
# plugin directory, PELLETDEM_PLUGIN_DIR, makes the CLI find it) and its schemas into
# `<datadir>/pelletdem/schemas/plugins`, for readers. NO_INSTALL skips both (test fixtures).
include(GNUInstallDirs)
function(pelletdem_add_plugin)
  cmake_parse_arguments(P "NO_INSTALL" "NAME;DESTINATION" "SOURCES;SCHEMAS" ${ARGN})
  if(P_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "pelletdem_add_plugin: unknown arguments ${P_UNPARSED_ARGUMENTS}")
  endif()
  set(embedded)
  foreach(schema IN LISTS P_SCHEMAS)
    get_filename_component(base ${schema} NAME_WE)
    string(REPLACE "." "_" base ${base})
    pelletdem_embed_text(src ${schema} pelletdem_schema_${base})
    list(APPEND embedded ${src})
  endforeach()
  add_library(${P_NAME} MODULE ${P_SOURCES} ${embedded})
  target_link_libraries(${P_NAME} PRIVATE pelletdem::core)
  target_compile_features(${P_NAME} PRIVATE cxx_std_20)
  # Installed next to the core as lib/pelletdem/plugins: the core is two levels up.
  set_target_properties(${P_NAME} PROPERTIES INSTALL_RPATH "$ORIGIN/../..")
  # A plugin with an unresolved symbol must fail to link, not at dlopen time.
  # (Not in a clang sanitizer build: its runtime is linked into the executable only.)
  if(NOT PELLETDEM_FUZZ)
    target_link_options(${P_NAME} PRIVATE -Wl,--no-undefined)
  endif()
  set_target_properties(${P_NAME} PROPERTIES PREFIX "lib"
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  if(PELLETDEM_PLUGIN_OUTPUT_DIR)
    set_target_properties(${P_NAME} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PELLETDEM_PLUGIN_OUTPUT_DIR})
  endif()
  if(COMMAND pelletdem_target_warnings)
    pelletdem_target_warnings(${P_NAME})
  endif()
  if(NOT P_NO_INSTALL)
    if(P_DESTINATION)
      set(destination ${P_DESTINATION})
    elseif(PELLETDEM_PLUGIN_INSTALL_DIR)
      set(destination ${PELLETDEM_PLUGIN_INSTALL_DIR})
    else()
      set(destination ${CMAKE_INSTALL_LIBDIR}/pelletdem/plugins)
    endif()
    install(TARGETS ${P_NAME} LIBRARY DESTINATION ${destination})
    install(FILES ${P_SCHEMAS} DESTINATION ${CMAKE_INSTALL_DATADIR}/pelletdem/schemas/plugins)
  endif()
endfunction()
