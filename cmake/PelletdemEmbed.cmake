# Embeds a text file (a JSON schema) into a generated C++ source as a
# null-terminated string with the given symbol name, so installed binaries
# never need to find schema files at run time.
function(pelletdem_embed_text out_var input symbol)
  get_filename_component(abs_input ${input} ABSOLUTE)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/embedded_${symbol}.cpp)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${abs_input} -DOUTPUT=${out} -DSYMBOL=${symbol}
            -P ${PELLETDEM_EMBED_SCRIPT}
    DEPENDS ${abs_input} ${PELLETDEM_EMBED_SCRIPT}
    COMMENT "Embedding ${input}")
  set(${out_var} ${out} PARENT_SCOPE)
endfunction()
set(PELLETDEM_EMBED_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/embed_text.cmake CACHE INTERNAL "")
