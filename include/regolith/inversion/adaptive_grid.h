// The grid posterior of one free parameter of a JointModel with every nuisance integrated by
// adaptive Gauss-Hermite quadrature: for each value x of the free parameter, Gauss-Newton finds
// the mode of the nuisances' joint density exp(-|r(x, u)|^2 / 2), its Gauss-Newton Hessian the
// scale and orientation, and a tensor Gauss-Hermite rule is laid there. This is the rule for
// observations far more precise than the nuisances' priors, or correlated with them, as a trace
// makes them (depth to 0.2 %, speed to 0.1 %, depth-speed correlation 0.9): a plain rule on the
// prior then sees a comb of narrow bumps (docs/telemetry.md, "--invert").
#pragma once

#include "regolith/inversion/joint_model.h"
#include "regolith/inversion/site_grid.h"

namespace regolith::inversion {

struct AdaptiveGridOptions {
  GridOptions grid;            // the 1-D quadrature of the free parameter
  int max_nuisances = 3;       // more is refused (GridTooLarge): the tensor rule grows as n^d
  // Gauss-Hermite points per nuisance axis around the mode, by the number of nuisances d
  // (1, 2, 3): enough for a likelihood that is Gaussian in u to rounding and a skewed one to
  // ~1e-6 relative.
  int points[3] = {10, 8, 6};

  std::string check() const;   // "" when valid, else a line naming the field (grid's too)
};

// One free parameter (friction angle or bulk density), any impacts and nuisances up to
// max_nuisances. Throws NoPosterior (no value gives a finite likelihood), GridTooLarge, or
// std::invalid_argument for two free parameters.
SitePosterior adaptive_grid_posterior(const JointModel& model, const AdaptiveGridOptions& opt = {});

}  // namespace regolith::inversion
