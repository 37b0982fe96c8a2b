cmake_minimum_required(VERSION 3.18)
project(regolith VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(REGOLITH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(REGOLITH_BUILD_TESTS "Build the test suite" ON)
option(REGOLITH_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(REGOLITH_FUZZ "Build the libFuzzer targets of fuzz/ (clang only; see tools/fuzz.sh)" OFF)
option(REGOLITH_PYTHON "Build the Python module when pybind11 and Debian's python3 are found" ON)
# The layers are shared libraries with a SONAME (cmake/install.cmake says why).
option(BUILD_SHARED_LIBS "Build the layer libraries as shared libraries" ON)

find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(toml11 REQUIRED)

add_compile_options(-Wall -Wextra -Wpedantic)
if(REGOLITH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(REGOLITH_FUZZ)
  # Every library the targets link is instrumented for coverage and checked by the sanitizers;
  # only the fuzz executables link libFuzzer's main (fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# One library per layer keeps the one-way dependency explicit: a layer can only link what is
# below it (cli -> model -> integrate).

# What every layer needs the same way: reading a user's input file, the output transaction.
add_library(regolith_util
  src/util/caveats.cpp
  src/util/input_file.cpp
  src/util/number_text.cpp
  src/util/output_transaction.cpp)
target_include_directories(regolith_util PUBLIC include)
add_library(regolith_integrate
  src/integrate/trajectory.cpp)
target_include_directories(regolith_integrate PUBLIC include)
target_link_libraries(regolith_integrate PUBLIC Boost::headers)

add_library(regolith_model
  src/model/parameters.cpp
  src/model/eq12_closed_form.cpp
  src/model/eq12_depth_lanes.cpp
  src/model/eq12_depth_block_base.cpp
  src/model/eq12_duration.cpp
  src/model/drag_law.cpp
  src/model/table1_laws.cpp
  src/model/prediction.cpp
  src/model/input_ranges.cpp
  src/model/synthetic_trace.cpp
  src/model/predict_inputs.cpp)
target_include_directories(regolith_model PUBLIC include)
# Lane arithmetic (src/model/depth_lanes.h, src/dem/pair_block_impl.h) rounds alike in every
# instruction set only if no multiply and add are fused. Its loops are compiled for the baseline
# and, with GCC on x86-64, for the AVX2 and AVX-512 levels; the file that picks one when the
# library loads is told, by the levels_define definition, that the wider two are there.
set(REGOLITH_LANE_OPTIONS -ffp-contract=off -Wno-psabi)
set(REGOLITH_X86_LEVELS OFF)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(REGOLITH_X86_LEVELS ON)
endif()
function(regolith_lane_levels target base_files v3_file v4_file chooser_file levels_define)
  set_source_files_properties(${base_files} PROPERTIES COMPILE_OPTIONS "${REGOLITH_LANE_OPTIONS}")
  if(REGOLITH_X86_LEVELS)
    target_sources(${target} PRIVATE ${v3_file} ${v4_file})
    set_source_files_properties(${v3_file} PROPERTIES COMPILE_OPTIONS "${REGOLITH_LANE_OPTIONS};-march=x86-64-v3")
    set_source_files_properties(${v4_file} PROPERTIES COMPILE_OPTIONS "${REGOLITH_LANE_OPTIONS};-march=x86-64-v4")
    set_source_files_properties(${chooser_file} PROPERTIES COMPILE_DEFINITIONS ${levels_define})
  endif()
endfunction()
# The depth's column loop (eq12_depth_lanes.cpp picks it, and computes single cases by lanes too).
regolith_lane_levels(regolith_model "src/model/eq12_depth_lanes.cpp;src/model/eq12_depth_block_base.cpp"
  src/model/eq12_depth_block_v3.cpp src/model/eq12_depth_block_v4.cpp src/model/eq12_depth_lanes.cpp
  REGOLITH_DEPTH_X86_LEVELS)
target_link_libraries(regolith_model PUBLIC regolith_integrate regolith_util Boost::headers)

add_library(regolith_inversion
  src/inversion/grid_posterior.cpp
  src/inversion/joint_model.cpp
  src/inversion/uniform_errors.cpp
  src/inversion/adaptive_grid.cpp
  src/inversion/posterior_1d.cpp
  src/inversion/site_grid.cpp
  src/inversion/solve.cpp
  src/inversion/inputs.cpp
  src/inversion/posterior_flags.cpp
  src/inversion/coverage.cpp
  src/inversion/forecast.cpp
  src/inversion/ensemble_sampler.cpp
  src/inversion/sample_posterior.cpp
  src/inversion/laplace_fit.cpp
  src/inversion/calibration_fit.cpp)
target_include_directories(regolith_inversion PUBLIC include)
# Eigen, Ceres and NLopt are used inside the layer only: no public header includes them.
target_link_libraries(regolith_inversion PUBLIC regolith_model
  PRIVATE Eigen3::Eigen Ceres::ceres NLopt::nlopt)

add_library(regolith_cases
  src/cases/toml_fields.cpp
  src/cases/case_file.cpp
  src/cases/case_table.cpp
  src/cases/constants_file.cpp
  src/cases/sensitivity.cpp)
target_include_directories(regolith_cases PUBLIC include)
target_link_libraries(regolith_cases PUBLIC regolith_model regolith_util PRIVATE toml11::toml11)

# The embedded DEM (docs/dem.md): uses the model only to size its scenes.
add_library(regolith_dem
  src/dem/contact.cpp
  src/dem/simulation.cpp
  src/dem/worker_pool.cpp
  src/dem/pair_block.cpp
  src/dem/pair_block_base.cpp
  src/dem/scene.cpp
  src/dem/bed.cpp
  src/dem/impact.cpp
  src/dem/liggghts_deck.cpp
  src/dem/liggghts_run.cpp)
# The bead-bead contact kernel (src/dem/pair_block.h), picked by pair_block.cpp.
regolith_lane_levels(regolith_dem src/dem/pair_block_base.cpp src/dem/pair_block_v3.cpp
  src/dem/pair_block_v4.cpp src/dem/pair_block.cpp REGOLITH_PAIR_X86_LEVELS)
target_include_directories(regolith_dem PUBLIC include)
target_link_libraries(regolith_dem PUBLIC regolith_model regolith_util PRIVATE Threads::Threads)
# The contact kernel takes five square roots a contact: without errno the compiler emits the
# hardware instruction alone, not a call guarded by a branch (results are unchanged: sqrt of a
# negative number never occurs, and would give NaN either way).
target_compile_options(regolith_dem PRIVATE -fno-math-errno)
add_library(regolith_telemetry
  src/telemetry/trace_reader.cpp
  src/telemetry/butterworth.cpp
  src/telemetry/filter_trace.cpp
  src/telemetry/onset_arrest.cpp
  src/telemetry/pinned_integration.cpp
  src/telemetry/measure.cpp)
target_include_directories(regolith_telemetry PUBLIC include)
target_link_libraries(regolith_telemetry PUBLIC regolith_model regolith_util)

# Compositions of layers that do not know each other (a trace's measurement inverted): client
# code shared by the command line and the Python module, not installed. Position independent,
# for the Python module.
add_library(regolith_compose STATIC
  src/compose/telemetry_inversion.cpp)
target_include_directories(regolith_compose PUBLIC include)
target_link_libraries(regolith_compose PUBLIC regolith_inversion regolith_telemetry regolith_util)
set_target_properties(regolith_compose PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The commands are no library to build on: linked into the executable (and the tests) only.
add_library(regolith_cli STATIC
  src/cli/command_table.cpp
  src/cli/output.cpp
  src/cli/invert_command.cpp
  src/cli/invert_report.cpp
  src/cli/gnuplot.cpp
  src/cli/sbc_command.cpp
  src/cli/demo_command.cpp
  src/cli/progress.cpp
  src/cli/predict_command.cpp
  src/cli/cases_command.cpp
  src/cli/case_forecast.cpp
  src/cli/forecast_command.cpp
  src/cli/forecast_plots.cpp
  src/cli/sweep_range.cpp
  src/cli/calibrate_command.cpp
  src/cli/caveats_output.cpp
  src/cli/calibration_data.cpp
  src/cli/sensitivity_command.cpp
  src/cli/csv.cpp
  src/cli/dem_command.cpp
  src/cli/dem_telemetry.cpp
  src/cli/telemetry_command.cpp
  src/cli/sbc_trace.cpp)
target_include_directories(regolith_cli PUBLIC include)
target_link_libraries(regolith_cli PUBLIC regolith_util regolith_model regolith_inversion regolith_cases
  regolith_dem regolith_telemetry regolith_compose Boost::program_options Threads::Threads
  nlohmann_json::nlohmann_json)

add_executable(regolith src/cli/main.cpp)
target_link_libraries(regolith PRIVATE regolith_cli)

include(cmake/install.cmake)
if(REGOLITH_PYTHON)
  add_subdirectory(python)
endif()
include(cmake/package.cmake)

if(REGOLITH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(REGOLITH_FUZZ)
  add_subdirectory(fuzz)
endif()

if(REGOLITH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
