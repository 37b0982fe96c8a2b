// Synthetic accelerometer traces with a known truth, from the Eq. 12 equation of motion
// integrated by fixed-step RK4 at a quarter of the sample interval (the step is split at first
// contact and bisected onto the stop, so both are exact to rounding), sampled at the requested
// rate and read through a sensor model: signal form, sign convention, white noise and a bias.
// Used by the end-to-end calibration (`regolith sbc --from-trace`) and by the tests.
//
// The grain-scale fluctuation of a DEM trace is modelled as a real force, not as sensor noise:
// the resisting force (friction and inertial drag) is multiplied by 1 + eps(z), where eps is a
// Gaussian field along depth with rms `grain_rel` and correlation length `grain_length_d`
// diameters (one grain: a 1 cm bead under the paper's 10 cm sphere), smooth on the scale of a
// grain. Because it acts on the projectile, the truth (depth, duration) is that of the perturbed
// trajectory.
#pragma once

#include <vector>

#include "regolith/model/parameters.h"

namespace regolith::model {

struct SyntheticTraceSpec {
  double gravity_mps2 = 9.81, diameter_m = 0.1, froude = 3.0;
  ScaledDrag drag{4.07, 1.66, 0.4};            // paper's glass-bead fit for the 1 kg, 10 cm sphere
  double sample_rate_hz = 1e4;
  double noise_rel = 0.01, bias_rel = 0.005;   // of the true peak deceleration
  double grain_rel = 0.1, grain_length_d = 0.1;
  double pre_tstar = 0.5, post_tstar = 1.0;    // free fall before, rest after [t*]
  double end_tstar = -1;                       // > 0: cut the trace this long after contact
  bool specific_force = false;                 // an accelerometer's reading (0 in free fall)
  bool positive_up = false;                    // the column's positive sign points up
  double lateral_tan = -1;                     // >= 0: three axes, lateral force this x resisting
  bool from_rest = false;                      // the trace starts at release (v = 0 at t = 0)
  unsigned seed = 1;
};

struct SyntheticTrace {
  std::vector<double> t_s, column, lateral1, lateral2;   // what the sensor reads, m/s^2
  double t_impact_s = 0, v_c_mps = 0, z_stop_m = 0, t_stop_vstar_s = 0, t_stop_s = 0;
  double a_peak_mps2 = 0;   // true (unfiltered) peak deceleration
  bool three_axes = false;
};

// Deterministic for a spec (its seed included).
SyntheticTrace synthesize_trace(const SyntheticTraceSpec& spec);

}  // namespace regolith::model
