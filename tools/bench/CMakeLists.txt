add_executable(physim_bench pairwise_bench.cpp)
target_compile_options(physim_bench PRIVATE ${PHYSIM_CXX_FLAGS})
target_link_libraries(physim_bench PRIVATE physim_lib)

# Adaptive-method benchmarks (tools/bench/run_adaptive). Boost.Odeint is a
# header-only baseline for the wall-time comparison only: compiled in when its
# headers are found (Debian libboost-dev), otherwise the binary says it skipped it.
# Nothing else in physim needs Boost.
add_executable(adaptive_bench adaptive_bench.cpp)
target_compile_options(adaptive_bench PRIVATE ${PHYSIM_CXX_FLAGS})
target_link_libraries(adaptive_bench PRIVATE physim_lib)
find_path(PHYSIM_ODEINT_INCLUDE_DIR boost/numeric/odeint.hpp)
if(PHYSIM_ODEINT_INCLUDE_DIR)
  target_include_directories(adaptive_bench SYSTEM PRIVATE ${PHYSIM_ODEINT_INCLUDE_DIR})
  target_compile_definitions(adaptive_bench PRIVATE PHYSIM_BENCH_HAVE_ODEINT=1)
else()
  target_compile_definitions(adaptive_bench PRIVATE PHYSIM_BENCH_HAVE_ODEINT=0)
  message(STATUS "adaptive_bench: boost/numeric/odeint.hpp not found; the Odeint comparison is skipped")
endif()

# Constraint solve per evaluation on chains of 10/100/1000 links (tools/bench/run).
add_executable(constraint_bench constraint_bench.cpp)
target_compile_options(constraint_bench PRIVATE ${PHYSIM_CXX_FLAGS})
target_link_libraries(constraint_bench PRIVATE physim_lib)

# Render benchmark (tools/bench/run_render): ms per 1280 x 720 frame.
add_executable(render_bench render_bench.cpp)
target_compile_options(render_bench PRIVATE ${PHYSIM_CXX_FLAGS})
target_link_libraries(render_bench PRIVATE physim_lib physim_render_objects)

# Cloth throughput (tools/bench/run_cloth): physim's symplectic_euler and xpbd
# against a hand-written spring loop; not part of the test suite.
add_executable(cloth_bench cloth_bench.cpp)
target_compile_options(cloth_bench PRIVATE ${PHYSIM_CXX_FLAGS})
target_link_libraries(cloth_bench PRIVATE physim_lib)

# Collision pass per step for 10^3 .. 10^5 spheres in a box (tools/bench/run_collisions).
add_executable(collision_bench collision_bench.cpp)
target_compile_options(collision_bench PRIVATE ${PHYSIM_CXX_FLAGS})
target_link_libraries(collision_bench PRIVATE physim_lib)

# Rigid-body part of f(t, y) against particles (tools/bench/run_rigid).
add_executable(rigid_bench rigid_bench.cpp)
target_compile_options(rigid_bench PRIVATE ${PHYSIM_CXX_FLAGS})
target_link_libraries(rigid_bench PRIVATE physim_lib)

# The library's precompiled header (top CMakeLists.txt, PHYSIM_PCH): the same flags.
if(PHYSIM_PCH)
  foreach(bench physim_bench adaptive_bench constraint_bench render_bench cloth_bench collision_bench rigid_bench)
    target_precompile_headers(${bench} REUSE_FROM physim_lib_core)
  endforeach()
endif()
