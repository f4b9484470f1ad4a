# The public API as a user meets it: every header of include/aura/ compiles
# on its own (nothing before it, only what Aura::aura gives), and the code
# blocks of the docs compile as written. The blocks are taken from the
# Markdown at configure time, so the docs and what is compiled cannot drift.

file(GLOB_RECURSE headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/include
     ${PROJECT_SOURCE_DIR}/include/aura/*.h)
set(header_sources)
foreach(header ${headers})
  string(MAKE_C_IDENTIFIER ${header} id)
  set(source ${CMAKE_CURRENT_BINARY_DIR}/headers/${id}.cpp)
  file(CONFIGURE OUTPUT ${source} CONTENT "#include \"${header}\"\n")
  list(APPEND header_sources ${source})
endforeach()
add_library(aura_header_check OBJECT ${header_sources})
target_link_libraries(aura_header_check PRIVATE aura aura_warnings)

# Writes to `out` the `index`-th (0-based) ```cpp block of the Markdown file
# `md`, or all its ```cpp blocks joined when index is ALL.
function(aura_extract_cpp md index out)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${md})
  file(READ ${md} text)
  set(code "")
  set(n 0)
  while(TRUE)
    string(FIND "${text}" "```cpp\n" start)
    if(start EQUAL -1)
      break()
    endif()
    math(EXPR start "${start} + 7")
    string(SUBSTRING "${text}" ${start} -1 text)
    string(FIND "${text}" "```\n" end)
    if(end EQUAL -1)
      message(FATAL_ERROR "${md}: a ```cpp block has no closing ```")
    endif()
    string(SUBSTRING "${text}" 0 ${end} block)
    if(index STREQUAL "ALL" OR index EQUAL n)
      string(APPEND code "${block}")
    endif()
    math(EXPR n "${n} + 1")
    string(SUBSTRING "${text}" ${end} -1 text)
  endwhile()
  if(code STREQUAL "")
    message(FATAL_ERROR "${md}: no ```cpp block ${index}")
  endif()
  file(WRITE ${out}.new "${code}")
  configure_file(${out}.new ${out} COPYONLY)  # rewritten only when changed
endfunction()

# The README's example, verbatim.
aura_extract_cpp(${PROJECT_SOURCE_DIR}/README.md 0 ${CMAKE_CURRENT_BINARY_DIR}/readme_example.cpp)
add_executable(readme_example ${CMAKE_CURRENT_BINARY_DIR}/readme_example.cpp)
target_link_libraries(readme_example PRIVATE aura aura_warnings)

# One source of truth: the README's example and the tutorial's blocks, put
# together, are examples/head-viewer/main.cpp, which InstallTest builds out
# of tree and runs.
aura_extract_cpp(${PROJECT_SOURCE_DIR}/docs/tutorial.md ALL ${CMAKE_CURRENT_BINARY_DIR}/tutorial.cpp)
foreach(extract readme_example.cpp tutorial.cpp)
  add_test(NAME DocExample.${extract} COMMAND diff -u
           ${CMAKE_CURRENT_BINARY_DIR}/${extract} ${PROJECT_SOURCE_DIR}/examples/head-viewer/main.cpp)
endforeach()
