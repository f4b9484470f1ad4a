# cmake -DINPUT=shaders/slice.frag -DOUTPUT=.../slice.frag.h -P Embed.cmake
# Writes OUTPUT: a header holding INPUT's bytes unchanged as the raw string
# literal aura::shaders::kSliceFrag (the name from the file's, dots dropped).
file(READ "${INPUT}" text)
if(text MATCHES "\\)glsl\"")
  message(FATAL_ERROR "${INPUT}: holds )glsl\", which would end the raw string literal")
endif()
get_filename_component(file "${INPUT}" NAME)
string(REPLACE "." ";" parts "${file}")
set(name k)
foreach(part IN LISTS parts)
  string(SUBSTRING "${part}" 0 1 first)
  string(SUBSTRING "${part}" 1 -1 rest)
  string(TOUPPER "${first}" first)
  string(APPEND name "${first}${rest}")
endforeach()
file(WRITE "${OUTPUT}" "// Generated from ${file} by Embed.cmake: edit the shader, not this file.
#pragma once

namespace aura::shaders {

inline constexpr char ${name}[] = R\"glsl(${text})glsl\";

}  // namespace aura::shaders
")
