# kron_add_plugin(<name> SOURCES <files>...)
#
# Builds a kron plugin: a MODULE library that links kron::sdk, compiles as C++20 with
# hidden visibility, exports only kron_plugin_entry, and installs into
# <prefix>/lib/kron/plugins. First-party plugins use this very function.
set(_KRON_PLUGIN_MAP ${CMAKE_CURRENT_LIST_DIR}/kron_plugin.map)

function(kron_add_plugin name)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "kron_add_plugin(${name}): SOURCES is required")
  endif()
  add_library(${name} MODULE ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE kron::sdk)
  target_compile_features(${name} PRIVATE cxx_std_20)
  set_target_properties(${name} PROPERTIES
    PREFIX "lib"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_link_options(${name} PRIVATE "LINKER:--version-script=${_KRON_PLUGIN_MAP}")
  # GCC on x86-64 Linux: the SDK's batch loops in SIMD lanes, sin and cos from glibc's
  # libmvec (kron/sdk/dual.h). Other compilers keep plain loops and libm.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64"
     AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
    target_compile_definitions(${name} PRIVATE KRON_SDK_LIBMVEC)
    target_compile_options(${name} PRIVATE -fopenmp-simd)
    target_link_libraries(${name} PRIVATE mvec)
  endif()
  # Every symbol resolved at link time, except under the sanitizers, whose runtime the
  # program that loads the plugin provides.
  if(NOT KRON_SANITIZE)
    target_link_options(${name} PRIVATE "LINKER:--no-undefined")
  endif()
  if(DEFINED KRON_PLUGIN_OUTPUT_DIR)
    set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${KRON_PLUGIN_OUTPUT_DIR})
  endif()
  include(GNUInstallDirs)
  install(TARGETS ${name} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/kron/plugins)
endfunction()
