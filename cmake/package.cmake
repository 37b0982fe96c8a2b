# `cpack -G DEB` in a build folder configured with -DCMAKE_INSTALL_PREFIX=/usr: one package with
# the executable, the layer libraries, headers, the CMake package, the mission cases and
# constants (/usr/share/regolith) and the Python module (/usr/lib/python3/dist-packages). Its
# dependencies are Debian's runtime packages, computed by dpkg-shlibdeps from what the binaries
# link (libceres3, libnlopt0, libboost-program-options1.74.0, ...), and the Python
# module's, which no binary links: python3 of the version it was built for, and NumPy.
set(CPACK_PACKAGE_NAME regolith)
set(CPACK_PACKAGE_VENDOR regolith)
set(CPACK_PACKAGE_CONTACT "regolith maintainers <regolith@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "slow impacts into granular regolith: prediction, inversion, telemetry, DEM")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The package's own libraries, for dpkg-shlibdeps to resolve them inside the package.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS ${CMAKE_INSTALL_FULL_LIBDIR})
set(regolith_deb_depends "")
if(TARGET regolith_python)
  string(REGEX MATCH "^[0-9]+\\.[0-9]+" regolith_py_version "${REGOLITH_PYTHON_VERSION}")
  string(REGEX REPLACE "^([0-9]+)\\.([0-9]+)$" "\\2" regolith_py_minor "${regolith_py_version}")
  math(EXPR regolith_py_next "${regolith_py_minor} + 1")
  set(regolith_deb_depends
    "python3 (>= ${regolith_py_version}), python3 (<< 3.${regolith_py_next}), python3-numpy")
endif()
set(CPACK_DEBIAN_PACKAGE_DEPENDS "${regolith_deb_depends}")
include(CPack)
