# Script mode: writes OUTPUT as a C++ source defining `extern const char SYMBOL[]`.
file(READ ${INPUT} content)
file(WRITE ${OUTPUT} "// Generated from ${INPUT}; do not edit.\nextern const char ${SYMBOL}[];\nconst char ${SYMBOL}[] = R\"pelletdem_embed(${content})pelletdem_embed\";\n")
