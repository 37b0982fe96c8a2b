// The noise-free forward model the inversion tests make their observations with, built from the
// model layer directly (not through inversion::Likelihood), so that a test does not check the
// inversion against itself.
#pragma once

#include <cmath>

#include "regolith/inversion/grid_posterior.h"
#include "regolith/model/eq12_closed_form.h"
#include "regolith/model/eq12_duration.h"

namespace regolith::inversion::test {

struct Forward {
  double depth_m, duration_s;   // duration: t_stop_vstar, what a measurement compares with
};

// The observables at free-parameter value x (degrees or kg/m^3) and Froude number fr.
inline Forward forward_truth(const Problem& p, double x, double fr) {
  constexpr double kPi = 3.14159265358979323846;
  model::Material m;
  if (p.target == Target::friction_angle) {
    m.friction_angle_rad = x * kPi / 180.0;
    m.bulk_density_kgpm3 = p.known.property;
  } else {
    m.friction_angle_rad = p.known.property * kPi / 180.0;
    m.bulk_density_kgpm3 = x;
  }
  const auto d = model::physical_drag(p.known.projectile, m, p.known.gravity_mps2, p.known.constants);
  const auto s = model::scaled(d);
  return {model::depth_scaled(s, fr) * d.diameter_m,
          model::duration_vstar_scaled(s, fr) * std::sqrt(d.diameter_m / d.gravity_mps2)};
}

}  // namespace regolith::inversion::test
