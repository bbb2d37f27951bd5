# Turns each shaders/*.glsl into a C++ string literal in one header (run at build time):
#   cmake -DOUTPUT=<header> -DINPUTS="a.glsl;b.glsl" -P embed_shaders.cmake
# The variable for "volume.frag.glsl" is limner::shaders::volume_frag.
set(body "// Generated from shaders/*.glsl by embed_shaders.cmake; do not edit.\n#pragma once\n\nnamespace limner::shaders {\n")
foreach(input ${INPUTS})
  get_filename_component(name ${input} NAME)
  string(REGEX REPLACE "\\.glsl$" "" name ${name})
  string(REPLACE "." "_" name ${name})
  file(READ ${input} text)
  string(APPEND body "inline constexpr const char* ${name} = R\"limner_glsl(${text})limner_glsl\";\n")
endforeach()
string(APPEND body "}  // namespace limner::shaders\n")
file(WRITE ${OUTPUT}.tmp "${body}")
file(COPY_FILE ${OUTPUT}.tmp ${OUTPUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUTPUT}.tmp)
