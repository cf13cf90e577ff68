cmake_minimum_required(VERSION 3.22)
project(kron VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()
add_compile_options(-Wall -Wextra -Wpedantic)

# Sanitizers (tools/sanitize.sh): AddressSanitizer and UndefinedBehaviorSanitizer on every
# target, every finding fatal; with KRON_FUZZ (clang) also the libFuzzer coverage of the
# engine and the fuzz harnesses of tests/fuzz.
option(KRON_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(KRON_FUZZ "Build the libFuzzer harnesses of the readers (clang; implies KRON_SANITIZE)" OFF)
option(KRON_PYTHON "Build the Python module" ON)
if(KRON_FUZZ)
  set(KRON_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(KRON_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# First-party plugins land where the kron program looks: <bin>/../lib/kron/plugins.
set(KRON_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/lib/kron/plugins)

# The SDK: the C ABI header and the header-only C++ helpers. No Eigen, no Boost.
add_library(kron_sdk INTERFACE)
add_library(kron::sdk ALIAS kron_sdk)
set_target_properties(kron_sdk PROPERTIES EXPORT_NAME sdk)
target_include_directories(kron_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/engine/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(kron_sdk INTERFACE cxx_std_20)
include(cmake/KronPlugin.cmake)

# The Python module is built for Debian's python3 (where tools/setup.sh installs numpy,
# pandas and pytest), not for another python3 that may come first on PATH; give
# -DPython3_EXECUTABLE=... for another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
add_subdirectory(engine)
add_subdirectory(plugins)
add_subdirectory(tools)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(KRON_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Installed package: find_package(kron) gives kron::sdk and kron_add_plugin() for plugins,
# kron::engine (libkron.so and its headers) for embedding programs, and kron::kron and
# KRON_EXECUTABLE, the command-line program.
include(CMakePackageConfigHelpers)
install(DIRECTORY engine/include/kron/abi engine/include/kron/sdk
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/kron)
install(TARGETS kron_sdk EXPORT kronTargets)
install(EXPORT kronTargets NAMESPACE kron:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kron)
configure_package_config_file(cmake/kronConfig.cmake.in
  ${CMAKE_BINARY_DIR}/kronConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kron
  PATH_VARS CMAKE_INSTALL_BINDIR)
# The package version follows the plugin ABI's major: any 1.x kron takes a 1.x plugin.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/kronConfigVersion.cmake
  VERSION 1.0 COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/kronConfig.cmake ${CMAKE_BINARY_DIR}/kronConfigVersion.cmake
              cmake/KronPlugin.cmake cmake/kron_plugin.map
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kron)
