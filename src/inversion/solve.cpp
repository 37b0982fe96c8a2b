#include "regolith/inversion/solve.h"

#include <boost/math/policies/error_handling.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "regolith/inversion/posterior_flags.h"
#include "regolith/model/prediction.h"
#include "regolith/inversion/quantiles.h"

namespace regolith::inversion {
namespace {

// A sampler's or fit's per-parameter summaries in the common form; flags and messages merged.
SitePosterior from_parameters(const SiteProblem& site, const std::vector<Posterior>& params) {
  SitePosterior post;
  post.solve_for = site.solve_for;
  for (const auto& p : params) {
    const bool phi = p.target == Target::friction_angle;
    post.parameters.push_back(
        parameter_summary(p, phi ? site.friction_angle_prior : site.bulk_density_prior));
    post.method = p.method;
    post.nuisance = p.nuisance;
    post.caveats.merge(p.caveats);
  }
  return post;
}

// The sampler's density for a figure or a density file: a histogram of the first coordinate.
std::vector<PosteriorSample> histogram(const std::vector<double>& samples, int dim, int bins) {
  const std::size_t n = samples.size() / dim;
  double lo = samples[0], hi = samples[0];
  for (std::size_t i = 0; i < n; ++i) {
    lo = std::min(lo, samples[i * dim]);
    hi = std::max(hi, samples[i * dim]);
  }
  if (!(hi > lo)) return {{lo, std::numeric_limits<double>::infinity(), 1.0}};
  std::vector<double> count(bins, 0.0);
  const double w = (hi - lo) / bins;
  for (std::size_t i = 0; i < n; ++i)
    count[std::min(bins - 1, static_cast<int>((samples[i * dim] - lo) / w))] += 1.0;
  std::vector<PosteriorSample> out;
  double cum = 0.0;
  for (int b = 0; b < bins; ++b) {
    cum += count[b] / n;
    out.push_back({lo + (b + 0.5) * w, count[b] / (n * w), cum - 0.5 * count[b] / n});
  }
  return out;
}

// The Laplace approximation's density (a Gaussian of the fit's sd at the MAP) over its 95 % band
// widened to 4 sd, clipped to the prior; renormalized there.
std::vector<PosteriorSample> laplace_curve(const ParameterSummary& p, double sd) {
  if (!(sd > 0.0) || !std::isfinite(sd)) return {};
  const double a = std::max(p.prior.lo, p.map - 4 * sd), b = std::min(p.prior.hi, p.map + 4 * sd);
  std::vector<PosteriorSample> out;
  const int n = 401;
  double z = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = a + (b - a) * i / (n - 1);
    const double d = std::exp(-0.5 * std::pow((x - p.map) / sd, 2));
    out.push_back({x, d, 0.0});
  }
  double cum = 0.0;
  for (int i = 1; i < n; ++i) z += 0.5 * (out[i].density + out[i - 1].density) * (out[i].x - out[i - 1].x);
  for (int i = 0; i < n; ++i) {
    if (i > 0) cum += 0.5 * (out[i].density + out[i - 1].density) * (out[i].x - out[i - 1].x);
    out[i].cdf = cum / z;
  }
  for (auto& o : out) o.density /= z;
  return out;
}

void flag_too_few_observables(const SiteProblem& site, SitePosterior& post) {
  // Every method: with both free, fewer than two observables cannot separate them (the site
  // grid may have said so already, in its own words).
  if (site.solve_for == FreeSet::both && observable_count(site) < 2 &&
      !post.caveats.has(util::Flag::degenerate))
    post.caveats.raise(util::Flag::degenerate,
                       "one depth cannot separate friction angle from bulk density "
                       "(MODEL-NOTES \"Sensitivity\"); add a duration or impacts at other "
                       "Froude numbers");
}

// Any impact beyond the Froude numbers the model was tested at (nominal inputs): the interval is
// an extrapolation. The warning that gives the number is the report's.
void flag_beyond_tested_froude(const SiteProblem& site, SitePosterior& post) {
  for (const Impact& im : site.impacts)
    if (im.velocity_mps.value / std::sqrt(site.gravity_mps2.value * im.diameter_m.value) >
        model::kTestedFroudeMax)
      post.caveats.raise(util::Flag::beyond_tested_froude);
}

SitePosterior solve_grid(const SiteProblem& site, const SolveOptions& o) {
  if (o.grid_rule == GridRule::adaptive) {
    AdaptiveGridOptions a;
    a.grid = o.grid.grid;
    a.grid.progress = o.progress;
    return adaptive_grid_posterior(JointModel(site), a);
  }
  if (is_single_impact_problem(site)) {
    const Problem p = single_impact_problem(site);
    GridOptions g = o.grid.grid;
    g.nuisance_points = o.grid.nuisance_points;
    g.progress = o.progress;
    return from_single_impact(p, grid_posterior(p, g), g.curve_points);
  }
  SiteGridOptions g = o.grid;
  g.progress = o.progress;
  return site_grid_posterior(JointModel(site), g);
}

SitePosterior solve_mcmc(const SiteProblem& site, const SolveOptions& o, McmcPosterior* chain) {
  std::mt19937_64 rng(o.seed);
  const JointModel model(site);
  EnsembleOptions mcmc = o.mcmc;
  mcmc.progress = o.progress;
  McmcPosterior m = sample_posterior(model, mcmc, rng);
  SitePosterior post = from_parameters(site, m.parameters);
  const auto& c = m.chain;
  post.diagnostics = {{"walkers", double(c.walkers), true},
                      {"steps", double(c.steps), true},
                      {"burn_in_steps", double(c.burn_in_steps), true},
                      {"acceptance_fraction", c.acceptance_fraction, false},
                      {"autocorrelation_time_steps", c.max_autocorrelation_time_steps, false}};
  for (int k = 0; k < model.free_dimension(); ++k) {
    const auto& cs = c.coordinates[k];
    const std::string pre = post.parameters[k].name + "_";
    post.diagnostics.push_back({pre + "effective_sample_size", cs.effective_sample_size, false});
    post.diagnostics.push_back({pre + "split_rhat", cs.split_rhat, false});
  }
  post.evaluations = c.evaluations;
  if (model.free_dimension() == 1) post.curve = histogram(c.samples, c.dimension, 60);
  if (chain) *chain = std::move(m);
  return post;
}

SitePosterior solve_lsq(const SiteProblem& site, const SolveOptions& o) {
  const JointModel model(site);
  const LaplaceFit f = laplace_fit(model, o.lsq);
  SitePosterior post = from_parameters(site, f.parameters);
  post.diagnostics = {{"condition_number", f.condition_number, false}};
  post.evaluations = f.evaluations;
  flag_inconsistency(f.min_chi2, observable_count(site) - model.free_dimension(), post);
  if (model.free_dimension() == 1) post.curve = laplace_curve(post.parameters[0], f.sd[0]);
  return post;
}

}  // namespace

