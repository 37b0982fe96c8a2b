// Where each inversion method breaks, measured (docs/inversion.md, "Where the methods break"):
// six stress cases on the JointModel posterior, each inverted by grid (1-D) or a uniform 2-D
// tensor grid, mcmc and lsq, the 95 % bounds compared with a converged reference, and what each
// method reports there. Output: a markdown table.
//
// Cases (the paper's 1 kg, 10 cm sphere, Phobos g 0.0057 m/s^2, 0.1 m/s, 1400 kg/m^3 known):
//  skewed      depth sigma 5 mm on 6.5 cm (25 deg), no nuisance: a skewed angle posterior;
//  bound       depth made at 58 deg, sigma 20 %: the 60 deg prior bound cuts the posterior;
//  spike_at_bound  depth made at 62 deg, sigma 1 %: beyond the prior, all mass in a thin layer
//              against the 60 deg bound;
//  ridge       angle and density both free, one depth to 1 % or 0.1 %: a narrow curved ridge
//              (MODEL-NOTES "Sensitivity"); reference: a 4000 x 4000 tensor grid;
//  near_mg     prior 5:60 deg, depth made at 6 deg (f_o / m g = 1.06), sigma 5 %: the depth's
//              sensitivity to the angle blows up as f_o -> m g (no arrest below 5.67 deg).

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
#include "regolith/inversion/site_grid.h"
#include "regolith/model/eq12_closed_form.h"

namespace regolith_bench {

namespace {

using namespace regolith::inversion;

struct Bounds {
  double lo = 0.0, hi = 0.0;
};

std::string join(const regolith::util::Caveats& c) {
  const std::string s = c.joined_flags(", ");
  return s.empty() ? "none" : s;
}

// Depth at angle phi [deg] for the Phobos sphere at 0.1 m/s (model layer).
double depth_at(double phi_deg, double rho) {
  using namespace regolith;
  model::Projectile p;
  p.mass_kg = 1.0;
  p.diameter_m = 0.1;
  model::Material m;
  m.friction_angle_rad = phi_deg * 3.14159265358979323846 / 180.0;
  m.bulk_density_kgpm3 = rho;
  const auto d = model::physical_drag(p, m, 0.0057, model::ScalingConstants{});
  return model::depth_scaled(model::scaled(d), model::froude_number(0.1, 0.0057, 0.1)) * 0.1;
}

SiteProblem site_with_depth(double depth_m, double sigma_m) {
  SiteProblem s = phobos_site(sigma_m, 0.0);
  s.impacts[0].obs.depth_m = depth_m;
  s.impacts[0].obs.depth_sigma_m = sigma_m;
  return s;
}

// Equal-tailed 95 % bounds of the friction angle from a uniform n x n midpoint grid of the
// JointModel density over both priors (both free).
Bounds tensor_grid(const JointModel& m, int n, long* evaluations) {
  const auto& c = m.coordinates();
  std::vector<double> logp(static_cast<std::size_t>(n) * n), marg(n, 0.0);
  double top = -INFINITY;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double th[2] = {c[0].lo + (i + 0.5) / n * (c[0].hi - c[0].lo),
                            c[1].lo + (j + 0.5) / n * (c[1].hi - c[1].lo)};
      logp[i * n + j] = m.log_density(th);
      top = std::max(top, logp[i * n + j]);
    }
  *evaluations = static_cast<long>(n) * n;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) marg[i] += std::exp(logp[i * n + j] - top);
  std::vector<double> cdf(n + 1, 0.0);
  for (int i = 0; i < n; ++i) cdf[i + 1] = cdf[i] + marg[i];
  auto q = [&](double p) {
    const double t = p * cdf[n];
    int i = 0;
    while (i < n - 1 && cdf[i + 1] < t) ++i;
    const double f = marg[i] > 0.0 ? (t - cdf[i]) / marg[i] : 0.5;
    return c[0].lo + (i + f) / n * (c[0].hi - c[0].lo);
  };
  return {q(0.025), q(0.975)};
}

void row(std::FILE* out, const char* scenario, const char* method, const Bounds& b,
         const Bounds& ref, const std::string& flags, const std::string& note) {
  const double err = std::max(std::abs(b.lo - ref.lo), std::abs(b.hi - ref.hi));
  std::fprintf(out, "| %s | %s | [%.3f, %.3f] | [%.3f, %.3f] | %.3g | %s | %s |\n", scenario,
               method, b.lo, b.hi, ref.lo, ref.hi, err / (ref.hi - ref.lo), flags.c_str(),
               note.c_str());
  std::fflush(out);
}

