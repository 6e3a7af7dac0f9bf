# The Python module `terrainfo` (docs/python.md): the package python/terrainfo (pure Python: names,
# docstrings, SciPy and NumPy glue) and its extension _terrainfo (pybind11), which calls the same
# application-layer functions as the command line (src/app).
#
# Build tree: ${CMAKE_BINARY_DIR}/python/terrainfo holds the package; PYTHONPATH=BUILD/python.
# Installed: PREFIX/${TERRAINFO_PYTHON_INSTALL_DIR}/terrainfo (component "python").
pybind11_add_module(_terrainfo MODULE terrainfo_module.cpp)
target_link_libraries(_terrainfo PRIVATE terrainfo_app terrainfo_warnings)
set(_package_dir ${CMAKE_BINARY_DIR}/python/terrainfo)
set_target_properties(_terrainfo PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${_package_dir})
# The package's Python files, copied next to the extension at every build.
set(_py_sources terrainfo/__init__.py)
set(_py_outputs)
foreach(f ${_py_sources})
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/python/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${CMAKE_BINARY_DIR}/python/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  list(APPEND _py_outputs ${CMAKE_BINARY_DIR}/python/${f})
endforeach()
add_custom_target(terrainfo_python ALL DEPENDS ${_py_outputs} _terrainfo)

# Debian's Python reads /usr/lib/python3/dist-packages: the .deb's place; another prefix is added
# with PYTHONPATH=PREFIX/lib/python3/dist-packages (docs/install.md).
set(TERRAINFO_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
  "Where cmake --install puts the Python package, relative to the prefix")
install(TARGETS _terrainfo LIBRARY DESTINATION ${TERRAINFO_PYTHON_INSTALL_DIR}/terrainfo
  COMPONENT python)
install(FILES ${_py_sources} DESTINATION ${TERRAINFO_PYTHON_INSTALL_DIR}/terrainfo
  COMPONENT python)
