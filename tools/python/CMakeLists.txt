# The Python package `rfekit` (docs/python.md): the compiled core _rfekit (pybind11, on top of
# rfekit::io, beside the CLI) and the pure-Python layer rfekit/__init__.py. In the build tree the
# package is assembled in build/<preset>/python/rfekit (PYTHONPATH=build/<preset>/python);
# `cmake --install` puts it into RFEKIT_PYTHON_INSTALL_DIR (default: the interpreter's
# site-packages, Python3_SITEARCH).
pybind11_add_module(rfekit_python MODULE rfekit_module.cpp)
target_link_libraries(rfekit_python PRIVATE rfekit::io rfekit_options)
set(RFEKIT_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/rfekit)
set_target_properties(rfekit_python PROPERTIES OUTPUT_NAME _rfekit
                      LIBRARY_OUTPUT_DIRECTORY ${RFEKIT_PYTHON_PACKAGE_DIR})

set(rfekit_python_sources ${CMAKE_CURRENT_SOURCE_DIR}/rfekit/__init__.py)
add_custom_command(
  OUTPUT ${RFEKIT_PYTHON_PACKAGE_DIR}/__init__.py
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${rfekit_python_sources} ${RFEKIT_PYTHON_PACKAGE_DIR}/
  DEPENDS ${rfekit_python_sources}
  COMMENT "Copying the rfekit Python package into ${RFEKIT_PYTHON_PACKAGE_DIR}")
add_custom_target(rfekit_python_package ALL DEPENDS ${RFEKIT_PYTHON_PACKAGE_DIR}/__init__.py)
add_dependencies(rfekit_python rfekit_python_package)

# The interpreter's site-packages, relative to the install prefix when it lies under it
# (/usr/local/lib/python3.11/dist-packages -> lib/python3.11/dist-packages), so that
# `cmake --install ... --prefix DIR` puts the package into DIR/lib/python3.11/dist-packages.
set(rfekit_python_default_dir "${Python3_SITEARCH}")
cmake_path(IS_PREFIX CMAKE_INSTALL_PREFIX "${Python3_SITEARCH}" NORMALIZE rfekit_site_under_prefix)
if(rfekit_site_under_prefix)
  cmake_path(RELATIVE_PATH rfekit_python_default_dir BASE_DIRECTORY "${CMAKE_INSTALL_PREFIX}")
endif()
set(RFEKIT_PYTHON_INSTALL_DIR "${rfekit_python_default_dir}" CACHE PATH
    "Where cmake --install puts the Python package rfekit (relative: under the install prefix)")
install(TARGETS rfekit_python LIBRARY DESTINATION ${RFEKIT_PYTHON_INSTALL_DIR}/rfekit COMPONENT python)
install(FILES ${rfekit_python_sources} DESTINATION ${RFEKIT_PYTHON_INSTALL_DIR}/rfekit COMPONENT python)
