// From a trace to the collision's observables (paper Appendix B, docs/telemetry.md): impact
// onset, impact speed, peak deceleration, penetration depth and duration, each with a 1-sigma
// uncertainty and the method that made it, and the filtered and integrated trace.
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "regolith/telemetry/trace.h"
#include "regolith/util/caveats.h"

namespace regolith::telemetry {

// The paper's 500 Hz cut-off at 1 g for its 10 cm sphere, in cycles per unit of normalized time
// t* = t sqrt(g / D): 500 Hz * sqrt(0.1 m / 9.80665 m/s^2) = 50.49.
inline double default_cutoff_tstar() { return 500.0 * std::sqrt(0.1 / kStandardGravity); }

struct MeasureOptions {
  double gravity_mps2 = 0.0;              // the body's gravity (> 0)
  double diameter_m = 0.0;                // projectile diameter (> 0): sets t* and v*
  bool filter = true;                     // second-order Butterworth, zero phase
  double cutoff_tstar = default_cutoff_tstar();   // [1 / t*]; f_c = cutoff_tstar sqrt(g / D)
  double vstar_threshold = 1e-2;          // end of collision: v / sqrt(g D) below this
  std::optional<double> impact_time_s;    // instead of detecting the onset (taken as exact)
  std::optional<double> velocity_mps;     // impact speed; else from the trace (see v_c_method)
  double velocity_sigma_mps = 0.0;        // its 1-sigma uncertainty (0: exact)
  bool released_at_start = false;         // the trace begins at release from rest: v_c from the
                                          // free fall before the impact
  double onset_noise_factor = 5.0;        // onset: filtered deceleration above this many sigma
  double oblique_tan = 0.17632698070846498;   // tan(10 deg): lateral / vertical impulse limit
  int min_collision_samples = 50;         // fewer samples over the collision is an error

  // Empty when valid, else a message naming the field, its value and the accepted range.
  std::string check() const;
  // The end-of-collision threshold as a speed [m/s]: vstar_threshold sqrt(g D).
  double stop_speed_mps() const { return vstar_threshold * std::sqrt(gravity_mps2 * diameter_m); }
};

struct Measurement {
  double v_c_mps = 0.0, v_c_sigma_mps = 0.0;           // impact speed
  double a_peak_mps2 = 0.0, a_peak_sigma_mps2 = 0.0;   // peak deceleration (filtered), positive
  // Empty when the trace is truncated (the projectile still moves at its end).
  std::optional<double> z_stop_m, z_stop_sigma_m;      // depth from first contact at the arrest
  std::optional<double> t_stop_s, t_stop_sigma_s;      // duration: impact to v* < threshold
  double t_impact_s = 0.0, t_impact_sigma_s = 0.0;     // onset, on the trace's clock
  std::optional<double> t_arrest_s;                    // where the deceleration steps to rest
  std::optional<double> t_arrest_sigma_s;              // its 1-sigma (the arrest fit's spread)
  // Flags (truncated, rebound, clipped, oblique, speed_inconsistent, beyond_10_diameters,
  // shallow_for_diameter) with their messages; the trace reader's warnings.
  util::Caveats caveats;
  // How each number was made.
  std::string filter_method, onset_method, v_c_method, end_method, bias_method, sigma_method;
  double sample_rate_hz = 0.0, cutoff_hz = 0.0;        // cutoff 0 without the filter
  double noise_mps2 = 0.0;             // white-noise rms of the raw samples (estimated)
  double noise_filtered_mps2 = 0.0;    // after the filter
  double bias_mps2 = 0.0, bias_sigma_mps2 = 0.0;       // removed from the trace
  // The processed trace on the input's time stamps: filtered kinematic acceleration (positive
  // down, bias removed), and velocity and depth integrated from the raw samples (z from first
  // contact; negative before it).
  std::vector<double> t_s, a_mps2, v_mps, z_m;

  // Covariance of the errors of (z_stop, t_stop, v_c) [m^2, m s, m^2/s ...], indexed by
  // kDepth, kDuration, kSpeed: the onset's timing, the bias estimate, the noise's walk and the
  // arrest pin enter all three, so they are correlated (docs/telemetry.md, "Uncertainties").
  // Its diagonal is the square of the *_sigma fields. Off-diagonal zero where no joint error
  // model applies (a trace v1 file's own columns, a rebound, a truncated trace).
  std::array<std::array<double, 3>, 3> covariance{};
  // The part of those errors that is uniform, not Gaussian: the onset and the arrest, each a
  // step in the deceleration that may lie anywhere inside the sample interval it falls in. Each
  // moves (z_stop, t_stop, v_c) by coefficients x d [m/s, s/s, m/s^2], d uniform on
  // [-half_width_s, half_width_s]; its variance is inside `covariance`, whose rest is Gaussian.
  // Empty where `covariance` is diagonal; a timing taken as exact (`--impact-time`) has none.
  struct UniformTiming {
    std::string what;                       // "onset" or "arrest"
    double half_width_s = 0.0;
    std::array<double, 3> coefficients{};   // kDepth, kDuration, kSpeed
  };
  std::vector<UniformTiming> uniform_timing;
};
constexpr int kDepth = 0, kDuration = 1, kSpeed = 2;   // rows of Measurement::covariance
// Their output keys, in that order: the rows and columns of the `covariance` key and the
// coefficients of each `uniform_timing` entry, as every client writes them.
constexpr const char* kErrorKeys[3] = {"z_stop", "t_stop", "v_c"};

// Throws TraceError for input that cannot be measured: no detectable impact, a trace that does
// not begin in free fall when the onset must be detected, a sample rate too low for the filter or
// the collision (naming the rate needed), a truncated or rebounding trace with no impact speed.
Measurement measure(const Trace& trace, const MeasureOptions& opt);

// The measured numbers by their output keys, in output order (every client writes them so): v_c,
// a_peak, z_stop, t_stop, t_impact, each with its unit and 1-sigma (empty where not reached).
struct Observable {
  const char* key;
  const char* unit;
  std::optional<double> value, sigma;
};
std::vector<Observable> observables(const Measurement& m);

// How each number was made, by its output key: filter, onset, v_c, end, bias, sigma.
std::vector<std::pair<const char*, std::string>> method_sentences(const Measurement& m);

}  // namespace regolith::telemetry
