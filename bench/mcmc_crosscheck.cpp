// The regolith side of the emcee cross-check (bench/emcee_crosscheck.py): samples the Phobos
// depth posterior of bench/inversion_cases.h (friction angle free, speed a 5 % nuisance) with the
// ensemble sampler at a fixed length, and prints as one JSON object the problem's inputs, the
// sampler's quantiles, diagnostics and wall time, and the grid's quantiles and density at them
// (for the Monte Carlo error of a quantile).
//
//   regolith_mcmc_crosscheck [--depth-sigma M] [--velocity-rel-sigma R] [--walkers N]
//                            [--steps N] [--seed S]

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

#include "inversion_cases.h"
#include "regolith/inversion/ensemble_sampler.h"
#include "regolith/inversion/grid_posterior.h"

namespace {

using namespace regolith::inversion;

double density_at(const std::vector<PosteriorSample>& c, double x) {
  for (std::size_t i = 1; i < c.size(); ++i)
    if (c[i].x >= x) {
      const double t = (x - c[i - 1].x) / (c[i].x - c[i - 1].x);
      return c[i - 1].density + t * (c[i].density - c[i - 1].density);
    }
  return c.back().density;
}

}  // namespace

int main(int argc, char** argv) {
  double depth_sigma = 0.005, vel_rel = 0.05;
  long steps = 5000, seed = 1;
  int walkers = 32;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const char* v = argv[i + 1];
    if (k == "--depth-sigma") depth_sigma = std::atof(v);
    else if (k == "--velocity-rel-sigma") vel_rel = std::atof(v);
    else if (k == "--steps") steps = std::atol(v);
    else if (k == "--walkers") walkers = std::atoi(v);
    else if (k == "--seed") seed = std::atol(v);
    else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 2;
    }
  }
  const SiteProblem site = regolith_bench::phobos_site(depth_sigma, vel_rel);
  const JointModel m(site);
  EnsembleOptions o;
  o.walkers = walkers;
  o.steps = steps;
  o.max_steps = steps;
  o.extend = false;
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
  const auto t0 = std::chrono::steady_clock::now();
  const McmcPosterior r = sample_posterior(m, o, rng);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Problem gp = regolith_bench::grid_problem(site);
  const Posterior g = grid_posterior(gp);
  const auto curve = posterior_curve(gp, g, 4001);
  const Posterior& p = r.parameters[0];
  const CoordinateSummary& c = r.chain.coordinates[0];
  const auto& im = site.impacts[0];
  std::printf("{\n");
  std::printf("  \"mass_kg\": %.17g, \"diameter_m\": %.17g, \"gravity_mps2\": %.17g,\n",
              im.mass_kg.value, im.diameter_m.value, site.gravity_mps2.value);
  std::printf("  \"velocity_mps\": %.17g, \"velocity_sigma_mps\": %.17g,\n", im.velocity_mps.value,
              im.velocity_mps.sigma);
  std::printf("  \"bulk_density_kgpm3\": %.17g, \"prior_deg\": [%.17g, %.17g],\n",
              site.bulk_density_kgpm3.value, site.friction_angle_prior.lo,
              site.friction_angle_prior.hi);
  std::printf("  \"alpha\": %.17g, \"eta\": %.17g, \"z1_ratio\": %.17g,\n",
              site.constants.value.alpha, site.constants.value.eta, site.constants.value.z1_ratio);
  std::printf("  \"depth_m\": %.17g, \"depth_sigma_m\": %.17g, \"truth_deg\": 25,\n",
              im.obs.depth_m, im.obs.depth_sigma_m);
  std::printf("  \"walkers\": %d, \"steps\": %ld, \"burn_in_steps\": %ld, \"seed\": %ld,\n",
              r.chain.walkers, r.chain.steps, r.chain.burn_in_steps, seed);
  std::printf("  \"levels\": [0.025, 0.15865525393145707, 0.5, 0.8413447460685429, 0.975],\n");
  std::printf("  \"mcmc_quantiles_deg\": [%.10g, %.10g, %.10g, %.10g, %.10g],\n", p.ci95_lo,
              p.ci68_lo, p.median, p.ci68_hi, p.ci95_hi);
  std::printf("  \"mcmc_tau_steps\": %.6g, \"mcmc_ess\": %.6g, \"mcmc_acceptance\": %.6g,\n",
              c.autocorrelation_time_steps, c.effective_sample_size, r.chain.acceptance_fraction);
  std::printf("  \"mcmc_evaluations\": %ld, \"mcmc_seconds\": %.6g,\n", r.chain.evaluations,
              seconds);
  std::printf("  \"grid_quantiles_deg\": [%.10g, %.10g, %.10g, %.10g, %.10g],\n", g.ci95_lo,
              g.ci68_lo, g.median, g.ci68_hi, g.ci95_hi);
  std::printf("  \"grid_density_at_quantiles\": [%.10g, %.10g, %.10g, %.10g, %.10g],\n",
              density_at(curve, g.ci95_lo), density_at(curve, g.ci68_lo),
              density_at(curve, g.median), density_at(curve, g.ci68_hi),
              density_at(curve, g.ci95_hi));
  std::printf("  \"flags\": \"%s\"\n}\n", p.caveats.flags().empty() ? "" : std::string(regolith::util::flag_name(p.caveats.flags()[0])).c_str());
  return 0;
}
