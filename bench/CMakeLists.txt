# Issue 7's side-by-side measure against Mesa's llvmpipe (bench/run.sh runs it).
add_executable(versus_llvmpipe versus_llvmpipe.cpp unrolled_glsl.cpp minimal_gouraud.cpp
               ${PROJECT_SOURCE_DIR}/tests/gl_reference.cpp)
target_include_directories(versus_llvmpipe PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(versus_llvmpipe PRIVATE illum illum_test_warnings CLI11::CLI11 ${OSMESA_LIBRARY})

# The roofs of the roofline estimates in docs/performance.md.
add_executable(bench_machine machine.cpp)
target_link_libraries(bench_machine PRIVATE illum_test_warnings Threads::Threads)

# The 2-thread speed-up, frame by frame on pinned cores.
add_executable(bench_scaling scaling.cpp)
target_link_libraries(bench_scaling PRIVATE illum illum_test_warnings CLI11::CLI11)
