#include "regolith/cli/case_forecast.h"

#include <cmath>

#include "regolith/cli/errors.h"
#include "regolith/model/parameters.h"

namespace regolith::cli {

namespace {

// A range's own standard deviation, (max - min) / sqrt(12): the Gaussian nuisance a known
// property given only as a range becomes.
double range_sigma(double lo, double hi) { return (hi - lo) / std::sqrt(12.0); }

std::string num(double v) { return model::message_number(v); }

}  // namespace

double coverage_band(int used) { return used ? 3.5 * std::sqrt(0.95 * 0.05 / used) : 0.0; }

std::string coverage_warning(const inversion::ForecastResult& r) {
  if (!has_widths(r)) return "";
  std::string out;
  for (const auto& p : r.parameters)
    if (std::abs(p.coverage95 - 0.95) > coverage_band(r.used))
      out += (out.empty() ? "" : "; ") + std::string("the 95 % interval covers the truth in ") +
             model::message_number(100.0 * p.coverage95, 3) + " % of " + std::to_string(r.used) +
             " draws (" + p.name + "), outside 95 +/- " +
             model::message_number(100.0 * coverage_band(r.used), 3) +
             " %: the inversion is not calibrated here, do not trust this forecast";
  return out;
}

CaseForecast case_forecast(const cases::MissionCase& c, inversion::FreeSet solve_for,
                           const ForecastAccuracy& a) {
  using inversion::FreeSet;
  CaseForecast out;
  inversion::ForecastSetting s;
  s.solve_for = solve_for;
  s.projectile.mass_kg = c.projectile.mass_kg.value;
  s.projectile.diameter_m = c.projectile.effective_diameter();
  s.projectile.area_m2 = c.projectile.area();
  s.projectile.density_kgpm3 = c.projectile.density();
  s.gravity_mps2 = c.gravity_mps2.value;
  s.speed_mps.value = c.impact_speed_mps.value;

  if (c.outside_model) {
    out.unforecastable = "outside the model: " + c.outside_model->reason + " (" + c.outside_model->source + ")";
    return out;
  }
  // What the material leaves to forecast, first: a case with nothing to forecast needs no accuracy.
  const cases::SourcedRange& phi = c.material.friction_angle_deg;
  const cases::Sourced& rho = c.material.bulk_density_kgpm3;
  if (solve_for != FreeSet::bulk_density) {
    if (!(phi.min < phi.max)) {
      out.unforecastable = "the case gives one friction angle (" + num(phi.min) +
                           " deg), no range to draw it from";
      return out;
    }
    s.friction_angle_range = {phi.min, phi.max};
  } else {
    s.friction_angle_deg = {0.5 * (phi.min + phi.max),
                            a.friction_angle_sigma_deg.value_or(range_sigma(phi.min, phi.max))};
  }
  if (solve_for != FreeSet::friction_angle) {
    if (!rho.min) {
      out.unforecastable = "the case gives the bulk density as one value (" + num(rho.value) +
                           " kg/m^3), no min and max to draw it from (schema regolith-material-2)";
      return out;
    }
    s.bulk_density_range = {*rho.min, *rho.max};
  } else {
    const double spread = rho.sigma ? *rho.sigma : rho.min ? range_sigma(*rho.min, *rho.max) : 0.0;
    const double sigma = a.bulk_density_sigma_kgpm3.value_or(spread);
    s.bulk_density_kgpm3 = {rho.value, sigma};
  }
  const cases::MeasurementCase& m = c.measurement;
  if (a.depth_sigma) {
    s.depth_sigma = *a.depth_sigma;
  } else if (m.depth_sigma_m) {
    s.depth_sigma = {m.depth_sigma_m->value, false};
    out.accuracy_assumed = out.accuracy_assumed || m.depth_sigma_m->assumption;
  } else {
    throw InputError("--depth-sigma is required: " + c.file +
                     " gives no measurement.depth_sigma (schema regolith-case-2)");
  }
  if (!a.no_duration) {
    if (a.duration_sigma) {
      s.duration_sigma = *a.duration_sigma;
    } else if (m.duration_sigma_s) {
      s.duration_sigma = inversion::NoiseSigma{m.duration_sigma_s->value, false};
      out.accuracy_assumed = out.accuracy_assumed || m.duration_sigma_s->assumption;
    }
  }
  if (a.velocity_sigma_mps) {
    s.speed_mps.sigma = *a.velocity_sigma_mps;
  } else if (m.velocity_sigma_mps) {
    s.speed_mps.sigma = m.velocity_sigma_mps->value;
    out.accuracy_assumed = out.accuracy_assumed || m.velocity_sigma_mps->assumption;
  }

  if (const std::string e = s.check(); !e.empty()) throw InputError(c.file + ": " + e);
  out.setting = s;
  return out;
}

}  // namespace regolith::cli
