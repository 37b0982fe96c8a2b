include(GoogleTest)

# A test executable links the one library of the layer it tests (and what that links), so that
# the build itself checks the layering: a test of a layer cannot reach one above it.
function(regolith_test name library)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ${library} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

regolith_test(model_tests regolith_model
  model/eq12_closed_form_test.cpp
  model/eq12_duration_test.cpp
  model/parameters_test.cpp
  model/table1_laws_test.cpp
  model/eq12_accuracy_sweep_test.cpp
  model/eq12_robustness_test.cpp
  model/prediction_test.cpp
  model/input_ranges_test.cpp
  model/eq12_depth_lanes_test.cpp
  model/depth_fit_columns_test.cpp)
# The lanes' functions and each instruction set's column loop are tested from their private
# headers.
target_include_directories(model_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/model)
set_source_files_properties(model/eq12_depth_lanes_test.cpp PROPERTIES COMPILE_OPTIONS "${REGOLITH_LANE_OPTIONS}")
if(REGOLITH_X86_LEVELS)
  set_source_files_properties(model/eq12_depth_lanes_test.cpp PROPERTIES COMPILE_DEFINITIONS REGOLITH_DEPTH_X86_LEVELS)
endif()
regolith_test(integrate_tests regolith_integrate
  integrate/trajectory_test.cpp)
regolith_test(cli_tests regolith_cli
  cli/predict_command_test.cpp
  cli/invert_command_test.cpp
  cli/sbc_command_test.cpp
  cli/progress_test.cpp
  cli/cases_command_test.cpp
  cli/row_writer_test.cpp
  cli/predict_constants_test.cpp
  cli/calibrate_command_test.cpp
  cli/csv_test.cpp
  cli/caveats_output_test.cpp
  cli/sensitivity_command_test.cpp
  cli/forecast_command_test.cpp)
