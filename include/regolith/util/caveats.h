// The caveats a result carries to every output format: flags, each a fixed name with a fixed
// criterion; a message for each flag that has something to say about this result; and warnings,
// the caveats that are not a yes/no condition (an input the law does not use, an extrapolation).
// One type for every layer's results (a prediction, a posterior, a measured trace), so that a
// command renders them in one way and a flag cannot be misspelled on its way out. It lives below
// all layers, as the errors do; each criterion is computed in the layer named beside it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace regolith::util {

enum class Flag : std::uint8_t {
  // inversion (posterior_1d.cpp, sample_posterior.cpp, laplace_fit.cpp: flag_interval): the
  // 68 % interval is wider than half the prior range.
  unconstrained,
  // inversion: the MAP is at a prior bound, or the bound cuts the 2-sigma region (grid: the
  // density there above e^-2 of its peak; MCMC: the sampled density there above e^-2 of its
  // peak; lsq: the Gaussian 95 % band crosses the bound).
  at_prior_bound,
  // inversion (grid_posterior.cpp, posterior_flags.cpp): part of the prior predicts no arrest
  // (f_o <= m g) at the nominal inputs.
  no_arrest_region,
  // inversion: an observed depth is more than 3 sigma outside the depths the prior reaches.
  observation_outside_model_range,
  // inversion: the least chi^2 over all coordinates exceeds the 0.999 quantile of chi^2 with
  // the observables-minus-parameters degrees of freedom.
  observations_inconsistent,
  // inversion (grid_posterior.cpp): an adaptive nuisance's mode search stopped at its budget more
  // than a tenth of the integrand's width from the mode, in a call above e^-10 of the peak.
  nuisance_search_capped,
  // inversion (site_grid.cpp, cli invert): fewer observables than free parameters, or
  // sensitivities to the pair too close to parallel to separate them.
  degenerate,
  // inversion (sample_posterior.cpp): the chain is shorter than its autocorrelation time allows
  // (docs/inversion.md, "MCMC").
  chain_too_short,
  // inversion (laplace_fit.cpp): cond(D J^T J D) at the MAP beyond the limit: a flat direction.
  rank_deficient,
  // inversion (laplace_fit.cpp): the profiled log density at +/-1 and +/-2 sd departs from the
  // Gaussian's drop by more than the tolerance.
  gaussian_band_unreliable,
  // cli (invert, telemetry --invert): some impact's Froude number exceeds 10, the tested range.
  beyond_tested_froude,
  // telemetry (measure.cpp): the given speed and the integrated trace disagree by more than 5 of
  // their combined sigmas (noise, bias, onset, arrest and the integral's trapezoid error).
  speed_inconsistent,
  // telemetry: the projectile moves back up after the arrest.
  rebound,
  // telemetry: the trace ends before the arrest.
  truncated,
  // telemetry: runs of samples sit at the sensor's range.
  clipped,
  // telemetry: the lateral axes carry a large share of the deceleration.
  oblique,
  // telemetry: the measured depth is beyond 10 projectile diameters (a unit slip, most likely).
  beyond_10_diameters,
  // telemetry: the measured depth is implausibly shallow for the diameter and Froude number.
  shallow_for_diameter,
  // cli (dem telemetry): the DEM trace is too short to measure.
  unmeasured,
};

// The flag's name in every format, e.g. "at_prior_bound".
std::string_view flag_name(Flag f);
// The flag of that name; none when no flag is so named.
std::optional<Flag> flag_named(std::string_view name);

class Caveats {
 public:
  // Raises f once (a second raise keeps its first place) and, when `message` is not empty, adds
  // the line "<name>: <message>".
  void raise(Flag f, const std::string& message = {});
  // Lowers f and removes its messages.
  void lower(Flag f);
  bool has(Flag f) const;
  const std::vector<Flag>& flags() const { return flags_; }
  std::vector<std::string> flag_names() const;
  // The names joined by `separator` ("" when none).
  std::string joined_flags(std::string_view separator) const;
  const std::vector<std::string>& messages() const { return messages_; }
  // Flags in order of first raise, then the other's new ones; messages and warnings appended.
  void merge(const Caveats& other);

  std::vector<std::string> warnings;

 private:
  std::vector<Flag> flags_;
  std::vector<std::string> messages_;
};

}  // namespace regolith::util
