// The flags a grid posterior derives from the model's reach and from the fit, in one place for
// the site grid and the adaptive grid (each criterion written once, so both say the same thing
// for the same observations).
#pragma once

#include <vector>

#include "regolith/inversion/joint_model.h"
#include "regolith/inversion/site_grid.h"

namespace regolith::inversion {

// Per impact at the nominal inputs, with the free parameters at the prior box's corners (depth
// falls as each free parameter rises, so `lo_corner` gives the deepest reach and `hi_corner` the
// shallowest):
//   observation_outside_model_range  depth + 3 sigma < shallowest, or depth - 3 sigma > deepest;
//   no_arrest_region                 the deepest corner predicts no arrest (f_o <= m g).
// With one impact and `record_reach`, the reach is also kept in post.reachable_depth_lo_m / _hi_m
// (what the report prints beside a one-parameter posterior).
void flag_model_reach(const JointModel& m, const SiteProblem& p,
                      const std::vector<double>& lo_corner, const std::vector<double>& hi_corner,
                      bool record_reach, SitePosterior& post);

// observations_inconsistent: least chi^2 above the 0.999 quantile of chi^2 with `dof` degrees of
// freedom (p < 0.001). Records min_chi2 and chi2_dof; nothing is tested when dof < 1.
void flag_inconsistency(double least_chi2, int dof, SitePosterior& post);

// The observables of a site: a depth per impact, plus a duration where one was measured.
int observable_count(const SiteProblem& p);

}  // namespace regolith::inversion
