find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Unit tests: every tests/**/*_test.cpp goes into one Catch2 binary, except the
# tests of the GL renderer (tests/render/*_gl_test.cpp), which go into
# physim_render_tests below: physim_tests links no OSMesa or LLVM (whose
# library constructors start threads before a sanitizer runtime is ready).
file(GLOB_RECURSE PHYSIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
file(GLOB PHYSIM_RENDER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/*_gl_test.cpp)
list(FILTER PHYSIM_TEST_SOURCES EXCLUDE REGEX "_gl_test\\.cpp$")
# Catch2's main (the costliest file of the tests), compiled once for both binaries,
# unoptimised and uninstrumented: it is the test framework's runner and reporters,
# not code under test, and -O0 without the sanitizers halves its compile (22 s to
# 12 s at -O2, 99 s to 27 s under the sanitized build's flags, measured here).
add_library(physim_catch_main OBJECT catch_main.cpp)
target_compile_options(physim_catch_main PRIVATE ${PHYSIM_CXX_FLAGS} -O0 -fno-sanitize=all)
target_link_libraries(physim_catch_main PRIVATE Catch2::Catch2)
add_executable(physim_tests ${PHYSIM_TEST_SOURCES})
target_include_directories(physim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/lib)
target_include_directories(physim_tests SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_options(physim_tests PRIVATE ${PHYSIM_CXX_FLAGS})
# The same definitions as physim_render_tests, which reuses the precompiled header.
target_compile_definitions(physim_tests PRIVATE PHYSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(physim_tests PRIVATE physim_catch_main physim_lib Catch2::Catch2 yaml-cpp ${HDF5_C_LIBRARIES})
# One precompiled header for both test binaries (top CMakeLists.txt, PHYSIM_PCH):
# the library's headers and Catch2's. Not in catch_main.cpp, whose
# CATCH_CONFIG_MAIN must come before Catch2's header.
if(PHYSIM_PCH)
  target_precompile_headers(physim_tests PRIVATE ${PHYSIM_PCH_HEADERS} <catch2/catch.hpp>)
endif()
# --warn NoTests: a ctest entry whose name selects no test case fails instead of
# passing with "No tests ran" (a ';' in a TEST_CASE name splits it into two
# entries that match nothing: four cases never ran under ctest until issue #26).
catch_discover_tests(physim_tests
  TEST_SPEC "~[bench]"
  EXTRA_ARGS --warn NoTests
  PROPERTIES LABELS unit)

add_executable(physim_render_tests ${PHYSIM_RENDER_TEST_SOURCES})
target_include_directories(physim_render_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/lib)
target_compile_options(physim_render_tests PRIVATE ${PHYSIM_CXX_FLAGS})
target_compile_definitions(physim_render_tests PRIVATE PHYSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(physim_render_tests PRIVATE physim_catch_main physim_lib physim_render_objects Catch2::Catch2)
if(PHYSIM_PCH)
  target_precompile_headers(physim_render_tests REUSE_FROM physim_tests)
endif()
# Labelled gl (not unit: catch_discover_tests flattens a list of labels), so
# that `ctest -LE gl` skips them, e.g. under ASan, which OSMesa's and LLVM's
# library constructors trip before it is initialised.
catch_discover_tests(physim_render_tests
  TEST_SPEC "~[bench]"
  EXTRA_ARGS --warn NoTests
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

# The layering check of lib/CMakeLists.txt: a source of forces/ that includes
# sim/ is refused with its file and line (and the real tree passed it to build).
add_test(NAME "layering: a wrong-way include is refused"
  COMMAND ${CMAKE_COMMAND} -DLAYER=forces "-DALLOWED=model;state;core"
          -DFILES=${CMAKE_CURRENT_SOURCE_DIR}/data/layering/wrong_way.cpp
          -DSTAMP=${CMAKE_CURRENT_BINARY_DIR}/wrong_way.checked -P ${PROJECT_SOURCE_DIR}/lib/cmake/check_layer.cmake)
set_tests_properties("layering: a wrong-way include is refused" PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "wrong_way.cpp:4: error: lib/physim/forces includes physim/sim/")

# End-to-end tests: the real binary driven from Python (pytest, h5py, jsonschema).
set(PHYSIM_PYTHON "${PROJECT_SOURCE_DIR}/.venv/bin/python" CACHE FILEPATH
    "Python interpreter with pytest, numpy, h5py and jsonschema (tools/setup.sh makes it)")
if(EXISTS ${PHYSIM_PYTHON})
  # One ctest entry per test file ("e2e: test_run.py"), so that ctest -j2 spreads
  # them over both cores beside the Catch2 cases instead of one serial pytest
  # run outlasting everything else (the long pole of the sanitized suite). Each
  # has its own pytest --basetemp, so concurrent sessions never clean up each
  # other's temporary directories. COST: seconds measured under the sanitizers
  # (tests/README.md "Continuous integration"); ctest starts the costliest first.
  # --durations=10: the slowest tests of each file in the log.
  set(PHYSIM_E2E_COSTS
    test_run.py=185 test_render_resume.py=80 test_rigid_bodies.py=70 test_checkpoint.py=40
    test_collisions.py=18 test_bad_scenes.py=15 test_deformables.py=15 test_render.py=13
    test_resources.py=13 test_io_faults.py=8 test_constraints.py=7 test_study.py=6
    test_schema.py=6 test_render_module.py=4 test_render_bodies.py=3 test_xdmf.py=3
    test_sweep.py=2 test_readme.py=1 test_resume_scenes.py=90 test_estimates.py=90 test_farm_ops.py=60)
  file(GLOB PHYSIM_E2E_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_*.py)
  foreach(file ${PHYSIM_E2E_FILES})
    get_filename_component(name ${file} NAME)
    set(cost 5)  # a new file, until it is measured
    foreach(entry ${PHYSIM_E2E_COSTS})
      if(entry MATCHES "^${name}=([0-9]+)$")
        set(cost ${CMAKE_MATCH_1})
      endif()
    endforeach()
    add_test(NAME "e2e: ${name}"
             COMMAND ${PHYSIM_PYTHON} -m pytest -q -rs -p no:cacheprovider --durations=10
                     --basetemp=${CMAKE_CURRENT_BINARY_DIR}/e2e-tmp-${name} ${file})
    set_tests_properties("e2e: ${name}" PROPERTIES
      LABELS e2e
      COST ${cost}
      ENVIRONMENT "PHYSIM_BIN=$<TARGET_FILE:physim>;PHYSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};PHYSIM_WRONG_ABI_MODULE=$<TARGET_FILE:physim_render_wrong_abi>")
  endforeach()
else()
  message(WARNING "No Python at ${PHYSIM_PYTHON}: end-to-end tests are not registered. Run tools/setup.sh.")
endif()
