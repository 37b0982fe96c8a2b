// Throughput of the two sampling-free and sampling inversion methods on the JointModel posterior
// (issue 3 "Speed"): ensemble-sampler likelihood evaluations per second on one core, depth only
// and with a duration observed, and the time of one Laplace (lsq) fit. The Phobos case of
// bench/inversion_cases.h, depth sigma 5 mm, speed known to 5 % (a sampled nuisance).

#include <benchmark/benchmark.h>

#include <random>

#include "inversion_cases.h"
#include "regolith/inversion/ensemble_sampler.h"
#include "regolith/inversion/laplace_fit.h"

namespace {

using namespace regolith::inversion;

// Arg 0: depth only; 1: depth and duration (5 %). A fixed 1000-step run of 32 walkers.
void BM_mcmc_evaluations(benchmark::State& state) {
  const bool duration = state.range(0) == 1;
  const JointModel m(regolith_bench::phobos_site(0.005, 0.05, duration ? 0.05 : 0.0));
  EnsembleOptions o;
  o.steps = 1000;
  o.max_steps = 1000;
  o.extend = false;
  const double start[2] = {25.0, 0.0};
  const std::vector<double> x0(start, start + 2), scale = {1.0, 1.0};
  const LogDensityFn f = [&m](const double* th) { return m.log_density(th); };
  long evaluations = 0;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    std::mt19937_64 rng(seed++);
    const EnsembleResult r = run_ensemble(f, x0, scale, o, rng);
    evaluations += r.evaluations;
    benchmark::DoNotOptimize(r.coordinates[0].median);
  }
  state.SetItemsProcessed(evaluations);   // items/s = likelihood evaluations per second
  state.SetLabel(duration ? "depth+duration" : "depth");
}
BENCHMARK(BM_mcmc_evaluations)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The log density alone, for the sampler's overhead per evaluation.
void BM_joint_log_density(benchmark::State& state) {
  const bool duration = state.range(0) == 1;
  const JointModel m(regolith_bench::phobos_site(0.005, 0.05, duration ? 0.05 : 0.0));
  double th[2] = {25.0, 0.0};
  for (auto _ : state) {
    th[0] = th[0] < 30.0 ? th[0] + 1e-3 : 20.0;
    benchmark::DoNotOptimize(m.log_density(th));
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(duration ? "depth+duration" : "depth");
}
BENCHMARK(BM_joint_log_density)->Arg(0)->Arg(1);

// Arg 0: depth only; 1: depth and duration.
void BM_lsq_fit(benchmark::State& state) {
  const bool duration = state.range(0) == 1;
  const JointModel m(regolith_bench::phobos_site(0.005, 0.05, duration ? 0.05 : 0.0));
  for (auto _ : state) {
    const LaplaceFit f = laplace_fit(m);
    benchmark::DoNotOptimize(f.map[0]);
  }
  state.SetLabel(duration ? "depth+duration" : "depth");
}
BENCHMARK(BM_lsq_fit)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
