// The affine-invariant ensemble sampler (Goodman & Weare 2010, Commun. Appl. Math. Comput. Sci. 5,
// 65, "stretch move" with a = 2), updated in two halves as emcee does (Foreman-Mackey et al. 2013,
// PASP 125, 306): each half moves against the other half's current positions, so the chain is a
// valid Markov chain and each half could be evaluated in parallel. Written here because no Debian
// C++ library carries it; the move is a few dozen lines.
//
// Generic over a log density (a callable; -inf outside the support, NaN an error), with an adapter
// for the JointModel posterior (sample_posterior) that summarizes each free parameter like the
// grid's Posterior and carries the chain diagnostics (docs/inversion.md, "MCMC").
#pragma once

#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "regolith/inversion/grid_posterior.h"
#include "regolith/inversion/joint_model.h"
#include "regolith/inversion/quantiles.h"

namespace regolith::inversion {

// log density at theta (dimension() doubles); -inf where the density is zero.
using LogDensityFn = std::function<double(const double* theta)>;

struct EnsembleOptions {
  int walkers = 32;                 // even, >= 2 x dimension (raised to that when smaller)
  double stretch_a = 2.0;           // scale of the stretch move, z in [1/a, a] with g(z) ~ 1/sqrt(z)
  long steps = 2000;                // first run, steps per walker (burn-in included)
  long max_steps = 40000;           // cap on the steps per walker, extensions included
  bool extend = true;               // extend (doubling) until 50 tau after burn-in or the cap
  double tau_multiple = 50.0;       // the chain must be this many autocorrelation times long
  double burn_in_tau = 5.0;         // burn-in discarded: this many tau of the first estimate
  double window_c = 5.0;            // Sokal's automatic window: smallest M with M >= c tau(M)
  double init_ball = 0.1;           // start ball radius, in units of each coordinate's scale
  // Called now and then with (steps done, steps planned so far) per walker; the plan grows when
  // the chain is extended. Empty: nothing is reported.
  std::function<void(long, long)> progress;

  // "" when valid, else a line naming the field (every options struct's check()).
  std::string check() const;
};

// Integrated autocorrelation time of coordinate `coord` of a chain stored as
// chain[(step * walkers + walker) * dim + coord], as emcee 3's integrated_time: the normalized
// autocorrelation function of each walker's series (mean removed, the 1/n biased estimator),
// averaged over walkers, tau(M) = 1 + 2 sum_{t=1..M} rho(t), with the smallest window M >= c tau(M)
// (Sokal 1997). Returns tau in steps; `window` receives M.
double integrated_autocorrelation_time(const std::vector<double>& chain, long steps, int walkers,
                                       int dim, int coord, double c = 5.0, long* window = nullptr);

// Split R-hat (Gelman et al. 2013, BDA3 Sect. 11.4) of coordinate `coord`: each walker's series
// cut in two halves, the 2 x walkers half-chains compared (between- vs within-chain variance).
double split_rhat(const std::vector<double>& chain, long steps, int walkers, int dim, int coord);

// map: the coordinate at the highest-density sample seen.
struct CoordinateSummary : Summary {
  std::string name;
  double mean = 0.0, sd = 0.0;
  double min = 0.0, max = 0.0;      // of the kept samples
  double autocorrelation_time_steps = 0.0;   // tau, in steps of the ensemble
  long window_steps = 0;                     // Sokal window M
  double effective_sample_size = 0.0;       // kept steps x walkers / tau
  double split_rhat = 0.0;
};

struct EnsembleResult {
  int dimension = 0;
  int walkers = 0;
  long steps = 0;                 // steps per walker run in all
  long burn_in_steps = 0;         // discarded from the front
  long kept_steps = 0;            // steps - burn_in_steps
  // Kept samples, step-major: samples[(s * walkers + w) * dimension + k] is coordinate k of
  // walker w at step burn_in_steps + s; log_density[s * walkers + w] is its log density.
  std::vector<double> samples;
  std::vector<double> log_density;
  std::vector<double> map_point;  // highest-density point seen (burn-in included)
  double map_log_density = 0.0;
  double acceptance_fraction = 0.0;   // accepted moves / proposals, kept steps
  std::vector<CoordinateSummary> coordinates;   // one per coordinate
  double max_autocorrelation_time_steps = 0.0;
  bool chain_too_short = false;   // kept_steps < tau_multiple x max tau
  bool hit_step_cap = false;      // extension stopped by max_steps
  long evaluations = 0;           // log density calls
  std::string message;            // why the chain is too short, "" otherwise
};

// Runs the sampler from walkers drawn in a ball around `start` (each coordinate k at
// start[k] + init_ball * scale[k] * N(0,1), redrawn until the density there is positive). The
// generator is used for nothing else, in a fixed order, so a seed reproduces the run bit for bit.
// Throws std::invalid_argument for invalid options or a start with zero density, and
// std::domain_error when the log density returns NaN.
EnsembleResult run_ensemble(const LogDensityFn& log_density, const std::vector<double>& start,
                            const std::vector<double>& scale, const EnsembleOptions& opt,
                            std::mt19937_64& rng);

// The JointModel posterior by the ensemble sampler.
struct McmcPosterior {
  // One per free parameter (JointModel coordinate order: friction angle, then bulk density), the
  // grid's summary struct: method "mcmc", nuisance "sampled jointly: <names>", median, map (the
  // highest-density sample), equal-tailed ci68 / ci95, support_lo/hi = kept sample range, flags
  // `chain_too_short`, `at_prior_bound`, `unconstrained`, with messages. reachable_depth_*,
  // min_chi2 and rule are left at their defaults (the caller has them from the grid's checks).
  std::vector<Posterior> parameters;
  EnsembleResult chain;                 // diagnostics and the kept samples
  std::vector<Coordinate> coordinates;  // names and bounds of the sample columns
  std::vector<double> start;            // where the ball was centred
};

// Start: `start` when given (dimension() values), else the best of a scan of the free coordinates
// (65 points per axis, nuisances at 0), with each coordinate's scale from the curvature of the log
// density there (capped at a tenth of the prior width / 1 for a nuisance).
// Throws NoPosterior when no start with a positive density is found.
McmcPosterior sample_posterior(const JointModel& model, const EnsembleOptions& opt,
                               std::mt19937_64& rng, const std::vector<double>* start = nullptr);

}  // namespace regolith::inversion