const char* method_name(Method m) {
  switch (m) {
    case Method::grid: return "grid";
    case Method::mcmc: return "mcmc";
    case Method::lsq: return "lsq";
  }
  return "grid";
}

std::optional<Method> method_named(std::string_view name) {
  for (Method m : {Method::grid, Method::mcmc, Method::lsq})
    if (name == method_name(m)) return m;
  return std::nullopt;
}

std::string SolveOptions::check() const {
  if (std::string bad = grid.check(); !bad.empty()) return bad;
  switch (method) {
    case Method::grid: return "";
    case Method::mcmc: return mcmc.check();
    case Method::lsq: return lsq.check();
  }
  return "";
}

SitePosterior solve(const SiteProblem& site, const SolveOptions& opt, McmcPosterior* chain) {
  const std::string bad = opt.check();
  if (!bad.empty()) throw std::invalid_argument(std::string(method_name(opt.method)) + " options: " + bad);
  SitePosterior post;
  try {
    switch (opt.method) {
      case Method::grid: post = solve_grid(site, opt); break;
      case Method::mcmc: post = solve_mcmc(site, opt, chain); break;
      case Method::lsq: post = solve_lsq(site, opt); break;
    }
  } catch (const std::domain_error& e) {
    // Boost's domain, overflow and evaluation errors: a NaN or an overflow inside a special
    // function or quadrature, at inputs the accepted ranges let through.
    throw ArithmeticBreakdown(e.what());
  } catch (const std::overflow_error& e) {
    throw ArithmeticBreakdown(e.what());
  } catch (const boost::math::evaluation_error& e) {
    throw ArithmeticBreakdown(e.what());
  }
  flag_too_few_observables(site, post);
  flag_beyond_tested_froude(site, post);
  return post;
}

