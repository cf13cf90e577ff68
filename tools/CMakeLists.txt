find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
add_executable(kron
  kron/main.cc
  kron/cmd_run.cc
  kron/cmd_analyze.cc
  kron/cmd_dispatch.cc
  kron/cmd_network.cc
  kron/cmd_plugins.cc
  kron/cmd_generate.cc
  kron/cmd_sweep.cc
  kron/sweep_ranks.cc
  kron/sweep_hdf5.cc
  kron/plugins_option.cc
  kron/signal_stop.cc)
target_link_libraries(kron PRIVATE kron::engine CLI11::CLI11 nlohmann_json::nlohmann_json)
# kron sweep across machines: OpenMPI when it is installed (libopenmpi-dev), else one rank.
find_package(MPI COMPONENTS C QUIET)
option(KRON_WITH_MPI "kron sweep over MPI ranks" ${MPI_C_FOUND})
if(KRON_WITH_MPI)
  target_link_libraries(kron PRIVATE MPI::MPI_C)
  target_compile_definitions(kron PRIVATE KRON_WITH_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  message(STATUS "kron sweep: with MPI (MPI ${MPI_C_VERSION})")
else()
  message(STATUS "kron sweep: without MPI (install libopenmpi-dev for mpirun -n K kron sweep)")
endif()
# kron sweep --hdf5: Debian's serial HDF5 (libhdf5-dev) when it is installed.
find_package(HDF5 COMPONENTS C QUIET)
option(KRON_WITH_HDF5 "kron sweep --hdf5" ${HDF5_FOUND})
if(KRON_WITH_HDF5)
  target_include_directories(kron PRIVATE ${HDF5_C_INCLUDE_DIRS})
  target_link_libraries(kron PRIVATE ${HDF5_C_LIBRARIES})
  target_compile_definitions(kron PRIVATE KRON_WITH_HDF5)
  message(STATUS "kron sweep: with HDF5 ${HDF5_VERSION}")
else()
  message(STATUS "kron sweep: without HDF5 (install libhdf5-dev for --hdf5)")
endif()
# Installed, it finds libkron.so in the library folder beside its own.
file(RELATIVE_PATH _kron_bin_to_lib ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set_target_properties(kron PROPERTIES INSTALL_RPATH "$ORIGIN/${_kron_bin_to_lib}")
install(TARGETS kron EXPORT kronTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
add_subdirectory(bench)
