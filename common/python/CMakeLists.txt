# truav_python: the Python module `truav` (pybind11), the simulator as a vector environment,
# trained policies and evaluation for Python programs. The package (truav/*.py and the native
# truav/_truav*.so) is assembled in <build>/python/truav, so that
# `PYTHONPATH=<build>/python python3 -c "import truav"` works in the build tree, and installed
# into TRUAV_PYTHON_INSTALL_DIR (relative to the install prefix).
if(NOT TRUAV_PYTHON)
  return()
endif()
# The system Python, which has numpy (and torch, for the PyTorch peer): not an interpreter that
# comes first on PATH (pyenv and the like), for which the module would be built but not run.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.10 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "truav: pybind11 or the Python headers not found: the Python module is not "
                 "built (install pybind11-dev python3-dev, or configure with -DTRUAV_PYTHON=OFF)")
  set(TRUAV_PYTHON OFF PARENT_SCOPE)
  return()
endif()
set(TRUAV_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "The Python the module is built for")

set(TRUAV_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/truav)
set(TRUAV_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE PATH "Where cmake --install puts the Python package truav (relative to the prefix)")

# NO_EXTRAS: no link-time optimisation (the libraries it links are built without) and no strip.
pybind11_add_module(truav_python MODULE NO_EXTRAS module.cc config_arg.cc vector_env.cc policy_bindings.cc
                    evaluate_bindings.cc)
set_target_properties(truav_python PROPERTIES OUTPUT_NAME _truav
                      LIBRARY_OUTPUT_DIRECTORY ${TRUAV_PYTHON_PACKAGE_DIR})
target_link_libraries(truav_python PRIVATE truav_eval truav_simd_warnings)

# The package's Python files, copied beside the native module at build time.
set(TRUAV_PYTHON_SOURCES __init__.py spaces.py bench.py)
foreach(f IN LISTS TRUAV_PYTHON_SOURCES)
  configure_file(truav/${f} ${TRUAV_PYTHON_PACKAGE_DIR}/${f} COPYONLY)
  install(FILES truav/${f} DESTINATION ${TRUAV_PYTHON_INSTALL_DIR}/truav)
endforeach()
install(TARGETS truav_python LIBRARY DESTINATION ${TRUAV_PYTHON_INSTALL_DIR}/truav)
