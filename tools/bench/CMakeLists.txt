# Benchmarks print figures; they are never timed tests.
add_executable(kron_bench_kernels kernels.cc)
target_include_directories(kron_bench_kernels PRIVATE ${CMAKE_SOURCE_DIR}/engine/src)
target_link_libraries(kron_bench_kernels PRIVATE kron::engine)
