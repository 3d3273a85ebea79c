# Writes INPUT as a C++ raw string into OUTPUT (namespace rfekit::io, kBuiltinModelToml).
file(READ ${INPUT} content)
string(FIND "${content}" ")rfekit_toml\"" bad)
if(NOT bad EQUAL -1)
  message(FATAL_ERROR "${INPUT} contains the raw-string delimiter")
endif()
file(WRITE ${OUTPUT}.tmp "// Generated from examples/onshore.toml by cmake/embed_text.cmake. Do not edit.\n"
  "namespace rfekit::io {\nextern const char* const kBuiltinModelToml;\n"
  "const char* const kBuiltinModelToml = R\"rfekit_toml(${content})rfekit_toml\";\n}  // namespace rfekit::io\n")
file(RENAME ${OUTPUT}.tmp ${OUTPUT})