target_compile_definitions(cli_tests PRIVATE REGOLITH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
regolith_test(inversion_tests regolith_inversion
  inversion/grid_posterior_test.cpp
  inversion/posterior_1d_test.cpp
  inversion/calibration_test.cpp
  inversion/joint_model_test.cpp
  inversion/uniform_errors_test.cpp
  inversion/site_grid_test.cpp
  inversion/ensemble_sampler_test.cpp
  inversion/laplace_fit_test.cpp
  inversion/methods_agree_test.cpp
  inversion/solve_test.cpp
  inversion/calibration_fit_test.cpp
  inversion/forecast_test.cpp)
# The correlated-observation test builds its reference likelihood with Eigen's Cholesky, which
# the library keeps private.
target_link_libraries(inversion_tests PRIVATE Eigen3::Eigen)
regolith_test(cases_tests regolith_cases
  cases/case_file_test.cpp
  cases/constants_file_test.cpp
  cases/sensitivity_test.cpp)
target_compile_definitions(cases_tests PRIVATE REGOLITH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
regolith_test(dem_tests regolith_dem
  dem/contact_test.cpp
  dem/simulation_test.cpp
  dem/bed_test.cpp
  dem/prepare_checkpoint_test.cpp
  dem/impact_test.cpp
  dem/liggghts_test.cpp
  dem/worker_pool_test.cpp
  dem/pair_block_test.cpp)
# The pool's and the contact kernel's private headers (src/dem/worker_pool.h, pair_block.h).
target_include_directories(dem_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
# The kernel's test computes the scalar law without fused multiply-adds, as the kernel does, and
# calls each instruction set's loop.
set_source_files_properties(dem/pair_block_test.cpp PROPERTIES COMPILE_OPTIONS "${REGOLITH_LANE_OPTIONS}")
if(REGOLITH_X86_LEVELS)
  set_source_files_properties(dem/pair_block_test.cpp PROPERTIES COMPILE_DEFINITIONS REGOLITH_PAIR_X86_LEVELS)
endif()
# dem's command, and dem impact and sweep measured through the telemetry layer
# (src/cli/dem_telemetry.cpp).
regolith_test(dem_cli_tests regolith_cli
  cli/dem_command_test.cpp
  cli/dem_telemetry_test.cpp
  cli/dem_liggghts_command_test.cpp)
regolith_test(telemetry_cli_tests regolith_cli
  cli/telemetry_command_test.cpp
  cli/sbc_trace_test.cpp)
regolith_test(telemetry_tests regolith_telemetry
  telemetry/measure_test.cpp
  telemetry/measure_stages_test.cpp
  telemetry/honest_errors_test.cpp
  telemetry/trace_reader_test.cpp)
# One synthetic trace as a CSV, for the worked example of docs/telemetry.md.
add_executable(synthetic_trace telemetry/synthetic_trace_main.cpp)
target_link_libraries(synthetic_trace PRIVATE regolith_model)
target_include_directories(synthetic_trace PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# The utility layer (caveats, file input, output transaction) links nothing but itself.
add_executable(util_tests
  util/caveats_test.cpp
  util/input_file_test.cpp
  util/output_transaction_test.cpp)
target_link_libraries(util_tests PRIVATE regolith_util GTest::gtest_main)
gtest_discover_tests(util_tests DISCOVERY_TIMEOUT 60)

# The command-line contract on the built executable, generated from the command table
# (docs/cli.md "Contract test"). Four shards share the cases, so ctest -j2 runs them side by side.
add_executable(contract_tests cli/contract_test.cpp)
target_link_libraries(contract_tests PRIVATE regolith_cli GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(contract_tests PRIVATE REGOLITH_BINARY="$<TARGET_FILE:regolith>"
  REGOLITH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(contract_tests regolith)
foreach(shard RANGE 3)
  add_test(NAME contract_shard_${shard} COMMAND contract_tests)
  set_tests_properties(contract_shard_${shard} PROPERTIES
    ENVIRONMENT "GTEST_TOTAL_SHARDS=4;GTEST_SHARD_INDEX=${shard}" TIMEOUT 1500)
endforeach()

# The fuzz targets' corpora (fuzz/corpus/TARGET), replayed by a plain driver: the same target
# sources as the libFuzzer build of tools/fuzz.sh, no clang needed (docs/cli.md "Fuzzing").
foreach(t predict_batch invert_batch calibrate_data trace_v1 trace_foreign case_file material_file
    constants_file bed_file)
  add_executable(fuzz_replay_${t} ${PROJECT_SOURCE_DIR}/fuzz/${t}.cpp fuzz/replay_main.cpp)
  target_link_libraries(fuzz_replay_${t} PRIVATE regolith_cli)
  add_test(NAME fuzz_replay.${t} COMMAND fuzz_replay_${t} ${PROJECT_SOURCE_DIR}/fuzz/corpus/${t})
endforeach()

# The installed package as a user's C++ project sees it (tests/install/consumer): install, find,
# build, run. Seconds: one small program against the installed headers and libraries. Checked in
# the Release build; the sanitizer build installs no package a user would get.
if(NOT REGOLITH_SANITIZE)
  add_test(NAME install_consumer COMMAND ${CMAKE_COMMAND}
    -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR} -DCXX=${CMAKE_CXX_COMPILER}
    -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER} -DSANITIZE=${REGOLITH_SANITIZE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer_test.cmake)
endif()

# The Python module (docs/python.md): pytest on tests/python, against the built executable. Not in
# the sanitizer build: the interpreter is not instrumented (docs/python.md "Tests").
if(TARGET regolith_python AND NOT REGOLITH_SANITIZE)
  execute_process(COMMAND ${REGOLITH_PYTHON_EXECUTABLE} -c "import pytest"
    RESULT_VARIABLE regolith_no_pytest OUTPUT_QUIET ERROR_QUIET)
  if(regolith_no_pytest)
    message(STATUS "python3-pytest not found: the Python tests are not registered")
  else()
    add_test(NAME python COMMAND ${REGOLITH_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
      ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python PROPERTIES ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;REGOLITH_BINARY=$<TARGET_FILE:regolith>;REGOLITH_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg")
  endif()
endif()
