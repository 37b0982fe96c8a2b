// Throughput of the Eq. 12 closed forms over the tested parameter box (DESIGN.md "Numbers this
// project is held to"), with Boost's lambert_w0 alone on the same count of arguments as the speed
// ceiling of the depth.
//
// The batch: 1e6 cases drawn with a fixed seed, built through physical_drag() / scaled() exactly
// as a user's input would be: m 0.1-100 kg, D 0.02-1 m, g 1e-5-10 m/s^2 (log-uniform), Fr 0-15,
// phi 15-50 deg, rho_g 500-2500 kg/m^3 (uniform), sphere of the given mass and diameter.
// `regime` = all | I | II | no_arrest selects the cases of one regime (drawn until 1e6 of it).

#include <benchmark/benchmark.h>

#include <boost/math/special_functions/lambert_w.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "regolith/model/eq12_closed_form.h"
#include "regolith/model/eq12_duration.h"
#include "regolith/model/parameters.h"
#include "regolith/model/prediction.h"

namespace {

using regolith::model::Regime;
using regolith::model::ScaledDrag;

constexpr std::size_t kBatch = 1'000'000;
constexpr double kPi = 3.14159265358979323846;

struct Case {
  regolith::model::Eq12Drag si;
  ScaledDrag s;
  double froude;
  Regime regime;
};

enum class Pick { all = 0, I = 1, II = 2, no_arrest = 3 };
const char* pick_name(Pick p) {
  switch (p) {
    case Pick::all: return "all";
    case Pick::I: return "I";
    case Pick::II: return "II";
    case Pick::no_arrest: return "no_arrest";
  }
  return "?";
}

std::vector<Case> make_batch(Pick pick) {
  std::mt19937_64 rng(20220901u);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto log_uniform = [&](double lo, double hi) {
    return std::exp(std::log(lo) + unit(rng) * (std::log(hi) - std::log(lo)));
  };
  std::vector<Case> batch;
  batch.reserve(kBatch);
  while (batch.size() < kBatch) {
    regolith::model::Projectile p;
    p.mass_kg = log_uniform(0.1, 100.0);
    p.diameter_m = log_uniform(0.02, 1.0);
    const double g = log_uniform(1e-5, 10.0);
    const double fr = 15.0 * unit(rng);
    regolith::model::Material mat;
    mat.friction_angle_rad = (15.0 + 35.0 * unit(rng)) * kPi / 180.0;
    mat.bulk_density_kgpm3 = 500.0 + 2000.0 * unit(rng);
    Case c;
    c.si = regolith::model::physical_drag(p, mat, g);
    c.s = regolith::model::scaled(c.si);
    c.froude = fr;
    c.regime = regolith::model::regime_of(c.s, fr);
    if (pick == Pick::all || static_cast<int>(c.regime) + 1 == static_cast<int>(pick))
      batch.push_back(c);
  }
  return batch;
}

// Built once per regime selection and kept for the whole run.
const std::vector<Case>& batch(Pick pick) {
  static std::vector<Case> cache[4];
  auto& b = cache[static_cast<int>(pick)];
  if (b.empty()) b = make_batch(pick);
  return b;
}

void add_mix(benchmark::State& state, const std::vector<Case>& b) {
  double n[3] = {0, 0, 0};
  for (const Case& c : b) n[static_cast<int>(c.regime)] += 1.0;
  state.counters["frac_I"] = n[0] / b.size();
  state.counters["frac_II"] = n[1] / b.size();
  state.counters["frac_no_arrest"] = n[2] / b.size();
}

// The Lambert W argument of each case's regime I root, beta p e^{-beta q} (MODEL-NOTES), clamped
// to [-1/e, 1e300] (regime II and no-arrest cases would otherwise fall outside W0's domain).
std::vector<double> lambert_arguments(const std::vector<Case>& b) {
  std::vector<double> x;
  x.reserve(b.size());
  for (const Case& c : b) {
    const double k = c.s.F / c.s.Z1;
    const double eps = 2.0 * c.s.H / k;
    const double B = 2.0 * c.s.H * c.s.H * c.froude * c.froude / k;
    double a = (B - 1.0 - eps) * std::exp(-1.0 - eps);
    if (!(a > -1.0 / 2.718281828459045)) a = -1.0 / 2.718281828459045;
    if (!(a < 1e300)) a = 1e300;
    x.push_back(a);
  }
  return x;
}

void BM_depth_scaled(benchmark::State& state) {
  const Pick pick = static_cast<Pick>(state.range(0));
  const auto& b = batch(pick);
  for (auto _ : state) {
    for (const Case& c : b) benchmark::DoNotOptimize(regolith::model::depth_scaled(c.s, c.froude));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(b.size()));
  state.SetLabel(pick_name(pick));
  add_mix(state, b);
}
BENCHMARK(BM_depth_scaled)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

// The same cases as columns through depth_scaled_lanes (vector lanes, the processor's best
// instruction set), and one at a time through its single-case form.
void BM_depth_scaled_lanes_columns(benchmark::State& state) {
  const Pick pick = static_cast<Pick>(state.range(0));
  const auto& b = batch(pick);
  std::vector<double> F, H, Z1, fr, z(b.size());
  for (const Case& c : b) F.push_back(c.s.F), H.push_back(c.s.H), Z1.push_back(c.s.Z1), fr.push_back(c.froude);
  for (auto _ : state) {
    regolith::model::depth_scaled_lanes(F.data(), H.data(), Z1.data(), fr.data(), z.data(), b.size());
    benchmark::DoNotOptimize(z.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(b.size()));
  state.SetLabel(pick_name(pick));
  add_mix(state, b);
}
BENCHMARK(BM_depth_scaled_lanes_columns)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

void BM_depth_scaled_lanes_one(benchmark::State& state) {
  const Pick pick = static_cast<Pick>(state.range(0));
  const auto& b = batch(pick);
  for (auto _ : state) {
    for (const Case& c : b) benchmark::DoNotOptimize(regolith::model::depth_scaled_lanes(c.s, c.froude));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(b.size()));
  state.SetLabel(pick_name(pick));
  add_mix(state, b);
}
BENCHMARK(BM_depth_scaled_lanes_one)->Arg(0)->Unit(benchmark::kMillisecond);

void BM_lambert_w0_peer(benchmark::State& state) {
  const Pick pick = static_cast<Pick>(state.range(0));
  const std::vector<double> x = lambert_arguments(batch(pick));
  for (auto _ : state) {
    for (double a : x) benchmark::DoNotOptimize(boost::math::lambert_w0(a));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(x.size()));
  state.SetLabel(pick_name(pick));
}
BENCHMARK(BM_lambert_w0_peer)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The slower functions are timed one case per iteration, cycling through the batch.
template <class F>
void cycle(benchmark::State& state, const std::vector<Case>& b, F&& f) {
  std::size_t i = 0;
  for (auto _ : state) {
    f(b[i]);
    if (++i == b.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
  add_mix(state, b);
}

void BM_duration_scaled(benchmark::State& state) {
  const Pick pick = static_cast<Pick>(state.range(0));
  cycle(state, batch(pick), [](const Case& c) {
    benchmark::DoNotOptimize(regolith::model::duration_scaled(c.s, c.froude));
  });
  state.SetLabel(pick_name(pick));
}
BENCHMARK(BM_duration_scaled)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_duration_vstar_scaled(benchmark::State& state) {
  const Pick pick = static_cast<Pick>(state.range(0));
  cycle(state, batch(pick), [](const Case& c) {
    benchmark::DoNotOptimize(regolith::model::duration_vstar_scaled(c.s, c.froude));
  });
  state.SetLabel(pick_name(pick));
}
BENCHMARK(BM_duration_vstar_scaled)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_predict_eq12(benchmark::State& state) {
  const Pick pick = static_cast<Pick>(state.range(0));
  cycle(state, batch(pick), [](const Case& c) {
    auto p = regolith::model::predict_eq12(c.si, c.froude);
    benchmark::DoNotOptimize(p);
  });
  state.SetLabel(pick_name(pick));
}
BENCHMARK(BM_predict_eq12)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

}  // namespace
