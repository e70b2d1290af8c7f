find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Unit tests: every tests/**/*_test.cpp goes into one Catch2 binary.
file(GLOB_RECURSE PHYSIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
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
    ENVIRONMENT "PHYSIM_BIN=$<TARGET_FILE:physim>;PHYSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
else()
  message(WARNING "No Python at ${PHYSIM_PYTHON}: end-to-end tests are not registered. Run tools/setup.sh.")
endif()
