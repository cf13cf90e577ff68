# libFuzzer harnesses of the readers (KRON_FUZZ=ON, clang): tools/fuzz.sh builds and runs
# them from the seed corpus in tests/fuzz/corpus/<harness>.
set(KRON_FUZZERS fuzz_network_json fuzz_network_m fuzz_network_dss fuzz_network_graphml
                 fuzz_scenario fuzz_expression fuzz_setpoint fuzz_links fuzz_profile fuzz_sweep)
foreach(f ${KRON_FUZZERS})
  add_executable(${f} ${f}.cc)
  target_link_libraries(${f} PRIVATE kron::engine)
  target_include_directories(${f} PRIVATE ${CMAKE_SOURCE_DIR}/engine/src)
  target_compile_definitions(${f} PRIVATE
    KRON_FUZZ_IEEE37="${CMAKE_SOURCE_DIR}/networks/ieee37/ieee37.json")
  target_link_options(${f} PRIVATE -fsanitize=fuzzer)
endforeach()
