// One-parameter inversion of a penetration depth (and optionally a collision duration) for the
// regolith's friction angle or bulk density: a Gaussian likelihood on the exact Eq. 12 closed
// forms, a uniform prior, nuisance parameters marginalized by Gauss-Hermite quadrature, and a
// deterministic adaptive quadrature of the posterior (docs/inversion.md).
#pragma once

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "regolith/inversion/quantiles.h"
#include "regolith/model/parameters.h"
#include "regolith/util/caveats.h"

namespace regolith::inversion {

enum class Target { friction_angle, bulk_density };
const char* target_name(Target t);   // "friction-angle", "bulk-density"
const char* target_unit(Target t);   // "deg", "kg/m^3"

// Uniform prior range of the free parameter, in its unit (degrees or kg/m^3).
struct Prior {
  double lo = 0.0;
  double hi = 0.0;
};
Prior default_prior(Target t);   // 10:60 deg, 300:3500 kg/m^3

// What was measured. Depth from first contact (DESIGN.md); duration compared with the model's
// t_stop_vstar (the v* < 1e-2 criterion a measurement uses).
struct Observation {
  double depth_m = 0.0;
  double depth_sigma_m = 0.0;                 // > 0
  std::optional<double> duration_s;
  std::optional<double> duration_sigma_s;     // > 0 when duration_s is set
};

// What is known. A sigma of 0 means exactly known; a positive sigma makes the quantity a
// Gaussian nuisance parameter (truncated to its physical range) that is marginalized.
struct Known {
  model::Projectile projectile;
  double gravity_mps2 = 0.0;
  double froude = 0.0;                        // impact Froude number v / sqrt(g D)
  double froude_sigma = 0.0;                  // velocity sigma / sqrt(g D)
  double property = 0.0;                      // the fixed property: rho_g [kg/m^3] or phi [deg]
  double property_sigma = 0.0;
  model::ScalingConstants constants;
};

struct Problem {
  Target target = Target::friction_angle;
  Known known;
  Observation obs;
  Prior prior;
};

// How the nuisance parameters are integrated: a tensor Gauss-Hermite rule, or, for the one
// nuisance that moves the observables by many observation sigmas, adaptive Gauss-Hermite (nodes
// centred on the mode of the integrand and scaled by its curvature, found per likelihood call),
// with plain Gauss-Hermite on the other.
enum class NuisanceAxis { none, froude, property };
struct NuisanceRule {
  int points_froude = 1;
  int points_property = 1;
  NuisanceAxis adaptive = NuisanceAxis::none;
};

struct GridOptions {
  int panels = 8;              // Gauss-Legendre panels over the support of the posterior, at first
  int max_panels = 512;        // the most the refinement may make
  // A panel is halved while what its degree-9 interpolant misses exceeds this share of the mass.
  double panel_tolerance = 1e-7;
  int nuisance_points = 0;     // Gauss-Hermite points per nuisance; 0: chosen from the problem
  double tail_log_drop = 40;   // support ends where log posterior is this far below its maximum
  bool quantiles = true;       // false: only the MAP, support and integral (nested marginals)
  // Samples of the normalized 1-D density and its CDF kept for a figure or a CSV (about 11
  // likelihood evaluations each: 401 cost ten times the summary's own ~300-450); 0: none.
  int curve_points = 401;
  // Called every 16 likelihood evaluations of the quadrature with (done, expected), expected
  // about 450 and raised when passed. Empty: nothing is reported.
  std::function<void(long, long)> progress;

