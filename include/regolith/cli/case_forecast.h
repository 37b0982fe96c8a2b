// A mission case as a forecast's setting (docs/forecast.md): the case's projectile, speed and
// gravity; its friction-angle range and bulk-density spread as the truth's distribution and the
// inversion's prior; the instrument's accuracy from the flags or, failing them, the case's
// [measurement] table. Shared by `regolith forecast` and `regolith cases --forecast`.
#pragma once

#include <optional>
#include <string>

#include "regolith/cases/case_file.h"
#include "regolith/inversion/forecast.h"

namespace regolith::cli {

// What the command line gives; each unset field falls back to the case file's measurement.
struct ForecastAccuracy {
  std::optional<inversion::NoiseSigma> depth_sigma;
  std::optional<inversion::NoiseSigma> duration_sigma;
  std::optional<double> velocity_sigma_mps;
  bool no_duration = false;   // ignore the case's duration sigma
  // The known property's sigma in place of the case's spread (one parameter free).
  std::optional<double> bulk_density_sigma_kgpm3, friction_angle_sigma_deg;
};

struct CaseForecast {
  std::optional<inversion::ForecastSetting> setting;
  // Why there is nothing to forecast for this case (then no setting), e.g. a friction angle
  // given as one value: there is no prior range to draw it from.
  std::string unforecastable;
  bool accuracy_assumed = false;   // some accuracy taken from the case is marked an assumption
};

// Draws a forecast needs to give widths: below it (a case where all but a few draws fail to
// arrest) a mean and quantiles over a handful of draws would read as a forecast they are not.
constexpr int kMinForecastDraws = 20;
inline bool has_widths(const inversion::ForecastResult& r) { return r.used >= kMinForecastDraws; }

// The binomial band the 95 % coverage is held to: 3.5 standard errors of 95 % at `used` draws.
double coverage_band(int used);
// The forecast's own check, failed: one line saying so for each parameter whose 95 % coverage
// lies outside the band ("" when it holds, or when there are no widths).
std::string coverage_warning(const inversion::ForecastResult& r);

// Throws InputError when neither the flags nor the case give a depth sigma (naming both).
CaseForecast case_forecast(const cases::MissionCase& c, inversion::FreeSet solve_for,
                           const ForecastAccuracy& accuracy);

}  // namespace regolith::cli
