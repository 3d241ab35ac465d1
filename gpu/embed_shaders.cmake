# Writes every shader as a raw string literal into one header: shaders are part of the binary,
# so a build never reads them from the source tree at run time.
string(REPLACE "|" ";" SHADERS "${SHADERS}")
set(text "#pragma once\n// Generated from gpu/shaders by embed_shaders.cmake; do not edit.\n")
string(APPEND text "namespace exitance::gpu::shaders {\n")
foreach(path ${SHADERS})
  get_filename_component(name ${path} NAME)
  string(MAKE_C_IDENTIFIER ${name} id)
  file(READ ${path} body)
  string(APPEND text "inline constexpr const char* ${id} = R\"exitance_glsl(${body})exitance_glsl\";\n")
endforeach()
string(APPEND text "}  // namespace exitance::gpu::shaders\n")
file(WRITE ${OUT}.tmp "${text}")
file(RENAME ${OUT}.tmp ${OUT})
