# Benchmarks (Google Benchmark) and the work-precision table; see docs/performance.md.
# Built when REGOLITH_BUILD_BENCHMARKS=ON (the top-level CMakeLists.txt finds `benchmark`).
#
# One binary, so that every peer is measured in the same run:
#   regolith_bench [--benchmark_filter=...]     closed forms, ODE trajectories and their peers
#   regolith_bench --work-precision=FILE.csv    the table behind docs/figures/work-precision.png
#   regolith_bench --inversion-accuracy=FILE.csv  the table behind docs/figures/inversion-accuracy.png
#   regolith_bench --method-failures=FILE.md      where each inversion method breaks (docs/inversion.md)
add_executable(regolith_bench
  bench_main.cpp
  bench_closed_form.cpp
  bench_ode.cpp
  work_precision.cpp
  bench_inversion.cpp
  bench_forecast.cpp
  inversion_accuracy.cpp
  method_failures.cpp
  bench_dem.cpp)
target_link_libraries(regolith_bench PRIVATE regolith_model regolith_inversion regolith_dem benchmark::benchmark)

# The regolith side of bench/emcee_crosscheck.py: quantiles, diagnostics and timing as JSON.
add_executable(regolith_mcmc_crosscheck mcmc_crosscheck.cpp)
target_link_libraries(regolith_mcmc_crosscheck PRIVATE regolith_inversion)

# Telemetry: 1e6 samples measured, a 1e6-row file read (docs/telemetry.md).
target_sources(regolith_bench PRIVATE bench_telemetry.cpp)
target_link_libraries(regolith_bench PRIVATE regolith_telemetry)
target_include_directories(regolith_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
