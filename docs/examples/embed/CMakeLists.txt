# A program that embeds kron: everything it needs comes from an installed kron.
cmake_minimum_required(VERSION 3.22)
project(embed_kron LANGUAGES CXX)

find_package(kron 1 REQUIRED)
add_executable(droop_sweep droop_sweep.cc)
target_link_libraries(droop_sweep PRIVATE kron::engine)
target_compile_features(droop_sweep PRIVATE cxx_std_20)

enable_testing()
add_test(NAME droop_sweep COMMAND droop_sweep)
