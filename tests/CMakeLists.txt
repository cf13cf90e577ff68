find_package(GTest REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
include(GoogleTest)

# Deliberately broken plugins for the loader tests (not built with kron_add_plugin,
# because each breaks one of its rules).
set(KRON_BAD_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/bad_plugins)
foreach(bad wrong_abi no_entry no_note duplicate_id ramping_load no_jacobian wrong_jacobian abi10_droop
        nan_residual failing_residual nan_jacobian overrun)
  add_library(bad_${bad} MODULE plugins_bad/${bad}.cc)
  target_link_libraries(bad_${bad} PRIVATE kron::sdk)
  target_include_directories(bad_${bad} PRIVATE ${CMAKE_SOURCE_DIR}/plugins)
  set_target_properties(bad_${bad} PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${KRON_BAD_PLUGIN_DIR})
endforeach()

# Plugins of contract 2 (ABI 1.3) and one built against the frozen ABI 1.2 header.
set(KRON_CONTRACT2_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/contract2_plugins)
foreach(plugin outside_droop logging_load roles_twice extension_v9 abi12_droop)
  if(plugin STREQUAL "abi12_droop")
    add_library(c2_${plugin} MODULE plugins_contract2/${plugin}.c)  # no SDK, no engine header
  else()
    add_library(c2_${plugin} MODULE plugins_contract2/${plugin}.cc)
    target_link_libraries(c2_${plugin} PRIVATE kron::sdk)
    target_include_directories(c2_${plugin} PRIVATE ${CMAKE_SOURCE_DIR}/plugins)
  endif()
  set_target_properties(c2_${plugin} PROPERTIES PREFIX "lib"
                        LIBRARY_OUTPUT_DIRECTORY ${KRON_CONTRACT2_PLUGIN_DIR})
  list(APPEND KRON_CONTRACT2_PLUGINS c2_${plugin})
endforeach()

add_executable(kron_tests
  network_test.cc
  generator_test.cc
  scenario_test.cc
  plugin_models_test.cc
  loader_test.cc
  assembly_test.cc
  theory_primary_test.cc
  feasibility_test.cc
  simulation_test.cc
  cli_test.cc
  golden_test.cc
  observer_test.cc
  context_test.cc
  library_test.cc
  record_test.cc
  reinit_test.cc
  input_hygiene_test.cc
  theory_integral_test.cc
  theory_dapi_test.cc
  theory_events_test.cc
  profiles_test.cc
  replug_test.cc
  lv_european_test.cc
  channels_test.cc
  theory_capi_test.cc
  theory_devices_test.cc
  devices_on_buses_test.cc
  contract2_test.cc
  misbehaving_plugins_test.cc
  theory_lines_test.cc
  theory_ac_test.cc
  matpower_test.cc
  graphml_test.cc
  opendss_test.cc
  theory_dispatch_test.cc
  sdk_dual_test.cc
  sweep_test.cc
  tree_elimination_test.cc
  static_pivot_lu_test.cc
  fast_vector_ops_test.cc
  linear_solver_test.cc
  elimination_trajectory_test.cc)
target_include_directories(kron_tests PRIVATE ${CMAKE_SOURCE_DIR}/engine/src ${CMAKE_SOURCE_DIR}/plugins)
target_link_libraries(kron_tests PRIVATE kron::engine GTest::gtest_main Eigen3::Eigen
  ${SUNDIALS_nvecserial} ${SUNDIALS_ida})
target_compile_definitions(kron_tests PRIVATE
  KRON_TEST_PLUGIN_DIR="${KRON_PLUGIN_OUTPUT_DIR}"
  KRON_TEST_BAD_PLUGIN_DIR="${KRON_BAD_PLUGIN_DIR}"
  KRON_TEST_CONTRACT2_PLUGIN_DIR="${KRON_CONTRACT2_PLUGIN_DIR}"
  KRON_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  KRON_TEST_BINARY="$<TARGET_FILE:kron>")
add_dependencies(kron_tests kron kron_inverter_droop kron_load_constant_power kron_line_inductive
  kron_secondary_integral kron_secondary_dapi kron_link_consensus kron_secondary_capi
  kron_machine_sync2 kron_inverter_droop_lag kron_load_frequency_dependent kron_line_uniform_rx
  kron_line_ac kron_inverter_droop_qv kron_load_pq kron_tertiary_economic
  bad_wrong_abi bad_no_entry bad_no_note bad_duplicate_id bad_ramping_load bad_no_jacobian bad_wrong_jacobian bad_abi10_droop bad_nan_residual bad_failing_residual bad_nan_jacobian bad_overrun
  ${KRON_CONTRACT2_PLUGINS})
gtest_discover_tests(kron_tests DISCOVERY_TIMEOUT 60)

# An outside plugin project built against a staged install with find_package(kron).
add_test(NAME install_outside_plugin
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR}/docs/examples/outside_plugin ${Python3_EXECUTABLE})
set_tests_properties(install_outside_plugin PROPERTIES TIMEOUT 600)

if(KRON_PYTHON)
  # The Python module, with pytest, against the command line and the closed forms.
  add_test(NAME python_module
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_module PROPERTIES
    ENVIRONMENT "PYTHONPATH=${KRON_PYTHON_DIR};KRON_TEST_SOURCE_DIR=${CMAKE_SOURCE_DIR};KRON_TEST_BINARY=$<TARGET_FILE:kron>"
    TIMEOUT 600)
endif()

# A function without a derivative, called on a dual number, is a compile error that says so.
add_test(NAME sdk_not_differentiable_is_a_compile_error
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${CMAKE_SOURCE_DIR}/engine/include
                 ${CMAKE_CURRENT_SOURCE_DIR}/sdk_not_differentiable.cc)
set_tests_properties(sdk_not_differentiable_is_a_compile_error PROPERTIES
  PASS_REGULAR_EXPRESSION "kron::sdk::floor is not provided for dual numbers")

# Two runs of every shipped scenario, byte for byte.
add_test(NAME determinism_shipped_scenarios
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/determinism.sh $<TARGET_FILE:kron>)
set_tests_properties(determinism_shipped_scenarios PROPERTIES TIMEOUT 300)

# kron sweep: one table with 1 and 2 jobs, 2 MPI ranks, --resume and --case.
add_test(NAME sweep_jobs_ranks_resume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_ranks.sh $<TARGET_FILE:kron>)
set_tests_properties(sweep_jobs_ranks_resume PROPERTIES TIMEOUT 300)

# The IEEE 37 studies' every output, byte for byte (tests/golden/ieee37_outputs.sha256).
add_test(NAME golden_outputs_ieee37
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/golden_outputs.sh $<TARGET_FILE:kron>)
set_tests_properties(golden_outputs_ieee37 PROPERTIES TIMEOUT 300)
