# One library for the engine. Sources are globbed per folder so that adding a
# file to a concept folder needs no edit here (CONFIGURE_DEPENDS re-globs).
file(GLOB_RECURSE PHYSIM_LIB_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/physim/*.cpp)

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

# render/: OSMesa (Mesa's off-screen software GL, no display or GPU) and libpng.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(PNG REQUIRED)
target_link_libraries(physim_lib PRIVATE PkgConfig::OSMESA PNG::PNG)
