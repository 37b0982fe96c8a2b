#include "regolith/cli/telemetry_invert.h"

#include <algorithm>
#include <cmath>

#include "regolith/cli/errors.h"

namespace regolith::cli {

inversion::Problem telemetry_problem(const telemetry::Measurement& m, const TelemetryInversionInput& in) {
  if (!m.z_stop_m || !m.t_stop_s)
    throw InputError("--invert needs a depth, and the trace has none (flags: truncated): nothing to invert");
  if (std::find(m.flags.begin(), m.flags.end(), "rebound") != m.flags.end())
    throw InputError("--invert: the trace shows a rebound (flag rebound), and the model describes an "
                     "arrest in the bed: nothing to invert");
  inversion::Problem p;
  p.target = in.target;
  p.known.projectile = in.projectile;
  p.known.gravity_mps2 = in.gravity_mps2;
  const double speed_scale = std::sqrt(in.gravity_mps2 * in.projectile.diameter_m);
  p.known.froude = m.v_c_mps / speed_scale;
  p.known.froude_sigma = m.v_c_sigma_mps / speed_scale;
  p.known.property = in.property;
  p.known.property_sigma = in.property_sigma;
  p.obs.depth_m = *m.z_stop_m;
  // The inversion needs a positive sigma; a noise-free trace (a simulation's) gets its sampling
  // resolution: a tenth of a sample's travel at the impact speed.
  const double floor_z = 0.1 * m.v_c_mps / m.sample_rate_hz;
  p.obs.depth_sigma_m = std::max(*m.z_stop_sigma_m, floor_z);
  if (in.use_duration) {
    p.obs.duration_s = *m.t_stop_s;
    p.obs.duration_sigma_s = std::max(*m.t_stop_sigma_s, 0.1 / m.sample_rate_hz);
  }
  p.prior = in.prior ? *in.prior : inversion::default_prior(in.target);
  return p;
}

}  // namespace regolith::cli
