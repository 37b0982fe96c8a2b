#include "regolith/inversion/posterior_flags.h"

#include <boost/math/distributions/chi_squared.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "regolith/model/parameters.h"

namespace regolith::inversion {

void flag_model_reach(const JointModel& m, const SiteProblem& p,
                      const std::vector<double>& lo_corner, const std::vector<double>& hi_corner,
                      bool record_reach, SitePosterior& post) {
  auto num = [](double v) { return model::message_number(v); };
  bool no_arrest = false;
  for (std::size_t i = 0; i < p.impacts.size(); ++i) {
    const double z_max = m.forward(lo_corner.data(), i).depth_m;
    const double z_min = m.forward(hi_corner.data(), i).depth_m;
    no_arrest = no_arrest || !std::isfinite(z_max);
    if (record_reach && p.impacts.size() == 1) {
      post.reachable_depth_lo_m = z_min;
      post.reachable_depth_hi_m = z_max;
    }
    const auto& obs = p.impacts[i].obs;
    if (obs.depth_m + 3.0 * obs.depth_sigma_m < z_min ||
        obs.depth_m - 3.0 * obs.depth_sigma_m > z_max) {
      post.caveats.raise(util::Flag::observation_outside_model_range,
                         p.impacts[i].label + ": depth " + num(obs.depth_m) +
                             " m is more than 3 sigma outside the depths the prior range "
                             "reaches, [" + num(z_min) + ", " +
                             (std::isfinite(z_max) ? num(z_max) : "inf") + "] m (nominal inputs)");
    }
  }
  if (no_arrest) {
    post.caveats.raise(util::Flag::no_arrest_region,
                       std::string("part of the prior range predicts no arrest (f_o <= m g)") +
                           (p.impacts.size() > 1 ? " for at least one impact" : "") +
                           " at the nominal inputs");
  }
}

void flag_inconsistency(double least_chi2, int dof, SitePosterior& post) {
  post.chi2_dof = dof;
  if (dof < 1) return;
  post.min_chi2 = least_chi2;
  const boost::math::chi_squared dist(dof);
  const double crit = boost::math::quantile(boost::math::complement(dist, 0.001));
  if (least_chi2 > crit) {
    post.caveats.raise(util::Flag::observations_inconsistent,
                       "the observations cannot be fitted together (min chi^2 = " +
                           model::message_number(least_chi2) + " > " +
                           model::message_number(crit) + ", " + std::to_string(dof) +
                           " degrees of freedom, p < 0.001)");
  }
}

int observable_count(const SiteProblem& p) {
  int n = 0;
  for (const auto& im : p.impacts) n += im.obs.duration_s ? 2 : 1;
  return n;
}

}  // namespace regolith::inversion
