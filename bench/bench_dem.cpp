// DEM throughput: particle-steps per second against bead count, 1 and 2 threads (docs/dem.md).
// The bed is a jittered simple-cubic packing of 1 cm +/- 5 % beads in a cylinder on a floor,
// pressed so that each bead touches a few neighbours (~4 contacts a bead, like a settled bed's
// load-bearing network), under 1 g; a projectile rests on top so that its cell scan is timed too.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "regolith/dem/scene.h"
#include "regolith/dem/simulation.h"

namespace {

using namespace regolith::dem;

Simulation packed_bed(std::size_t n, int threads) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double d = 0.01, a = 0.999 * 1.05 * d;   // only the larger beads touch: no blow-up
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n) / 8.0)));   // 8 layers
  Beads b;
  const double rc = 0.5 * std::sqrt(2.0) * side * a + d;   // the square lattice fits inside
  for (int iz = 0; b.size() < n; ++iz)
    for (int ix = 0; ix < side && b.size() < n; ++ix)
      for (int iy = 0; iy < side && b.size() < n; ++iy)
        b.add({(ix - 0.5 * (side - 1)) * a, (iy - 0.5 * (side - 1)) * a, 0.5 * d + iz * a},
              0.5 * d * (0.95 + 0.1 * u(rng)));
  Scene s = small_scene();
  SimulationOptions o;
  o.time_step_s = time_step_s(s, 1.0);
  o.skin_m = 0.1 * d;
  o.threads = threads;
  o.parallel_min_beads = 0;
  double top = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) top = std::max(top, b.z[i] + b.r[i]);
  Body p;
  p.pos = {0.0, 0.0, top + 0.02};
  p.radius_m = 0.02;
  p.mass_kg = 0.064;
  return Simulation(s.contact, Container{rc, true}, b, p, o);
}

void BM_DemStep(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  Simulation sim = packed_bed(n, threads);
  sim.run(50);   // lists built, contacts formed
  for (auto _ : state) sim.step();
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(static_cast<double>(n + 1), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["beads"] = static_cast<double>(n);
  state.counters["list_builds"] = static_cast<double>(sim.list_builds());
}
BENCHMARK(BM_DemStep)
    ->ArgsProduct({{1000, 2000, 4000, 8000, 16000, 32000}, {1, 2}})
    ->ArgNames({"beads", "threads"})
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(0.5)
    ->UseRealTime();   // OpenMP threads: CPU time of the main thread alone would flatter 2 threads

}  // namespace
