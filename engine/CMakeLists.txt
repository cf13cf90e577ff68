find_package(Boost 1.74 REQUIRED COMPONENTS graph)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(simdjson 3 REQUIRED)
find_package(absl REQUIRED)
find_path(KLU_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(KLU_LIBRARY klu REQUIRED)
find_library(AMD_LIBRARY amd REQUIRED)
foreach(lib ida nvecserial sunmatrixsparse)
  find_library(SUNDIALS_${lib} sundials_${lib} REQUIRED)
  list(APPEND SUNDIALS_LIBRARIES ${SUNDIALS_${lib}})
endforeach()
find_path(SUNDIALS_INCLUDE_DIR ida/ida.h REQUIRED)
find_path(SPECTRA_INCLUDE_DIR Spectra/SymEigsSolver.h REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

add_library(kron_engine SHARED
  src/network/network.cc
  src/network/id_index.cc
  src/network/network_reader.cc
  src/network/network_check.cc
  src/network/matlab_subset.cc
  src/network/matpower_reader.cc
  src/network/graphml_reader.cc
  src/network/line_constants.cc
  src/network/opendss_reader.cc
  src/network/topology.cc
  src/network/matrices.cc
  src/network/feeder_generator.cc
  src/plugins/abi_note.cc
  src/plugins/plugin_registry.cc
  src/plugins/extensions.cc
  src/io/expression.cc
  src/io/param_rule.cc
  src/io/scenario_reader.cc
  src/io/scenario_writer.cc
  src/io/setpoint_reader.cc
  src/io/time_series_reader.cc
  src/io/results.cc
  src/io/progress.cc
  src/assembly/sparse_pattern.cc
  src/assembly/finite_difference.cc
  src/assembly/system.cc
  src/assembly/junction.cc
  src/assembly/layer_graph.cc
  src/assembly/layer_links.cc
  src/assembly/channel.cc
  src/assembly/profiles.cc
  src/assembly/schedule.cc
  src/assembly/time_series.cc
  src/assembly/supervisors.cc
  src/assembly/study.cc
  src/assembly/context.cc
  src/solver/klu_solver.cc
  src/solver/linear_solver.cc
  src/solver/sparse_lu.cc
  src/solver/static_pivot_lu.cc
  src/solver/fast_vector_ops.cc
  src/solver/steady_state.cc
  src/solver/small_signal.cc
  src/solver/rightmost_eigenvalues.cc
  src/solver/dispatch.cc
  src/solver/droop_design.cc
  src/solver/tree_elimination.cc
  src/solver/tree_ordering.cc
  src/solver/reference_angles.cc
  src/solver/simulation.cc
  src/solver/analysis.cc
  src/solver/recording.cc
  src/solver/consistent_start.cc
  src/solver/testkit.cc
  src/io/reports.cc
  src/sweep/sweep_reader.cc
  src/sweep/sweep_axes.cc
  src/sweep/sweep_metrics.cc
  src/sweep/sweep.cc)
add_library(kron::engine ALIAS kron_engine)
# libkron.so in build/lib (the plugins sit in build/lib/kron/plugins beside it, where
# the engine looks for them); its dependencies are private, so an embedding program links
# the engine alone.
set_target_properties(kron_engine PROPERTIES OUTPUT_NAME kron EXPORT_NAME engine
                                             LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
target_include_directories(kron_engine
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE src ${KLU_INCLUDE_DIR} ${SUNDIALS_INCLUDE_DIR} ${SPECTRA_INCLUDE_DIR})
target_link_libraries(kron_engine
  PUBLIC kron::sdk
  PRIVATE Boost::headers Boost::graph Eigen3::Eigen nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus
          simdjson::simdjson absl::flat_hash_map absl::hash
          PkgConfig::IPOPT ${SUNDIALS_LIBRARIES} ${KLU_LIBRARY} ${AMD_LIBRARY} ${CMAKE_DL_LIBS})
set_source_files_properties(src/solver/fast_vector_ops.cc PROPERTIES COMPILE_OPTIONS "-O3")
# GCC 12 reports a use-after-free inside Eigen's aligned_free as Spectra inlines it (a
# false positive of -Wuse-after-free=2 on Eigen's own allocator).
set_source_files_properties(src/solver/rightmost_eigenvalues.cc PROPERTIES COMPILE_OPTIONS "-Wno-use-after-free")
install(TARGETS kron_engine EXPORT kronTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/kron/engine DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/kron)
if(KRON_PYTHON)
  add_subdirectory(python)
endif()
