// The composition telemetry -> inversion: what a trace measured (depth, duration, impact speed,
// each with its sigma) becomes the inversion's observation and knowns.
#pragma once

#include <optional>

#include "regolith/inversion/grid_posterior.h"
#include "regolith/telemetry/measure.h"

namespace regolith::cli {

struct TelemetryInversionInput {
  inversion::Target target = inversion::Target::friction_angle;
  model::Projectile projectile;
  double gravity_mps2 = 0.0;
  double property = 0.0, property_sigma = 0.0;   // the known one: kg/m^3 or deg
  std::optional<inversion::Prior> prior;         // default: inversion::default_prior
  bool use_duration = true;                      // compare t_stop with the model's t_stop_vstar
};

// The problem built from a measurement. Throws InputError when the measurement has no depth
// (a truncated trace) or shows a rebound.
inversion::Problem telemetry_problem(const telemetry::Measurement& m, const TelemetryInversionInput& in);

}  // namespace regolith::cli
