# Installs the build tree into BUILD/install-test, configures and builds tests/install/consumer
# against it (find_package(regolith CONFIG REQUIRED) with only that prefix added) and runs it.
# cmake -DBUILD=... -DSOURCE=... -DCXX=... [-DLAUNCHER=...] [-DSANITIZE=ON] -P consumer_test.cmake
set(prefix ${BUILD}/install-test)
set(consumer ${BUILD}/install-consumer)
file(REMOVE_RECURSE ${prefix} ${consumer})
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}")
  endif()
endfunction()
run(${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix})
# The commands' headers are the executable's, not the library's.
if(EXISTS ${prefix}/include/regolith/cli OR NOT EXISTS ${prefix}/include/regolith/model/predict_inputs.h)
  message(FATAL_ERROR "installed headers: cli/ must be left out, the layers' installed")
endif()
set(args -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=Release)
if(LAUNCHER)
  list(APPEND args -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
if(SANITIZE)
  # The sanitized libraries need the sanitizer runtime in the program that links them.
  list(APPEND args "-DCMAKE_CXX_FLAGS=-fsanitize=address,undefined"
                   "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined")
endif()
run(${CMAKE_COMMAND} -S ${SOURCE}/tests/install/consumer -B ${consumer} ${args})
run(${CMAKE_COMMAND} --build ${consumer})
run(${consumer}/consumer)
# The installed executable finds its default materials under <prefix>/share/regolith from a
# folder without mission_cases/.
execute_process(COMMAND ${prefix}/bin/regolith sensitivity --mass 1 --diameter 0.1 --froude 1
  --out ${consumer}/sensitivity WORKING_DIRECTORY ${consumer} RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0 OR NOT EXISTS ${consumer}/sensitivity-transitions.csv)
  message(FATAL_ERROR "installed regolith sensitivity did not find its materials (${rc})")
endif()
