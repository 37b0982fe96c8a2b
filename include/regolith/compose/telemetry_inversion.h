// The composition telemetry -> inversion: what a trace measured (depth, duration and impact
// speed, with the covariance of their errors) becomes one impact of the inversion's joint model,
// with the speed as a nuisance whose prior is the measurement's own, so that the speed's error
// is counted once and the depth-speed correlation is kept (docs/telemetry.md, "Inversion").
// The telemetry and inversion layers do not know each other: this is client code, shared by the
// two clients (the command line and the Python module), in a library of its own that is not
// installed (docs/layers.md).
#pragma once

#include <optional>
#include <string>

#include "regolith/inversion/grid_posterior.h"
#include "regolith/inversion/joint_model.h"
#include "regolith/inversion/site_grid.h"
#include "regolith/telemetry/measure.h"

namespace regolith::compose {

struct TelemetryInversionInput {
  inversion::Target target = inversion::Target::friction_angle;
  model::Projectile projectile;
  double gravity_mps2 = 0.0;
  double property = 0.0, property_sigma = 0.0;   // the known one: kg/m^3 or deg
  std::optional<inversion::Prior> prior;         // default: inversion::default_prior
  bool use_duration = true;                      // compare t_stop with the model's t_stop_vstar
  // Relative 1-sigma error of the model itself (the grain-scale force a continuum law does not
  // hold), added in quadrature to the depth and the duration: 0 takes the model as exact.
  double model_sigma_rel = 0.0;

  // "" when valid, else a line naming the field (the CLI's spelling), its value and the range.
  std::string check() const;
};

// The site problem built from a measurement: one impact, its depth (and duration) and speed with
// their error correlations. Throws util::InputError when the measurement has no depth (a
// truncated trace) or shows a rebound.
inversion::SiteProblem telemetry_site(const telemetry::Measurement& m, const TelemetryInversionInput& in);

// The posterior of that problem by the front door's adaptive grid, with `beyond_tested_froude`
// where the measured speed is past the model's tested Fr. Throws util::InputError where no
// posterior exists, and for invalid input (check()).
inversion::SitePosterior telemetry_posterior(const telemetry::Measurement& m,
                                             const TelemetryInversionInput& in);

}  // namespace regolith::compose
