// Interval accuracy against time for the three inversion methods (issue 3 "Speed"): the error of
// the 95 % bounds against a converged grid reference, for the grid at 1 ... 128 Gauss-Legendre
// panels, the ensemble sampler at 125 ... 16000 steps of 32 walkers (error: RMS over 8 seeds), and
// the Laplace fit, on two Phobos cases (bench/inversion_cases.h): speed known to 5 % with depth
// sigma 1 mm (near-Gaussian) or 5 mm (skewed).
//
// Output: CSV, one row a method, case and setting; drawn by tools/inversion-accuracy.sh.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "inversion_cases.h"
#include "regolith/inversion/ensemble_sampler.h"
#include "regolith/inversion/grid_posterior.h"
#include "regolith/inversion/laplace_fit.h"

namespace regolith_bench {

namespace {

using namespace regolith::inversion;

// Mean wall time of f over repeats adding up to at least 50 ms (one run at least).
template <class F>
double seconds_per_call(F&& f) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  long n = 0;
  double elapsed = 0.0;
  do {
    f();
    ++n;
    elapsed = std::chrono::duration<double>(clock::now() - t0).count();
  } while (elapsed < 0.05);
  return elapsed / static_cast<double>(n);
}

double bound_error(const Posterior& p, const Posterior& ref) {
  return std::max(std::abs(p.ci95_lo - ref.ci95_lo), std::abs(p.ci95_hi - ref.ci95_hi));
}

}  // namespace

int write_inversion_accuracy(const std::string& path) {
  std::FILE* out = std::fopen(path.c_str(), "w");
  if (!out) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    return 1;
  }
  std::fprintf(out, "method,case,setting,seconds,error95_deg,error95_rel_width\n");
  const struct {
    const char* name;
    double depth_sigma_m;
  } cases[] = {{"sigma_z_1mm", 0.001}, {"sigma_z_5mm", 0.005}};
  for (const auto& c : cases) {
    const SiteProblem site = phobos_site(c.depth_sigma_m, 0.05);
    const Problem gp = grid_problem(site);
    GridOptions ref_opt;
    ref_opt.panels = 512;
    ref_opt.nuisance_points = 60;
    const Posterior ref = grid_posterior(gp, ref_opt);
    const double width = ref.ci95_hi - ref.ci95_lo;
    auto row = [&](const char* method, const std::string& setting, double s, double err) {
      std::fprintf(out, "%s,%s,%s,%.6e,%.6e,%.6e\n", method, c.name, setting.c_str(), s, err,
                   err / width);
      std::fflush(out);
    };
    for (int panels : {1, 2, 4, 8, 16, 32, 64, 128}) {
      GridOptions o;
      o.panels = panels;
      Posterior p;
      const double s = seconds_per_call([&] { p = grid_posterior(gp, o); });
      row("grid", "panels=" + std::to_string(panels), s, bound_error(p, ref));
    }
    const JointModel m(site);
    for (long steps : {125L, 250L, 500L, 1000L, 2000L, 4000L, 8000L, 16000L}) {
      EnsembleOptions o;
      o.steps = steps;
      o.max_steps = steps;
      o.extend = false;
      double sum2 = 0.0, time = 0.0;
      const int seeds = 8;
      for (int seed = 1; seed <= seeds; ++seed) {
        std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
        const auto t0 = std::chrono::steady_clock::now();
        const McmcPosterior r = sample_posterior(m, o, rng);
        time += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double e = bound_error(r.parameters[0], ref);
        sum2 += e * e;
      }
      row("mcmc", "steps=" + std::to_string(steps), time / seeds, std::sqrt(sum2 / seeds));
    }
    LaplaceFit f;
    const double s = seconds_per_call([&] { f = laplace_fit(m); });
    row("lsq", "laplace", s, bound_error(f.parameters[0], ref));
  }
  std::fclose(out);
  return 0;
}

}  // namespace regolith_bench
