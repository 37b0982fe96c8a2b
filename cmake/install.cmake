# Installation: the layer libraries, their headers (not cli/'s), the `regolith` executable, its
# data (mission cases, constants) and a CMake package, so that
#   find_package(regolith CONFIG REQUIRED)
#   target_link_libraries(app PRIVATE regolith::regolith)     # or regolith::model, ...
# works against `cmake --install build --prefix P` and against the .deb (cpack -G DEB).
#
# Shared libraries with a SONAME, not static archives: the executable, the Python module and a
# user's program then share one copy of each layer, and a consumer links only what the public
# headers need (Boost headers). Ceres, NLopt, Eigen, toml11 and the threads library stay private
# to the layer that uses them: with static archives the package would have to find_dependency every one of
# them and a C++ user would need their development packages installed to link. The Python module
# needs position-independent code whichever way. The cost of PIC is semantic interposition (a
# call to an exported function may not be inlined or bound directly); -fno-semantic-interposition
# and -Bsymbolic-functions give that back, and docs/performance.md ("Shared libraries") measures
# the speed-held paths (the closed forms in a batch, the DEM kernel) against static archives.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(REGOLITH_LAYERS util integrate model inversion cases dem telemetry)
foreach(layer IN LISTS REGOLITH_LAYERS)
  set(t regolith_${layer})
  set_target_properties(${t} PROPERTIES
    EXPORT_NAME ${layer}
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
    INSTALL_RPATH "$ORIGIN")   # a layer finds the layers below it beside itself, under any prefix
  # Replaces the source-tree include folder for consumers: installed, it is <prefix>/include.
  set_target_properties(${t} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES
    "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>;$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
  if(BUILD_SHARED_LIBS)
    target_compile_options(${t} PRIVATE -fno-semantic-interposition)
    target_link_options(${t} PRIVATE -Wl,-Bsymbolic-functions)
  endif()
  add_library(regolith::${layer} ALIAS ${t})
endforeach()

# regolith::regolith: every layer.
add_library(regolith_all INTERFACE)
set_target_properties(regolith_all PROPERTIES EXPORT_NAME regolith)
target_link_libraries(regolith_all INTERFACE
  regolith_util regolith_integrate regolith_model regolith_inversion regolith_cases regolith_dem
  regolith_telemetry)
add_library(regolith::regolith ALIAS regolith_all)

# An installed executable, or the Python module under the Python folder, finds the layers
# relative to itself, so a tree installed under any prefix runs without LD_LIBRARY_PATH.
file(RELATIVE_PATH regolith_bin_to_lib
  ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(regolith PROPERTIES INSTALL_RPATH "$ORIGIN/${regolith_bin_to_lib}")

# The data the executable reads by default (sensitivity's materials): found under
# <bin>/../share/regolith when the working directory has no mission_cases/.
file(RELATIVE_PATH regolith_bin_to_data
  ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/regolith)
target_compile_definitions(regolith_cli PRIVATE REGOLITH_BIN_TO_DATA="${regolith_bin_to_data}")
set(REGOLITH_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/regolith)

install(TARGETS regolith RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS regolith_util regolith_integrate regolith_model regolith_inversion regolith_cases
                regolith_dem regolith_telemetry regolith_all
  EXPORT regolithTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/regolith DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  PATTERN cli EXCLUDE PATTERN compose EXCLUDE)
install(DIRECTORY mission_cases constants DESTINATION ${REGOLITH_INSTALL_DATADIR})

set(regolith_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/regolith)
install(EXPORT regolithTargets NAMESPACE regolith:: DESTINATION ${regolith_cmake_dir})
configure_package_config_file(cmake/regolithConfig.cmake.in
  ${PROJECT_BINARY_DIR}/regolithConfig.cmake INSTALL_DESTINATION ${regolith_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/regolithConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/regolithConfig.cmake
              ${PROJECT_BINARY_DIR}/regolithConfigVersion.cmake
  DESTINATION ${regolith_cmake_dir})
