# Benchmarks print figures; they are never timed tests.
add_executable(kron_bench_kernels kernels.cc)
target_include_directories(kron_bench_kernels PRIVATE ${CMAKE_SOURCE_DIR}/engine/src)
target_link_libraries(kron_bench_kernels PRIVATE kron::engine)

add_executable(kron_bench_vector_ops vector_ops.cc)
target_include_directories(kron_bench_vector_ops PRIVATE ${CMAKE_SOURCE_DIR}/engine/src ${SUNDIALS_INCLUDE_DIR})
target_link_libraries(kron_bench_vector_ops PRIVATE kron::engine ${SUNDIALS_nvecserial})

add_executable(kron_bench_read read_network.cc)
target_include_directories(kron_bench_read PRIVATE ${CMAKE_SOURCE_DIR}/engine/src)
target_link_libraries(kron_bench_read PRIVATE kron::engine)

add_executable(kron_bench_first_touch first_touch.cc)
