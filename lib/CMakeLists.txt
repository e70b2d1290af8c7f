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

add_library(physim_lib STATIC ${PHYSIM_LIB_SOURCES})
target_include_directories(physim_lib PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(physim_lib SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_options(physim_lib PRIVATE ${PHYSIM_CXX_FLAGS})
target_compile_definitions(physim_lib PRIVATE ${HDF5_DEFINITIONS}
  PHYSIM_SCHEMA_PATH="${PROJECT_SOURCE_DIR}/schemas/scene.schema.json")
target_link_libraries(physim_lib
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE yaml-cpp ${HDF5_C_LIBRARIES})
set_target_properties(physim_lib PROPERTIES OUTPUT_NAME physim)

# The published scene schema is compiled in, so `physim schema` prints exactly
# the file in schemas/ (re-configured whenever it changes).
set(PHYSIM_SCHEMA_FILE ${PROJECT_SOURCE_DIR}/schemas/scene.schema.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PHYSIM_SCHEMA_FILE})
file(READ ${PHYSIM_SCHEMA_FILE} PHYSIM_SCHEMA_TEXT)
configure_file(physim/scene/schema_text.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/physim/scene/schema_text.cpp @ONLY)
target_sources(physim_lib PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/physim/scene/schema_text.cpp)

# render/: the GL half is a module that physim loads with dlopen when frames are
# asked for (physim/render/render_module.cmake); the engine only needs dlopen.
target_link_libraries(physim_lib PRIVATE ${CMAKE_DL_LIBS})
add_render_module_targets()