bool is_single_impact_problem(const SiteProblem& s) {
  if (s.solve_for == FreeSet::both || s.impacts.size() != 1) return false;
  if (s.gravity_mps2.sigma > 0.0) return false;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (s.constants.covariance[a][b] != 0.0) return false;
  const auto& im = s.impacts[0];
  return !(im.mass_kg.sigma > 0.0) && !(im.diameter_m.sigma > 0.0);
}

Problem single_impact_problem(const SiteProblem& s) {
  const auto& im = s.impacts[0];
  Problem p;
  const bool phi = s.solve_for == FreeSet::friction_angle;
  p.target = phi ? Target::friction_angle : Target::bulk_density;
  p.known.projectile.mass_kg = im.mass_kg.value;
  p.known.projectile.diameter_m = im.diameter_m.value;
  p.known.projectile.area_m2 = im.area_m2;
  p.known.projectile.density_kgpm3 = im.projectile_density_kgpm3;
  p.known.gravity_mps2 = s.gravity_mps2.value;
  const double speed_scale = std::sqrt(s.gravity_mps2.value * im.diameter_m.value);
  p.known.froude = im.velocity_mps.value / speed_scale;
  p.known.froude_sigma = im.velocity_mps.sigma / speed_scale;
  p.known.property = phi ? s.bulk_density_kgpm3.value : s.friction_angle_deg.value;
  p.known.property_sigma = phi ? s.bulk_density_kgpm3.sigma : s.friction_angle_deg.sigma;
  p.known.constants = s.constants.value;
  p.obs = im.obs;
  p.prior = phi ? s.friction_angle_prior : s.bulk_density_prior;
  return p;
}

SiteProblem one_impact_site(Target target, const Prior& prior, const Measured& known,
                            double gravity_mps2, const model::Projectile& projectile,
                            const std::string& label) {
  SiteProblem s;
  const bool phi = target == Target::friction_angle;
  s.solve_for = phi ? FreeSet::friction_angle : FreeSet::bulk_density;
  (phi ? s.friction_angle_prior : s.bulk_density_prior) = prior;
  (phi ? s.bulk_density_kgpm3 : s.friction_angle_deg) = known;
  s.gravity_mps2 = {gravity_mps2, 0.0};
  Impact im;
  im.label = label;
  im.mass_kg = {projectile.mass_kg, 0.0};
  im.diameter_m = {projectile.diameter_m, 0.0};
  im.area_m2 = projectile.area_m2;
  im.projectile_density_kgpm3 = projectile.density_kgpm3;
  s.impacts.push_back(im);
  return s;
}

SiteProblem site_of(const Problem& p) {
  SiteProblem s = one_impact_site(p.target, p.prior, {p.known.property, p.known.property_sigma},
                                  p.known.gravity_mps2, p.known.projectile, "the impact");
  s.constants.value = p.known.constants;
  Impact& im = s.impacts[0];
  const double speed_scale = std::sqrt(p.known.gravity_mps2 * p.known.projectile.diameter_m);
  im.velocity_mps = {p.known.froude * speed_scale, p.known.froude_sigma * speed_scale};
  im.obs = p.obs;
  return s;
}

ParameterSummary parameter_summary(const Posterior& p, const Prior& prior) {
  ParameterSummary ps;
  ps.name = p.target == Target::friction_angle ? "friction_angle" : "bulk_density";
  ps.unit = target_unit(p.target);
  assign_summary(ps, p);
  ps.prior = prior;
  return ps;
}

SitePosterior from_single_impact(const Problem& p, const Posterior& post, int curve_points) {
  SitePosterior s;
  const bool phi = p.target == Target::friction_angle;
  s.solve_for = phi ? FreeSet::friction_angle : FreeSet::bulk_density;
  s.method = post.method;
  s.nuisance = post.nuisance;
  s.parameters.push_back(parameter_summary(post, p.prior));
  s.caveats = post.caveats;
  s.min_chi2 = post.min_chi2;
  s.chi2_dof = post.min_chi2 ? 1 : 0;
  s.evaluations = post.evaluations;
  s.reachable_depth_lo_m = post.reachable_depth_lo_m;
  s.reachable_depth_hi_m = post.reachable_depth_hi_m;
  if (curve_points > 0) s.curve = posterior_curve(p, post, curve_points);
  return s;
}

}  // namespace regolith::inversion
