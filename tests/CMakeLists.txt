find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Unit tests: every tests/**/*_test.cpp goes into one Catch2 binary, except the
# tests of the GL renderer (tests/render/*_gl_test.cpp), which go into
# physim_render_tests below: physim_tests links no OSMesa or LLVM (whose
# library constructors start threads before a sanitizer runtime is ready).
file(GLOB_RECURSE PHYSIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
file(GLOB PHYSIM_RENDER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/*_gl_test.cpp)
list(FILTER PHYSIM_TEST_SOURCES EXCLUDE REGEX "_gl_test\\.cpp$")
add_executable(physim_tests catch_main.cpp ${PHYSIM_TEST_SOURCES})
target_include_directories(physim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/lib)
target_include_directories(physim_tests SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_options(physim_tests PRIVATE ${PHYSIM_CXX_FLAGS})
target_compile_definitions(physim_tests PRIVATE
  PHYSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PHYSIM_CXX_FLAGS_USED="${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${CMAKE_BUILD_TYPE}}")
target_link_libraries(physim_tests PRIVATE physim_lib Catch2::Catch2 yaml-cpp ${HDF5_C_LIBRARIES})
catch_discover_tests(physim_tests
  TEST_SPEC "~[bench]"
  PROPERTIES LABELS unit)

add_executable(physim_render_tests catch_main.cpp ${PHYSIM_RENDER_TEST_SOURCES})
target_include_directories(physim_render_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/lib)
target_compile_options(physim_render_tests PRIVATE ${PHYSIM_CXX_FLAGS})
target_compile_definitions(physim_render_tests PRIVATE PHYSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(physim_render_tests PRIVATE physim_lib physim_render_objects Catch2::Catch2)
# Labelled gl (not unit: catch_discover_tests flattens a list of labels), so
# that `ctest -LE gl` skips them, e.g. under ASan, which OSMesa's and LLVM's
# library constructors trip before it is initialised.
catch_discover_tests(physim_render_tests
  TEST_SPEC "~[bench]"
  TEST_PREFIX "render: "
  PROPERTIES LABELS gl)

# A module with the right entry point but another ABI version, for the
# loader's mismatch message (tests/e2e/test_render_module.py).
add_library(physim_render_wrong_abi MODULE render/wrong_abi_module.cpp)
set_target_properties(physim_render_wrong_abi PROPERTIES PREFIX "")
target_include_directories(physim_render_wrong_abi PRIVATE ${PROJECT_SOURCE_DIR}/lib ${PROJECT_BINARY_DIR}/lib/generated)
target_link_libraries(physim_render_wrong_abi PRIVATE Eigen3::Eigen)
target_compile_options(physim_render_wrong_abi PRIVATE ${PHYSIM_CXX_FLAGS})
# Built with the test binary, so that a build of only physim and physim_tests
# (tools/sanitize.sh) still has it for the end-to-end tests.
add_dependencies(physim_tests physim_render_wrong_abi)

# End-to-end tests: the real binary driven from Python (pytest, h5py, jsonschema).
set(PHYSIM_PYTHON "${PROJECT_SOURCE_DIR}/.venv/bin/python" CACHE FILEPATH
    "Python interpreter with pytest, numpy, h5py and jsonschema (tools/setup.sh makes it)")
if(EXISTS ${PHYSIM_PYTHON})
  add_test(NAME e2e
           COMMAND ${PHYSIM_PYTHON} -m pytest -q -rs -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/e2e)
  # COST: with -j2, ctest starts the costliest first, so this one serial pytest
  # run (the longest test) overlaps the Catch2 cases instead of running last alone.
  set_tests_properties(e2e PROPERTIES
    LABELS e2e
    COST 1000
    ENVIRONMENT "PHYSIM_BIN=$<TARGET_FILE:physim>;PHYSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};PHYSIM_WRONG_ABI_MODULE=$<TARGET_FILE:physim_render_wrong_abi>")
else()
  message(WARNING "No Python at ${PHYSIM_PYTHON}: end-to-end tests are not registered. Run tools/setup.sh.")
endif()
