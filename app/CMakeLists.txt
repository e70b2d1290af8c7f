file(GLOB PHYSIM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(physim ${PHYSIM_APP_SOURCES})
target_compile_options(physim PRIVATE ${PHYSIM_CXX_FLAGS})
target_link_libraries(physim PRIVATE physim_lib CLI11::CLI11)
if(PHYSIM_PCH)
  target_precompile_headers(physim REUSE_FROM physim_lib_core)  # the same flags: one PCH
endif()
# Frames come from the render module, loaded at run time from beside the binary
# (lib/physim/render/render_module.cmake): built whenever physim is.
add_dependencies(physim physim_render)
install(TARGETS physim RUNTIME DESTINATION bin)
install(TARGETS physim_render LIBRARY DESTINATION lib/physim)