  std::string check() const;   // "" when valid, else a line naming the field
};

struct PosteriorSample {
  double x = 0.0;        // parameter value (deg or kg/m^3)
  double density = 0.0;  // normalized posterior density [1/unit]
  double cdf = 0.0;
};

struct Posterior : Summary {
  Target target = Target::friction_angle;
  std::string method = "grid";
  std::string nuisance;                      // "none" or "gauss-hermite ..."
  util::Caveats caveats;                     // flags (docs/inversion.md) and their messages
  double reachable_depth_lo_m = 0.0;         // depths the prior range reaches (nominal inputs)
  double reachable_depth_hi_m = 0.0;         // +infinity when part of the prior has no arrest
  std::optional<double> min_chi2;            // with a duration: least chi^2 over x and nuisances
                                             // (nuisance prior terms included), 1 dof
  double support_lo = 0.0, support_hi = 0.0; // where the posterior mass lies (tail cut)
  long evaluations = 0;                      // likelihood evaluations
  // Differential entropy of the posterior [nats], -int p ln p (ln of the parameter's unit).
  double entropy_nats = 0.0;
  NuisanceRule rule;                         // the nuisance quadrature used
};

// Raised when the posterior does not exist (no parameter in the prior range gives a finite
// likelihood, e.g. the whole range predicts no arrest).
struct NoPosterior : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The log likelihood of the free parameter, nuisances marginalized, Gaussian normalization
// included.
class Likelihood {
 public:
  Likelihood(const Problem& p, const NuisanceRule& rule);
  Likelihood(const Problem& p, int points_froude, int points_property)
      : Likelihood(p, NuisanceRule{points_froude, points_property, NuisanceAxis::none}) {}
  double log_likelihood(double x) const;
  // Noise-free forward model at nominal inputs (sigmas ignored), SI.
  double depth_m(double x) const;
  double duration_vstar_s(double x) const;
  double log_normalization() const { return log_norm_; }   // log of the Gaussian prefactors
  // The free parameter's values in (lo, hi) where one nuisance node's impact passes from regime
  // I to II: there the depth and the duration are continuous with their slope but not their
  // curvature, and a quadrature panel should end there. Empty for the adaptive rule (its nodes
  // move with x) or when the plain rule has more than max_breaks node pairs.
  std::vector<double> regime_breaks(double lo, double hi, int max_breaks = 64) const;
  long evaluations() const { return evaluations_; }
  // Adaptive mode searches (one per adaptive integral), and those that hit kModeSearchBudget
  // (their integral then uses the best point found, an approximation).
  long searches() const { return searches_; }
  long capped_searches() const { return capped_searches_; }
  // The log likelihood returned by each call in which a search was capped (to tell the tails,
  // where a capped search costs nothing, from the peak, where it shapes the posterior).
  const std::vector<double>& capped_call_values() const { return capped_call_values_; }
  // Forward-model evaluations one adaptive mode search may spend: Gauss-Newton with
  // backtracking takes 20-36 (median, 99th percentile, measured on depth sigmas of 1e-7 to
  // 1e-5 relative) where the integrand is near a Gaussian, and hundreds or thousands only where
  // the data lie far outside what the model reaches.
  static constexpr int kModeSearchBudget = 100;

 private:
  double inner_log_integral(double x, double outer) const;
  Problem p_;
  NuisanceAxis adaptive_ = NuisanceAxis::none;
  std::vector<double> fr_nodes_, fr_weights_, k_nodes_, k_weights_;   // log weights
  std::vector<double> agh_x_, agh_logw_;   // adaptive axis: standard nodes, log weights
  double log_truncation_ = 0.0;            // log P(adaptive nuisance in its physical range)
  double log_norm_ = 0.0;
  mutable long evaluations_ = 0;
  mutable long searches_ = 0;
  mutable long capped_searches_ = 0;
  mutable std::vector<double> capped_call_values_;
};

// Gauss-Hermite nodes and weights for the weight exp(-x^2), n points (n >= 1).
void gauss_hermite(int n, std::vector<double>& nodes, std::vector<double>& weights);

// The posterior on the prior range. Throws NoPosterior as above.
Posterior grid_posterior(const Problem& p, const GridOptions& opt = {});

// The posterior density on `n` evenly spaced points of its support (for --posterior files); a
// single point of infinite density when the support is narrower than the doubles resolve.
std::vector<PosteriorSample> posterior_curve(const Problem& p, const Posterior& post, int n,
                                             const GridOptions& opt = {});

}  // namespace regolith::inversion
