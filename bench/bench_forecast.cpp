// The forecast's cost (docs/forecast.md, "Speed"): 2,000 draws of the MMX rover case
// (mission_cases/mmx-rover.toml, depth sigma 1 cm, duration sigma 5 %) on two threads, the
// friction angle with the density known exactly (arg 0: depth alone, 1: with the duration), the
// same with the shipped density spread as a nuisance (2, 3), and both parameters with the
// duration (4).

#include <benchmark/benchmark.h>

#include <cmath>

#include "regolith/inversion/forecast.h"

namespace {

using namespace regolith::inversion;

ForecastSetting rover(long variant) {
  constexpr double kPi = 3.14159265358979323846;
  ForecastSetting s;
  s.projectile.mass_kg = 25.0;
  s.projectile.diameter_m = 0.44;
  s.projectile.area_m2 = kPi * 0.44 * 0.44 / 4.0;
  s.projectile.density_kgpm3 = 25.0 / 0.059292;
  s.gravity_mps2 = 0.006;
  s.speed_mps = {0.5, 0.0};
  s.friction_angle_range = {30.0, 50.0};
  s.bulk_density_range = {1300.0, 2400.0};
  // The shipped +/- 30 % range as its standard deviation, (max - min) / sqrt(12).
  s.bulk_density_kgpm3 = {1850.0, variant == 2 || variant == 3 ? 1100.0 / std::sqrt(12.0) : 0.0};
  s.depth_sigma = {0.01, false};
  if (variant % 2 == 1 || variant == 4) s.duration_sigma = NoiseSigma{0.05, true};
  if (variant == 4) s.solve_for = FreeSet::both;
  return s;
}

void BM_forecast_2000_draws(benchmark::State& state) {
  const ForecastSetting s = rover(state.range(0));
  ForecastOptions o;
  o.draws = 2000;
  o.threads = 2;
  for (auto _ : state) {
    const ForecastResult r = forecast(s, o);
    benchmark::DoNotOptimize(r.parameters[0].width68_mean);
  }
  const char* labels[] = {"angle, depth", "angle, depth+duration", "angle, depth, density spread",
                          "angle, depth+duration, density spread", "both, depth+duration"};
  state.SetLabel(labels[state.range(0)]);
}
BENCHMARK(BM_forecast_2000_draws)->DenseRange(0, 4)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
