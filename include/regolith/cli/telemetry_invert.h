// The composition telemetry -> inversion: what a trace measured (depth, duration and impact
// speed, with the covariance of their errors) becomes one impact of the inversion's joint model,
// with the speed as a nuisance whose prior is the measurement's own, so that the speed's error
// is counted once and the depth-speed correlation is kept (docs/telemetry.md, "Inversion").
#pragma once

#include <optional>

#include "regolith/inversion/grid_posterior.h"
#include "regolith/inversion/joint_model.h"
#include "regolith/inversion/site_grid.h"
#include "regolith/telemetry/measure.h"

namespace regolith::cli {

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
};

// The site problem built from a measurement: one impact, its depth (and duration) and speed with
// their error correlations. Throws InputError when the measurement has no depth (a truncated
// trace) or shows a rebound.
inversion::SiteProblem telemetry_site(const telemetry::Measurement& m, const TelemetryInversionInput& in);

// The posterior of that problem by the site grid (the grid that takes correlated observations).
// Throws InputError where no posterior exists.
inversion::SitePosterior telemetry_posterior(const telemetry::Measurement& m,
                                             const TelemetryInversionInput& in);

}  // namespace regolith::cli
