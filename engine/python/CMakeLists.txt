# The Python module: the package kron (build/python/kron in the build tree) around the
# extension kron._kron, which links the engine statically.
find_package(Python3 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 2.10 CONFIG REQUIRED)
set(KRON_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "the build tree's Python folder")
pybind11_add_module(kron_python MODULE NO_EXTRAS module.cc)
set_target_properties(kron_python PROPERTIES OUTPUT_NAME _kron
                                             LIBRARY_OUTPUT_DIRECTORY ${KRON_PYTHON_DIR}/kron)
target_link_libraries(kron_python PRIVATE kron::engine)
configure_file(kron/__init__.py ${KRON_PYTHON_DIR}/kron/__init__.py COPYONLY)

# Installed where Debian's python3 looks (<prefix>/lib/python3/dist-packages); the engine
# it loads finds its plugins beside itself.
set(KRON_PYTHON_INSTALL_DIR lib/python3/dist-packages/kron)
file(RELATIVE_PATH _kron_python_to_lib ${CMAKE_INSTALL_PREFIX}/${KRON_PYTHON_INSTALL_DIR}
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set_target_properties(kron_python PROPERTIES INSTALL_RPATH "$ORIGIN/${_kron_python_to_lib}")
install(TARGETS kron_python LIBRARY DESTINATION ${KRON_PYTHON_INSTALL_DIR})
install(FILES kron/__init__.py DESTINATION ${KRON_PYTHON_INSTALL_DIR})