std::string mcmc_note(const McmcPosterior& r) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "tau %.0f steps, %ld steps, acceptance %.2f",
                r.chain.max_autocorrelation_time_steps, r.chain.steps, r.chain.acceptance_fraction);
  return buf;
}

std::string lsq_note(const LaplaceFit& f) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "cond(J^T J) %.2g; profile drops %.2f %.2f %.2f %.2f",
                f.condition_number, f.profile_drop[0][0], f.profile_drop[0][1],
                f.profile_drop[0][2], f.profile_drop[0][3]);
  return buf;
}

void one_d(std::FILE* out, const char* name, const SiteProblem& s) {
  const Problem gp = grid_problem(s);
  GridOptions ref_opt;
  ref_opt.panels = 512;
  const Posterior ref = grid_posterior(gp, ref_opt);
  const Bounds rb{ref.ci95_lo, ref.ci95_hi};
  const Posterior g = grid_posterior(gp);
  row(out, name, "grid", {g.ci95_lo, g.ci95_hi}, rb, join(g.caveats), "reference: grid at 512 panels");
  const JointModel m(s);
  std::mt19937_64 rng(1);
  const McmcPosterior r = sample_posterior(m, EnsembleOptions{}, rng);
  row(out, name, "mcmc", {r.parameters[0].ci95_lo, r.parameters[0].ci95_hi}, rb,
      join(r.parameters[0].caveats), mcmc_note(r));
  const LaplaceFit f = laplace_fit(m);
  row(out, name, "lsq", {f.parameters[0].ci95_lo, f.parameters[0].ci95_hi}, rb,
      join(f.parameters[0].caveats), lsq_note(f));
}

}  // namespace

int write_method_failures(const std::string& path) {
  std::FILE* out = std::fopen(path.c_str(), "w");
  if (!out) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    return 1;
  }
  std::fprintf(out, "| case | method | 95 %% bounds [deg] | reference [deg] | error / ref. width | "
                    "flags | diagnostics |\n|---|---|---|---|---|---|---|\n");
  one_d(out, "skewed", phobos_site(0.005, 0.0));
  const double z58 = depth_at(58.0, 1400.0);
  one_d(out, "bound", site_with_depth(z58, 0.2 * z58));
  const double z62 = depth_at(62.0, 1400.0);
  one_d(out, "spike_at_bound", site_with_depth(z62, 0.01 * z62));
  {
    const double z6 = depth_at(6.0, 1400.0);
    SiteProblem s = site_with_depth(z6, 0.05 * z6);
    s.friction_angle_prior = {5.0, 60.0};
    one_d(out, "near_mg", s);
  }
  for (double rel : {0.01, 0.001}) {
    const double z30 = depth_at(30.0, 1400.0);
    SiteProblem s = site_with_depth(z30, rel * z30);
    s.solve_for = FreeSet::both;
    const JointModel m(s);
    long evals = 0;
    const Bounds ref = tensor_grid(m, 4000, &evals);
    const std::string name = std::string("ridge ") + (rel > 0.005 ? "1 %" : "0.1 %");
    for (int n : {17, 65, 257, 2000}) {
      const Bounds b = tensor_grid(m, n, &evals);
      const std::string method = "2-D grid " + std::to_string(n) + "^2";
      row(out, name.c_str(), method.c_str(), b, ref, "-",
          "uniform tensor grid of the joint density; reference 4000^2");
    }
    {
      // The site grid regolith invert --method grid uses: zoomed coarse passes, then each
      // marginal by nested adaptive quadrature.
      const long before = m.evaluations();
      const SitePosterior g = site_grid_posterior(m);
      const std::string note = "site grid (nested adaptive marginals), " +
                               std::to_string(m.evaluations() - before) + " evaluations";
      row(out, name.c_str(), "grid (site grid)", {g.parameters[0].ci95_lo, g.parameters[0].ci95_hi},
          ref, join(g.caveats), note);
    }
    std::mt19937_64 rng(1);
    const McmcPosterior r = sample_posterior(m, EnsembleOptions{}, rng);
    row(out, name.c_str(), "mcmc", {r.parameters[0].ci95_lo, r.parameters[0].ci95_hi}, ref,
        join(r.parameters[0].caveats), mcmc_note(r));
    const LaplaceFit f = laplace_fit(m);
    row(out, name.c_str(), "lsq", {f.parameters[0].ci95_lo, f.parameters[0].ci95_hi}, ref,
        join(f.parameters[0].caveats), lsq_note(f));
  }
  std::fclose(out);
  return 0;
}

}  // namespace regolith_bench
