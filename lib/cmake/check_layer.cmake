cmake_minimum_required(VERSION 3.20)
# Build-time layering check (lib/CMakeLists.txt): fails when a file of layer
# LAYER includes a physim header from a folder outside ALLOWED (the layer's
# declared dependencies and theirs). Run as
#   cmake -DLAYER=forces -DALLOWED="core;model" -DFILES="a.cpp;b.hpp" -DSTAMP=out -P check_layer.cmake
set(errors "")
foreach(file IN LISTS FILES)
  file(STRINGS "${file}" lines)
  set(number 0)
  foreach(line IN LISTS lines)
    math(EXPR number "${number} + 1")
    if(line MATCHES "^[ \t]*#[ \t]*include[ \t]*\"physim/([a-z_0-9]+)/")
      set(target "${CMAKE_MATCH_1}")
      if(NOT target STREQUAL LAYER AND NOT target IN_LIST ALLOWED)
        string(APPEND errors "${file}:${number}: error: lib/physim/${LAYER} includes physim/${target}/, "
               "which is not among its dependencies (${ALLOWED}); include only lower layers, or declare "
               "the dependency in lib/CMakeLists.txt (PHYSIM_LAYER_DEPS_${LAYER}) if the layering allows it\n")
      endif()
    endif()
  endforeach()
endforeach()
if(errors)
  # Unwrapped, one FILE:LINE: error per line (message() would re-flow them).
  execute_process(COMMAND ${CMAKE_COMMAND} -E echo_append "${errors}")
  message(FATAL_ERROR "lib/physim/${LAYER}: includes against the layering (lib/CMakeLists.txt)")
endif()
file(WRITE "${STAMP}" "")
