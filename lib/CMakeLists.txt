# One library for the engine. Sources are globbed per folder so that adding a
# file to a concept folder needs no edit here (CONFIGURE_DEPENDS re-globs).
file(GLOB_RECURSE PHYSIM_LIB_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/physim/*.cpp)

# The renderer's GL and libpng code goes into the render module, not the engine
# (physim/render/render_module.cmake).
include(physim/render/render_module.cmake)
list(FILTER PHYSIM_LIB_SOURCES EXCLUDE REGEX "${PHYSIM_RENDER_MODULE_REGEX}")

configure_file(physim/core/version.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/physim/core/version.hpp @ONLY)

# The settings of the engine library, for physim_lib and physim_loader_lib.
function(physim_library_settings target)
  target_include_directories(${target} PUBLIC
    ${CMAKE_CURRENT_SOURCE_DIR}
    ${CMAKE_CURRENT_BINARY_DIR}/generated)
  target_include_directories(${target} SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
  target_compile_options(${target} PRIVATE ${PHYSIM_CXX_FLAGS})
  # The same definitions as the targets that reuse the precompiled header
  # (physim, the benchmarks): g++ refuses a PCH built with a macro the file
  # lacks. (The schema is compiled in, schema_text.cpp, not read from a path.)
  target_compile_definitions(${target} PRIVATE ${HDF5_DEFINITIONS})
  target_link_libraries(${target}
    PUBLIC Eigen3::Eigen Threads::Threads
    PRIVATE yaml-cpp ${HDF5_C_LIBRARIES} ${CMAKE_DL_LIBS})
  if(PHYSIM_PCH)
    target_precompile_headers(${target} PRIVATE ${PHYSIM_PCH_HEADERS})
  endif()
endfunction()

add_library(physim_lib STATIC ${PHYSIM_LIB_SOURCES})
physim_library_settings(physim_lib)
set_target_properties(physim_lib PROPERTIES OUTPUT_NAME physim)

# The fuzzing build (PHYSIM_FUZZ, tools/sanitize.sh) links the scene loader and
# the model builder alone: a library of only the folders and files that their
# link pulls in (40 of the 91 sources: scene/, integrators/ for the registry,
# the errors, the shape table and mass properties, the body-plane contact and
# the shape-pair table with its contact primitives; tests/README.md "Continuous
# integration"), so that clang compiles those instead of the whole engine. A
# dependency added outside these shows up as an undefined reference at the fuzz
# target's link: add its file here.
if(PHYSIM_FUZZ)
  set(PHYSIM_LOADER_SOURCES ${PHYSIM_LIB_SOURCES})
  list(FILTER PHYSIM_LOADER_SOURCES INCLUDE REGEX
       "/physim/(scene|integrators)/|/physim/core/errors\\.cpp$|/physim/rigid/(mass_properties|shape_table|shape_mesh|[a-z_]+_shape)\\.cpp$|/physim/collision/(body_plane_contact|shape_pairs|contact_primitives)\\.cpp$")
  add_library(physim_loader_lib STATIC ${PHYSIM_LOADER_SOURCES})
  physim_library_settings(physim_loader_lib)
endif()

# The published scene schema is compiled in, so `physim schema` prints exactly
# the file in schemas/ (re-configured whenever it changes).
set(PHYSIM_SCHEMA_FILE ${PROJECT_SOURCE_DIR}/schemas/scene.schema.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PHYSIM_SCHEMA_FILE})
file(READ ${PHYSIM_SCHEMA_FILE} PHYSIM_SCHEMA_TEXT)
configure_file(physim/scene/schema_text.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/physim/scene/schema_text.cpp @ONLY)
target_sources(physim_lib PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/physim/scene/schema_text.cpp)

# render/: the GL half is a module that physim loads with dlopen when frames are
# asked for (physim/render/render_module.cmake); the engine only needs dlopen
# (CMAKE_DL_LIBS in physim_library_settings).
add_render_module_targets()
