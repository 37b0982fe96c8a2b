#include "regolith/compose/telemetry_inversion.h"

#include <algorithm>
#include <cmath>

#include "regolith/inversion/solve.h"
#include "regolith/model/parameters.h"
#include "regolith/model/prediction.h"
#include "regolith/util/errors.h"

namespace regolith::compose {

namespace {

// Correlation of two errors from their covariance and (floored) sigmas, kept inside (-1, 1): a
// floor on a sigma adds an independent error, which only lowers the correlation.
double correlation(double cov, double sa, double sb) {
  if (!(sa > 0.0 && sb > 0.0)) return 0.0;
  return std::clamp(cov / (sa * sb), -0.999, 0.999);
}

}  // namespace

std::string TelemetryInversionInput::check() const {
  const bool phi = target == inversion::Target::friction_angle;
  if (!(projectile.mass_kg > 0.0 && std::isfinite(projectile.mass_kg)))
    return "--mass = " + model::message_number(projectile.mass_kg) + " is out of range: must be > 0 kg";
  if (phi && !(property > 0.0 && std::isfinite(property)))
    return "--bulk-density = " + model::message_number(property) + " is out of range: must be > 0 kg/m^3";
  if (!phi) {
    if (auto e = model::check_friction_angle_deg("--friction-angle", property)) return *e;
  }
  if (!(property_sigma >= 0.0 && std::isfinite(property_sigma)))
    return std::string(phi ? "--bulk-density-sigma" : "--friction-angle-sigma") + " = " +
           model::message_number(property_sigma) + " is out of range: must be >= 0";
  if (!(model_sigma_rel >= 0.0 && model_sigma_rel < 1.0))
    return "--model-sigma = " + model::message_number(model_sigma_rel) +
           " is out of range: must be in [0, 1) (relative)";
  return "";
}

inversion::SiteProblem telemetry_site(const telemetry::Measurement& m, const TelemetryInversionInput& in) {
  if (!m.z_stop_m || !m.t_stop_s)
    throw util::InputError(
        "--invert needs a depth, and the trace has none (flags: truncated): nothing to invert");
  if (m.caveats.has(util::Flag::rebound))
    throw util::InputError("--invert: the trace shows a rebound (flag rebound), and the model "
                           "describes an arrest in the bed: nothing to invert");
  inversion::SiteProblem s = inversion::one_impact_site(
      in.target, in.prior ? *in.prior : inversion::default_prior(in.target),
      {in.property, in.property_sigma}, in.gravity_mps2, in.projectile, "the trace");
  inversion::Impact& im = s.impacts[0];
  im.velocity_mps = {m.v_c_mps, m.v_c_sigma_mps};
  // The inversion needs positive sigmas; a noise-free trace (a simulation's) gets its sampling
  // resolution: a tenth of a sample's travel at the impact speed, a tenth of a sample in time.
  // The model's own error, when given, adds in quadrature (independent of the trace's).
  const double rel = in.model_sigma_rel;
  const double floor_z = 0.1 * m.v_c_mps / m.sample_rate_hz;
  const double sz = std::hypot(std::max(*m.z_stop_sigma_m, floor_z), rel * *m.z_stop_m);
  im.obs.depth_m = *m.z_stop_m;
  im.obs.depth_sigma_m = sz;
  using telemetry::kDepth;
  using telemetry::kDuration;
  using telemetry::kSpeed;
  const auto& c = m.covariance;
  const double sv = m.v_c_sigma_mps;
  im.correlation.depth_velocity = correlation(c[kDepth][kSpeed], sz, sv);
  // The onset's and the arrest's uniform timing errors, for the posterior's exact likelihood.
  for (const auto& u : m.uniform_timing)
    im.uniform_errors.push_back({u.half_width_s, {u.coefficients[kDepth], u.coefficients[kDuration],
                                                  u.coefficients[kSpeed]}});
  if (in.use_duration) {
    const double st = std::hypot(std::max(*m.t_stop_sigma_s, 0.1 / m.sample_rate_hz), rel * *m.t_stop_s);
    im.obs.duration_s = *m.t_stop_s;
    im.obs.duration_sigma_s = st;
    im.correlation.depth_duration = correlation(c[kDepth][kDuration], sz, st);
    im.correlation.duration_velocity = correlation(c[kDuration][kSpeed], st, sv);
    // Clamped correlations may no longer form a positive definite matrix: shrink them towards
    // independence until they do (each shrink adds independent error, never removes it).
    auto det = [&] {
      const auto& r = im.correlation;
      return 1.0 - r.depth_velocity * r.depth_velocity - r.duration_velocity * r.duration_velocity -
             r.depth_duration * r.depth_duration +
             2.0 * r.depth_velocity * r.duration_velocity * r.depth_duration;
    };
    for (int it = 0; it < 200 && !(det() > 1e-6); ++it) {
      im.correlation.depth_velocity *= 0.98;
      im.correlation.duration_velocity *= 0.98;
      im.correlation.depth_duration *= 0.98;
    }
  }
  return s;
}

inversion::SitePosterior telemetry_posterior(const telemetry::Measurement& m,
                                             const TelemetryInversionInput& in) {
  if (const std::string bad = in.check(); !bad.empty()) throw util::InputError(bad);
  const inversion::SiteProblem site = telemetry_site(m, in);
  inversion::SitePosterior post;
  try {
    inversion::SolveOptions opt;
    // A trace's observations are far more precise than the speed's prior and correlated with it.
    opt.grid_rule = inversion::GridRule::adaptive;
    opt.grid.grid.curve_points = 0;   // the telemetry report has no density figure
    post = inversion::solve(site, opt);
  } catch (const inversion::NoPosterior& e) {
    throw util::InputError(e.what());
  } catch (const inversion::GridTooLarge& e) {
    throw util::InputError(e.what());
  } catch (const std::invalid_argument& e) {
    throw util::InputError(e.what());
  } catch (const inversion::ArithmeticBreakdown&) {
    throw util::InputError("--invert: the model's arithmetic breaks down at the measured inputs "
                           "(a non-finite value inside the forward model or a quadrature)");
  }
  // The model was tested to Fr 10 (paper Sect. 4.2): beyond, every client says so.
  const double fr = m.v_c_mps / std::sqrt(in.gravity_mps2 * in.projectile.diameter_m);
  if (fr > model::kTestedFroudeMax && !post.caveats.has(util::Flag::beyond_tested_froude)) {
    post.caveats.raise(util::Flag::beyond_tested_froude,
                       "Fr = " + model::message_number(fr, 4) +
                           " is beyond the tested Fr <= 10 of the collision model (paper "
                           "Sect. 4.2): the interval is an extrapolation");
  }
  return post;
}

}  // namespace regolith::compose
