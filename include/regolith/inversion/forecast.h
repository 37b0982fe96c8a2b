// Forecast of a measurement before it is made (docs/forecast.md): draw the surface from the
// prior, simulate the depth (and duration) an instrument of the stated accuracy would read, invert
// each draw under the same prior, and summarize the intervals the inversion would give: their
// expected widths, how often the 95 % interval holds the truth (the forecast's own check), how
// often a draw is flagged, and the information the measurement brings.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "regolith/inversion/grid_posterior.h"
#include "regolith/inversion/joint_model.h"
#include "regolith/model/parameters.h"

namespace regolith::inversion {

// An instrument's 1-sigma error: in the observable's unit, or a fraction of each draw's
// noise-free value (`relative`: 0.05 is 5 %).
struct NoiseSigma {
  double value = 0.0;
  bool relative = false;
  double of(double noise_free) const { return relative ? value * noise_free : value; }
};

struct ForecastSetting {
  FreeSet solve_for = FreeSet::friction_angle;
  model::Projectile projectile;
  double gravity_mps2 = 0.0;
  Measured speed_mps;                        // sigma 0: the speed is known exactly
  // Free parameters: the truth is drawn uniformly from the range, which is also the inversion's
  // prior. The known property (one parameter free): the truth is drawn from N(value, sigma),
  // truncated to its physical range, and the inversion marginalizes it with that prior.
  Prior friction_angle_range{10.0, 60.0};    // deg
  Prior bulk_density_range{300.0, 3500.0};   // kg/m^3
  Measured friction_angle_deg;               // known when only the density is free
  Measured bulk_density_kgpm3;               // known when only the angle is free
  NoiseSigma depth_sigma;                    // m, or relative
  std::optional<NoiseSigma> duration_sigma;  // s, or relative; none: the depth alone
  model::ScalingConstants constants;

  std::string check() const;   // "" when valid, else one line naming the field
};

struct ForecastOptions {
  int draws = 2000;
  std::uint64_t seed = 1;
  int threads = 1;
  // Called once per finished draw, from the worker threads (must be thread-safe).
  std::function<void()> on_draw;
};

// One free parameter's forecast, over the draws that gave a posterior (`used`).
struct ForecastParameter {
  std::string name, unit;   // "friction_angle", "deg"
  Prior prior;
  double width68_mean = 0.0, width95_mean = 0.0;
  double width68_q10 = 0.0, width68_q50 = 0.0, width68_q90 = 0.0;
  double width95_q10 = 0.0, width95_q50 = 0.0, width95_q90 = 0.0;
  double coverage68 = 0.0, coverage95 = 0.0;   // share of used draws whose interval holds the truth
};

struct ForecastResult {
  int draws = 0;
  int used = 0;               // draws that gave a posterior: the widths are over these
  int no_arrest = 0;          // the drawn surface does not stop the projectile: nothing to measure
  int no_posterior = 0;       // the simulated reading gave no finite likelihood anywhere
  // Draws carrying each flag of the inversion (among the used draws).
  int no_arrest_region = 0, degenerate = 0, observation_outside_model_range = 0, at_prior_bound = 0;
  int flagged = 0;            // draws left out, or carrying any of the four flags above
  std::vector<ForecastParameter> parameters;   // one per free parameter
  // Mean over used draws of the prior-to-posterior Kullback-Leibler divergence [bits].
  double info_bits = 0.0;
  std::string method;         // how each draw was inverted
  double flagged_fraction() const { return draws ? double(flagged) / draws : 0.0; }
};

// Deterministic for a seed whatever the thread count (the draws are made in order first).
// One free parameter: each draw is inverted by the single-impact grid (grid_posterior), its
// density curve left out and its panels refined to 1e-5 of the mass (widths to about 1e-4 of
// themselves, far inside the spread over draws). Both: 40 rows of friction angle (laid again
// over the angles that hold the mass), each with 40 cells over the densities about that row's
// depth root; the speed by 7-point Gauss-Hermite.
// Throws std::invalid_argument when the setting fails check().
ForecastResult forecast(const ForecastSetting& s, const ForecastOptions& opt);

// The depth sigma at which the mean 68 % width of the one free parameter equals `target_width`
// (its unit), searched in [lo, hi] (the setting's kind of sigma: absolute or relative) with the
// same draws at every sigma, so that the width is a smooth function of the sigma.
struct SigmaSearch {
  enum class Outcome {
    found,
    floor_above_target,   // even the smallest sigma leaves the width above the target
    prior_suffices,       // even the largest sigma gives a width below the target
    no_draws,             // no draw gave a posterior (no arrest): nothing to search
  };
  Outcome outcome = Outcome::found;
  double depth_sigma = 0.0;     // found: the sigma; else the end of [lo, hi] that was tried
  double width68_mean = 0.0;    // at depth_sigma
  int forecasts = 0;            // forecasts run by the search
};
SigmaSearch depth_sigma_for_width(ForecastSetting s, double target_width, double lo, double hi,
                                  const ForecastOptions& opt);

// The 68 % width that a noise-free reading at each (Froude number, value of the free parameter)
// would give, for the resolvable-region figure: the setting's projectile, gravity and sigmas, the
// speed set by the Froude number, the known property at its value. One free parameter only.
// +infinity where the surface does not stop the projectile.
struct ResolvablePoint {
  double froude = 0.0;
  double value = 0.0;   // the free parameter: deg or kg/m^3
  double width68 = 0.0;
};
std::vector<ResolvablePoint> resolvable_map(const ForecastSetting& s,
                                            const std::vector<double>& froudes,
                                            const std::vector<double>& values, int threads);

}  // namespace regolith::inversion
