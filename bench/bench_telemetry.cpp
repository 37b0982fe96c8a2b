// Telemetry throughput (docs/telemetry.md): a 1e6-sample trace filtered, integrated and measured,
// and a 1e6-row CSV file read and validated. The trace is the tests' synthetic Eq. 12 impact
// (1 % noise, 0.5 % bias, grain-scale force) at g = 0.001 m/s^2 sampled at 50 kHz.
#include <random>
#include <benchmark/benchmark.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

#include "regolith/telemetry/measure.h"
#include "telemetry/synthetic_trace.h"

namespace {

using namespace regolith::telemetry;

struct Fixture {
  test::SyntheticSpec spec;
  test::Synthetic synthetic;
  std::string csv, path;
  Trace trace;
  ReadOptions read;
  MeasureOptions measure;
  Fixture() {
    spec.gravity_mps2 = 0.001;
    spec.sample_rate_hz = 5e4;
    spec.post_tstar = 0.0;   // sized below to 1e6 rows
    synthetic = test::synthesize(spec);
    // Pad with rest samples to exactly 1e6 rows (the sensor model of synthesize: noise, bias).
    std::mt19937_64 rng(3);
    std::normal_distribution<double> nd;
    const double dt = 1.0 / spec.sample_rate_hz, sigma = spec.noise_rel * synthetic.a_peak_mps2;
    const double bias = spec.bias_rel * synthetic.a_peak_mps2;
    while (synthetic.t_s.size() < 1000000) {
      synthetic.t_s.push_back(synthetic.t_s.size() * dt);
      synthetic.column.push_back(bias + sigma * nd(rng));
    }
    synthetic.t_s.resize(1000000);
    synthetic.column.resize(1000000);
    csv = synthetic.csv();
    path = "/tmp/regolith_bench_trace_" + std::to_string(::getpid()) + ".csv";
    std::ofstream(path) << csv;
    read = test::foreign(spec);
    trace = parse_trace(csv, "bench", read);
    measure = test::options(spec);
  }
  ~Fixture() { std::remove(path.c_str()); }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_telemetry_measure_1e6(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) {
    Measurement m = regolith::telemetry::measure(f.trace, f.measure);
    benchmark::DoNotOptimize(m.z_stop_m);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(f.trace.t_s.size()));
}
BENCHMARK(BM_telemetry_measure_1e6)->Unit(benchmark::kMillisecond);

void BM_telemetry_read_file_1e6(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) {
    Trace t = read_trace_file(f.path, f.read);
    benchmark::DoNotOptimize(t.a_mps2.data());
  }
  state.SetItemsProcessed(state.iterations() * 1000000L);
  state.SetBytesProcessed(state.iterations() * static_cast<long>(f.csv.size()));
}
BENCHMARK(BM_telemetry_read_file_1e6)->Unit(benchmark::kMillisecond);

}  // namespace
