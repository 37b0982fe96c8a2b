// The grid method on a JointModel: one or two free parameters (friction angle and/or bulk
// density), any number of impacts on the same surface, and the nuisances (known property,
// gravity, correlated constants, each impact's speed, mass and diameter) integrated out by tensor
// Gauss-Hermite quadrature, the shared ones outside and each impact's own inside, since the
// impacts are independent given the shared ones (docs/inversion.md, "Sites and two parameters").
#pragma once

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "regolith/inversion/joint_model.h"
#include "regolith/inversion/posterior_1d.h"
#include "regolith/inversion/quantiles.h"

namespace regolith::inversion {

// Quantiles of one free parameter.
struct ParameterSummary : Summary {
  std::string name;      // "friction_angle" or "bulk_density"
  std::string unit;      // "deg" or "kg/m^3"
  Prior prior;
};

// A 1-D marginal's quantiles under a parameter's name, unit and prior (the MAP its own).
ParameterSummary parameter_summary(const Summary1d& s, std::string name, std::string unit, Prior prior);

struct SitePosterior {
  FreeSet solve_for = FreeSet::friction_angle;
  std::string method = "grid";
  std::string nuisance;                    // the quadrature used, e.g. "gauss-hermite 9 points ..."
  std::vector<ParameterSummary> parameters;   // one per free parameter
  util::Caveats caveats;                   // flags (docs/inversion.md) and their messages
  std::optional<double> min_chi2;          // least chi^2 over all coordinates (prior terms in)
  int chi2_dof = 0;                        // observables minus free parameters
  long evaluations = 0;
  // Single-impact problems: the depths the prior range reaches at nominal inputs (hi +inf when
  // part of the prior has no arrest).
  std::optional<double> reachable_depth_lo_m, reachable_depth_hi_m;
  // Method-specific numbers for the report (e.g. MCMC: autocorrelation time, ESS, R-hat);
  // `count` marks an integer (walkers, steps), written as one.
  struct Diagnostic {
    std::string name;
    double value = 0.0;
    bool count = false;
  };
  std::vector<Diagnostic> diagnostics;

  // The density, for --posterior and --plot: 1-D on `curve`; 2-D on the tensor grid
  // x_nodes (first parameter) by y_nodes (second), row-major in x, normalized so that its
  // integral over the box is 1, plus each parameter's marginal.
  std::vector<PosteriorSample> curve;
  std::vector<double> x_nodes, y_nodes, density;
  std::vector<std::vector<PosteriorSample>> marginals;
};

struct SiteGridOptions {
  GridOptions grid;          // 1-D quadrature settings, shared with grid_posterior
  int nuisance_points = 0;   // Gauss-Hermite points per nuisance; 0: chosen from the problem
  long max_nodes = 4096;     // largest tensor rule (shared, and per impact) the grid accepts
  // Model evaluations the grid may spend: a problem estimated beyond it is refused up front
  // (GridTooLarge), and the run stops at 3x it (about 2.3 us each with a duration: 8e6 is
  // about 20 s on one core).
  double max_evaluations = 8e6;
  int coarse_2d = 33;        // points per axis of each 2-D coarse pass
  int panels_2d = 16;        // Gauss-Legendre panels per axis of the figure's 2-D grid (8 points each)
  // Worker threads for two free parameters (the coarse passes, the tensor grid's rows and the two
  // nested marginals); one parameter runs on the calling thread. The result is the same at any
  // count.
  int threads = 1;
  // Called now and then with (done, total): two free parameters in stages (the coarse passes,
  // the rows of the tensor grid, the two nested marginals), one in model evaluations against
  // the estimate. Empty: nothing is reported.
  std::function<void(long, long)> progress;

  std::string check() const;   // "" when valid, else a line naming the field (grid's too)
};

// Raised when the grid cannot integrate the problem's nuisances within max_nodes: the message
// says how many would be needed and to use --method mcmc.
struct GridTooLarge : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A nuisance coordinate's name in every method's `nuisance` text: as its flag spells it
// ("velocity", "bulk-density", "z1-ratio"), with the impact's index ("velocity[1]") only when the
// site has several impacts.
std::string nuisance_name(const JointModel& m, int axis);

// Throws NoPosterior (no parameter value gives a finite likelihood) or GridTooLarge.
SitePosterior site_grid_posterior(const JointModel& model, const SiteGridOptions& opt = {});

}  // namespace regolith::inversion
