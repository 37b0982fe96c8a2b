// The `lsq` method on the JointModel posterior: the joint MAP of the free parameters and every
// nuisance by bounded least squares on JointModel::residuals (log posterior = -|r|^2 / 2), from a
// bounded global start (NLopt DIRECT-L, then BOBYQA, over the free parameters with the nuisances at
// their prior means), polished by Ceres (Levenberg-Marquardt, prior bounds on the free
// parameters); the Laplace band from the covariance at the MAP (ceres::Covariance).
//
// The band is checked, not trusted (docs/inversion.md, "Least squares"):
// - the eigenvalues of J^T J (free columns scaled by their prior widths, so unit-free) are
//   computed here; a condition number beyond `rank_condition_limit` is `rank_deficient` (Ceres's
//   dense-SVD covariance would silently return a pseudo-inverse), and the band is then the prior;
// - along each free axis the log density is profiled (maximized over every other coordinate) at
//   MAP +/- 1 and 2 sd; a Gaussian drops by 0.5 and 2.0 there; a relative deviation beyond
//   `gaussian_tolerance` is `gaussian_band_unreliable`;
// - a MAP on a prior bound, or a 95 % band crossing one, is `at_prior_bound` (the band is clipped).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "regolith/inversion/grid_posterior.h"
#include "regolith/inversion/joint_model.h"

namespace regolith::inversion {

struct LaplaceOptions {
  int global_evaluations = 300;     // DIRECT-L budget per free parameter (NLopt GN_DIRECT_L)
  int max_iterations = 200;         // Ceres Levenberg-Marquardt iterations
  double rank_condition_limit = 1e12;   // cond(D J^T J D) beyond this: rank_deficient
  double gaussian_tolerance = 0.1;  // |profile drop / Gaussian drop - 1| allowed at 1 and 2 sd
                                    // (measured: within it the 95 % bounds are within about
                                    // 0.1 sd of the exact ones, docs/inversion.md)
  std::string check() const;        // "" when valid, else a line naming the field
};

struct LaplaceFit {
  // One per free parameter (JointModel order), the grid's summary struct: method "lsq", median =
  // map = the joint MAP's coordinate, ci68 = map -/+ sd, ci95 = map -/+ 1.959964 sd, clipped to
  // the prior (the prior range when rank_deficient); support_lo/hi = the 95 % band; flags
  // `rank_deficient`, `gaussian_band_unreliable`, `at_prior_bound`, `unconstrained` with messages.
  // reachable_depth_*, min_chi2 and rule are left at their defaults.
  std::vector<Posterior> parameters;
  std::vector<double> map;              // the joint MAP, all coordinates
  std::vector<double> covariance;       // all coordinates, row-major dimension x dimension
  std::vector<double> sd;               // sqrt of the covariance's diagonal, free parameters
  std::vector<double> jtj_eigenvalues;  // of D J^T J D at the MAP, ascending
  double condition_number = 0.0;        // largest / smallest eigenvalue (inf when singular)
  double min_chi2 = 0.0;                // |r|^2 at the MAP
  bool rank_deficient = false;
  bool gaussian_band_unreliable = false;
  // Per free parameter: profile drop of the log density at MAP - 2, -1, +1, +2 sd (NaN-free: a
  // point outside the prior is +inf).
  std::vector<std::array<double, 4>> profile_drop;
  std::string solver_report;            // Ceres Summary::BriefReport of the MAP fit
  long evaluations = 0;                 // JointModel residual evaluations
};

// Throws NoPosterior when the global search finds no point with a positive density, and
// std::invalid_argument for invalid options.
LaplaceFit laplace_fit(const JointModel& model, const LaplaceOptions& opt = {});

}  // namespace regolith::inversion
