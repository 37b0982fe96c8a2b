# The `regolith` Python module (pybind11), a second client of the layers beside the CLI, built for
# Debian's /usr/bin/python3 (another python3 may stand first in PATH, e.g. a pyenv shim) when
# pybind11 is found. Importable from the build tree with PYTHONPATH=build/python.
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "pybind11 not found: the Python module is not built (Debian: pybind11-dev)")
  return()
endif()
message(STATUS "Python module for ${Python_EXECUTABLE}")
set(REGOLITH_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "the interpreter the module is built for")
set(REGOLITH_PYTHON_VERSION ${Python_VERSION} CACHE INTERNAL "its version, for the .deb's dependency")

# The target is not named `regolith`: that is the executable. The module file is regolith.*.so.
pybind11_add_module(regolith_python MODULE NO_EXTRAS
  module.cpp
  predict.cpp
  invert.cpp
  telemetry.cpp
  cases.cpp)
target_compile_definitions(regolith_python PRIVATE REGOLITH_VERSION="${PROJECT_VERSION}")
set_target_properties(regolith_python PROPERTIES
  OUTPUT_NAME regolith
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(regolith_python PRIVATE regolith_model regolith_inversion regolith_telemetry
  regolith_cases regolith_compose Threads::Threads)

# Debian's python3 looks in /usr/lib/python3/dist-packages; relative to the prefix, so that
# `cmake --install --prefix P` puts it under P/lib/python3/dist-packages.
set(REGOLITH_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
  "Where the Python module is installed, relative to the prefix")
file(RELATIVE_PATH regolith_py_to_lib
  ${CMAKE_INSTALL_PREFIX}/${REGOLITH_PYTHON_INSTALL_DIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(regolith_python PROPERTIES INSTALL_RPATH "$ORIGIN/${regolith_py_to_lib}")
install(TARGETS regolith_python LIBRARY DESTINATION ${REGOLITH_PYTHON_INSTALL_DIR})
