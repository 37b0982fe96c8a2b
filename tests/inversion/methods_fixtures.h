// Shared problems for the tests of the three methods on the JointModel posterior: the paper's
// 1 kg, 10 cm sphere at 0.1 m/s at Phobos gravity 0.0057 m/s^2 (Table 2) on a 1400 kg/m^3 bed,
// the depth made by the model layer's forward model (forward_truth.h) at a chosen angle.
#pragma once

#include <cmath>

#include "inversion/forward_truth.h"
#include "regolith/inversion/grid_posterior.h"
#include "regolith/inversion/joint_model.h"
#include "regolith/model/eq12_closed_form.h"

namespace regolith::inversion::test {

// The grid method's Problem from the same inputs (velocity sigma as a Froude sigma).
inline Problem grid_problem(const SiteProblem& s) {
  Problem p;
  p.target = s.solve_for == FreeSet::bulk_density ? Target::bulk_density : Target::friction_angle;
  const Impact& im = s.impacts[0];
  p.known.projectile.mass_kg = im.mass_kg.value;
  p.known.projectile.diameter_m = im.diameter_m.value;
  p.known.gravity_mps2 = s.gravity_mps2.value;
  p.known.constants = s.constants.value;
  const double scale = std::sqrt(s.gravity_mps2.value * im.diameter_m.value);
  p.known.froude = im.velocity_mps.value / scale;
  p.known.froude_sigma = im.velocity_mps.sigma / scale;
  if (p.target == Target::friction_angle) {
    p.known.property = s.bulk_density_kgpm3.value;
    p.known.property_sigma = s.bulk_density_kgpm3.sigma;
    p.prior = s.friction_angle_prior;
  } else {
    p.known.property = s.friction_angle_deg.value;
    p.known.property_sigma = s.friction_angle_deg.sigma;
    p.prior = s.bulk_density_prior;
  }
  p.obs = im.obs;
  return p;
}

// Depth made at `truth_deg` (noise-free); depth sigma `depth_sigma_m`, or, when that is 0,
// `depth_rel_sigma` of the depth; velocity sigma `velocity_rel_sigma` of 0.1 m/s.
inline SiteProblem phobos_site(double truth_deg, double depth_sigma_m, double velocity_rel_sigma,
                               double depth_rel_sigma = 0.0) {
  SiteProblem s;
  s.solve_for = FreeSet::friction_angle;
  s.bulk_density_kgpm3 = {1400.0, 0.0};
  s.gravity_mps2 = {0.0057, 0.0};
  Impact im;
  im.label = "impact 1";
  im.mass_kg = {1.0, 0.0};
  im.diameter_m = {0.1, 0.0};
  im.velocity_mps = {0.1, 0.1 * velocity_rel_sigma};
  s.impacts.push_back(im);
  Problem p = grid_problem(s);
  const double z = forward_truth(p, truth_deg, p.known.froude).depth_m;
  s.impacts[0].obs.depth_m = z;
  s.impacts[0].obs.depth_sigma_m = depth_sigma_m > 0.0 ? depth_sigma_m : depth_rel_sigma * z;
  return s;
}

}  // namespace regolith::inversion::test
