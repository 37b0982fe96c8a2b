# libFuzzer targets, one per parser (docs/cli.md "Fuzzing"), built with clang by tools/fuzz.sh.
# The table readers of the commands are compiled here on their own, so that this tree builds
# only what the targets need: not the command layer, the inversion or Ceres. The same sources
# replay the corpus in the normal build (tests/CMakeLists.txt, fuzz_replay.*).
add_library(regolith_fuzz_tables STATIC
  ${PROJECT_SOURCE_DIR}/src/cli/csv.cpp
  ${PROJECT_SOURCE_DIR}/src/cli/calibration_data.cpp
  ${PROJECT_SOURCE_DIR}/src/inversion/inputs.cpp
  ${PROJECT_SOURCE_DIR}/src/cli/output.cpp)
target_link_libraries(regolith_fuzz_tables PUBLIC regolith_model regolith_util Boost::program_options)

set(REGOLITH_FUZZ_TARGETS predict_batch invert_batch calibrate_data trace_v1 trace_foreign
  case_file material_file constants_file bed_file)
set(lib_predict_batch regolith_fuzz_tables)
set(lib_invert_batch regolith_fuzz_tables)
set(lib_calibrate_data regolith_fuzz_tables)
set(lib_trace_v1 regolith_telemetry)
set(lib_trace_foreign regolith_telemetry)
set(lib_case_file regolith_cases)
set(lib_material_file regolith_cases)
set(lib_constants_file regolith_cases)
set(lib_bed_file regolith_dem)
foreach(t ${REGOLITH_FUZZ_TARGETS})
  add_executable(fuzz_${t} ${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE ${lib_${t}})
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()
