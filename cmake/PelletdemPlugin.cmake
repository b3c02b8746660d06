# pelletdem_add_plugin(NAME <target> SOURCES <files...> SCHEMAS <schema files...>)
#
# Builds a pelletdem plugin: a shared library linked against the core, with
# hidden visibility (only the plugin table is exported) and each listed schema
# embedded as `pelletdem_schema_<basename>` (a null-terminated JSON string).
# Used by the built-in plugins and, through the installed CMake package, by
# out-of-tree plugins.
function(pelletdem_add_plugin)
  cmake_parse_arguments(P "" "NAME" "SOURCES;SCHEMAS" ${ARGN})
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
  target_link_options(${P_NAME} PRIVATE -Wl,--no-undefined)
  set_target_properties(${P_NAME} PROPERTIES PREFIX "lib"
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  if(PELLETDEM_PLUGIN_OUTPUT_DIR)
    set_target_properties(${P_NAME} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PELLETDEM_PLUGIN_OUTPUT_DIR})
  endif()
  if(COMMAND pelletdem_target_warnings)
    pelletdem_target_warnings(${P_NAME})
  endif()
endfunction()
