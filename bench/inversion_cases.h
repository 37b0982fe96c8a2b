// The inversion problems the benchmarks and the accuracy chart run on: the paper's 1 kg, 10 cm
// sphere at 0.1 m/s at Phobos gravity 0.0057 m/s^2 (Sunday et al. 2022, Table 2) on a
// 1400 kg/m^3 bed, the depth (and duration) made noise-free by the model layer at 25 deg.
#pragma once

#include <cmath>

#include "regolith/inversion/grid_posterior.h"
#include "regolith/inversion/joint_model.h"
#include "regolith/model/eq12_closed_form.h"
#include "regolith/model/eq12_duration.h"
#include "regolith/model/parameters.h"

namespace regolith_bench {

// depth sigma [m]; velocity sigma relative to 0.1 m/s (0: exact); duration sigma relative to the
// duration (0: no duration observed).
inline regolith::inversion::SiteProblem phobos_site(double depth_sigma_m, double velocity_rel_sigma,
                                                    double duration_rel_sigma = 0.0) {
  using namespace regolith;
  constexpr double kPi = 3.14159265358979323846;
  const double g = 0.0057, v = 0.1, truth_deg = 25.0;
  model::Projectile p;
  p.mass_kg = 1.0;
  p.diameter_m = 0.1;
  model::Material m;
  m.friction_angle_rad = truth_deg * kPi / 180.0;
  m.bulk_density_kgpm3 = 1400.0;
  const auto d = model::physical_drag(p, m, g, model::ScalingConstants{});
  const auto s = model::scaled(d);
  const double fr = model::froude_number(v, g, p.diameter_m);
  inversion::SiteProblem site;
  site.solve_for = inversion::FreeSet::friction_angle;
  site.bulk_density_kgpm3 = {1400.0, 0.0};
  site.gravity_mps2 = {g, 0.0};
  inversion::Impact im;
  im.mass_kg = {p.mass_kg, 0.0};
  im.diameter_m = {p.diameter_m, 0.0};
  im.velocity_mps = {v, v * velocity_rel_sigma};
  im.obs.depth_m = model::depth_scaled(s, fr) * p.diameter_m;
  im.obs.depth_sigma_m = depth_sigma_m;
  if (duration_rel_sigma > 0.0) {
    const double t = model::duration_vstar_scaled(s, fr) * std::sqrt(p.diameter_m / g);
    im.obs.duration_s = t;
    im.obs.duration_sigma_s = duration_rel_sigma * t;
  }
  site.impacts.push_back(im);
  return site;
}

// The grid method's Problem from the same inputs.
inline regolith::inversion::Problem grid_problem(const regolith::inversion::SiteProblem& s) {
  regolith::inversion::Problem p;
  const auto& im = s.impacts[0];
  p.target = regolith::inversion::Target::friction_angle;
  p.known.projectile.mass_kg = im.mass_kg.value;
  p.known.projectile.diameter_m = im.diameter_m.value;
  p.known.gravity_mps2 = s.gravity_mps2.value;
  p.known.constants = s.constants.value;
  const double scale = std::sqrt(s.gravity_mps2.value * im.diameter_m.value);
  p.known.froude = im.velocity_mps.value / scale;
  p.known.froude_sigma = im.velocity_mps.sigma / scale;
  p.known.property = s.bulk_density_kgpm3.value;
  p.obs = im.obs;
  p.prior = s.friction_angle_prior;
  return p;
}

}  // namespace regolith_bench
