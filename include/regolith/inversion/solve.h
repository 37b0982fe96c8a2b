// The inversion's front door: one site's posterior by the chosen method, in the one summary every
// method gives (SitePosterior: quantiles per free parameter, caveats, diagnostics, the density for
// a figure). `regolith invert`, `telemetry --invert` and the Python module call it, so that the
// choice of method, the merging of per-parameter results and the flags every method shares are
// made in one place.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "regolith/inversion/adaptive_grid.h"
#include "regolith/inversion/ensemble_sampler.h"
#include "regolith/inversion/grid_posterior.h"
#include "regolith/inversion/laplace_fit.h"
#include "regolith/inversion/site_grid.h"

namespace regolith::inversion {

enum class Method {
  grid,   // deterministic quadrature (docs/inversion.md, "Grid method"): the reference
  mcmc,   // affine-invariant ensemble sampler over the free parameters and every nuisance
  lsq,    // least squares (Ceres) with a Laplace band, checked against the profile
};
const char* method_name(Method m);                       // "grid", "mcmc", "lsq"
std::optional<Method> method_named(std::string_view name);

// How the grid integrates the nuisances.
enum class GridRule {
  // One impact with independent errors and one free parameter: the single-impact grid
  // (grid_posterior); anything else: the site grid (site_grid_posterior).
  automatic,
  // Gauss-Hermite laid about the nuisances' mode at each value of the free parameter
  // (adaptive_grid_posterior): for observations far more precise than the nuisances' priors or
  // correlated with them, as a measured trace makes them. One free parameter only.
  adaptive,
};

struct SolveOptions {
  Method method = Method::grid;
  GridRule grid_rule = GridRule::automatic;
  SiteGridOptions grid;        // the grid's options; grid.grid is the 1-D quadrature's
  EnsembleOptions mcmc;
  std::uint64_t seed = 1;      // the sampler's generator: a seed reproduces the run bit for bit
  LaplaceOptions lsq;
  // Called now and then with (done, expected) by long solves (two parameters on the grid, the
  // sampler). Empty: nothing is reported.
  std::function<void(long, long)> progress;

  // "" when valid, else one line naming the field (the grid's and the chosen method's checks).
  std::string check() const;
};

// A special function or quadrature met a non-finite value at inputs the accepted ranges let
// through: the arithmetic does not hold there. A result of the inputs, not a defect.
struct ArithmeticBreakdown : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The posterior of `site` by opt.method. Every method's result carries `degenerate` when both
// parameters are free and fewer than two observables were measured. With mcmc and `chain`, the
// sampler's kept samples are left there (for a samples file).
// Throws NoPosterior (no parameter value gives a finite likelihood), GridTooLarge (the grid
// cannot integrate the nuisances: use mcmc), std::invalid_argument (invalid options, or a problem
// the method does not take) and ArithmeticBreakdown.
SitePosterior solve(const SiteProblem& site, const SolveOptions& opt,
                    McmcPosterior* chain = nullptr);

// True when `site` is the single-impact, one-parameter case the specialized grid handles
// (nuisances: the speed and the known property only), and its Problem.
bool is_single_impact_problem(const SiteProblem& s);
Problem single_impact_problem(const SiteProblem& s);
// The converse: a single-impact Problem as a one-impact site (its speed from Fr sqrt(g D)).
SiteProblem site_of(const Problem& p);
// A site of one impact, `label`, of `projectile` (mass, diameter and any area or density taken as
// exact) under the gravity, solving for `target` within `prior` with the other property `known`;
// the impact's speed and observations are the caller's to fill in (site_of, and the trace's
// composition in compose/telemetry_inversion.h).
SiteProblem one_impact_site(Target target, const Prior& prior, const Measured& known,
                            double gravity_mps2, const model::Projectile& projectile,
                            const std::string& label);

// One parameter's quantiles from a method's Posterior summary, under its prior.
ParameterSummary parameter_summary(const Posterior& p, const Prior& prior);

// The single-impact grid's result in the common form, with its density curve on curve_points
// points (0: none).
SitePosterior from_single_impact(const Problem& p, const Posterior& post, int curve_points);

}  // namespace regolith::inversion
