// The stages of telemetry::measure (docs/telemetry.md, "Pipeline"), each callable on
// its own: filter and noise, onset, end and arrest, bias, speed prior, integration (pinned at
// the arrest, or forward when there is none), a trace v1 file's own columns, and the flags.
// measure() runs them in this order; each takes the trace and what the stages before it found.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "regolith/telemetry/measure.h"
#include "regolith/telemetry/trace.h"

namespace regolith::telemetry {

// 1. The filter (Appendix B: second-order Butterworth, cut-off fixed in t*, zero phase) and what
// the noise and sampling set for the stages after it.
struct FilteredTrace {
  std::vector<double> a_mps2;          // filtered kinematic acceleration (a copy without filter)
  double sample_interval_s = 0.0;      // mean over the trace
  double sample_rate_hz = 0.0;         // its inverse
  double cutoff_hz = 0.0;              // 0 without the filter
  double noise_mps2 = 0.0;             // white-noise rms of the raw samples
  double noise_filtered_mps2 = 0.0;    // after the filter
  double walk_rate_m2ps3 = 0.0;        // variance rate of the velocity's walk: noise^2 dt
  std::size_t step_halfwidth = 3;      // samples over which the filter smears a step
  std::size_t level_samples = 16;      // samples that read a free-fall or rest level
  double level_tolerance_mps2 = 0.0;   // how far such a level may lie from g or 0
  std::string method;
};
// Throws TraceError for fewer than 16 samples or a sample rate too low for the cut-off.
FilteredTrace filter_trace(const Trace& trace, const MeasureOptions& opt);

// White-noise rms from the second differences (robust against the onset's and arrest's steps).
double noise_rms(const std::vector<double>& a_mps2);

// 2. The impact onset: given (--impact-time), a trace v1 file's first z >= 0, or fitted to the
// raw samples near the first lasting rise of the deceleration above free fall.
struct Onset {
  double t_s = 0.0, sigma_s = 0.0;
  double jump_mps2 = 0.0;        // deceleration of the first contact sample (0 when not fitted)
  bool after_free_fall = false;  // the trace was found to begin in free fall
  std::size_t index = 0;         // first sample at or after t_s
  std::string method;
  std::string warning;           // a free-fall level off g by more than the tolerance (a bias)
  double bias_mps2 = 0.0;        // that level less g, when so taken; else 0 (levels read as given)
};
// Throws TraceError when the trace does not begin in free fall (its first level nearer 0 or -g
// than g: a signal or sign slip; or beyond 5 g: a unit slip), shows no impact, or ends at it. A
// level nearest g, beyond the tolerance but within 4 g of g, is a sensor bias, with a warning: at
// low gravity a real sensor's bias exceeds g/4.
Onset find_onset(const Trace& trace, const FilteredTrace& f, const MeasureOptions& opt);

// A step and ramp fitted to raw samples a[b, e) against the level `pre`, every contact time on a
// grid of 16 per sample interval in [t[cb], t[ce]] weighed by its likelihood under white noise of
// rms `sigma`: the weighted mean and spread, and the step at the most likely time. Used forward
// for the onset and in reversed time for the arrest.
struct StepFit {
  double t0_s = 0.0, sigma_s = 0.0;
  double step_mps2 = 0.0;
};
StepFit fit_step_and_ramp(const std::vector<double>& t, const std::vector<double>& a, double pre,
                          std::size_t b, std::size_t e, std::size_t cb, std::size_t ce, double sigma);

// 3. How the trace ends and, at rest, where the deceleration steps down to the rest level. The
// end's level is read against 0 (rest) and g (flight) less the onset's bias, when it took one.
enum class TraceEnd { rest, flight, moving };   // at rest, in free flight (rebound), still moving
struct Arrest {
  TraceEnd end = TraceEnd::moving;
  double tail_mps2 = 0.0;        // the last samples' filtered level
  std::size_t last_index = 0;    // the last sample before the arrest (n - 1 when none)
  std::size_t rest_begin = 0;    // first sample past the arrest's smear: the rest segment
  double t_s = 0.0, sigma_s = 0.0;   // the arrest (the trace's end when none)
  double step_mps2 = 0.0;        // the deceleration's step down to rest
  std::string method;
};
Arrest find_arrest(const Trace& trace, const FilteredTrace& f, const Onset& onset, double gravity_mps2);

// 4. The sensor's bias: the mean of the rest after the arrest, else of the free fall before the
// impact less g; none for a trace v1 file (a simulation's signal).
struct Bias {
  double mps2 = 0.0, sigma_mps2 = 0.0;
  std::string method;
};
Bias estimate_bias(const Trace& trace, const FilteredTrace& f, const Onset& onset, const Arrest& arrest,
                   double gravity_mps2);

// 5. The impact speed known before the collision's own evidence: given, a trace v1 file's v
// column, or the free fall integrated from release; none (infinite variance) when the arrest
// alone must give it.
struct SpeedPrior {
  double v_mps = 0.0;
  double variance_m2ps2 = std::numeric_limits<double>::infinity();   // inf: from the trace alone
  double bias_lever_s = 0.0;   // the prior's error holds the bias error times this
  bool at_contact = true;      // the speed at contact, not at the estimated onset
  std::string method;
};
// Throws TraceError when nothing gives the speed (a rebound or truncated trace, no --velocity).
SpeedPrior speed_prior(const Trace& trace, const FilteredTrace& f, const Onset& onset, const Arrest& arrest,
                       const Bias& bias, const MeasureOptions& opt);

// 6. The raw samples integrated (trapezoid, bias removed) from the onset at the prior's speed,
// then pinned to v = 0 at the arrest (Gaussian conditioning of the velocity's error) or, with no
// arrest, left unpinned. Fills m's speed, depth, duration, their sigmas and covariance, the peak
// deceleration, the velocity and depth arrays and the flags they raise (speed_inconsistent,
// rebound, truncated); m.t_s and m.a_mps2 must already hold the trace.
void integrate_pinned(const Trace& trace, const FilteredTrace& f, const Onset& onset, const Arrest& arrest,
                      const Bias& bias, const SpeedPrior& prior, const MeasureOptions& opt, Measurement& m);
void integrate_unpinned(const Trace& trace, const FilteredTrace& f, const Onset& onset, const Arrest& arrest,
                        const Bias& bias, const SpeedPrior& prior, const MeasureOptions& opt, Measurement& m);

// 7. A trace v1 file carries the simulation's own z and v: depth and duration read from them.
void read_own_columns(const Trace& trace, const Onset& onset, const MeasureOptions& opt, Measurement& m);

// 8. The named flags on the finished numbers: clipped, oblique, beyond_10_diameters,
// shallow_for_diameter; the reader's warnings.
void raise_trace_flags(const Trace& trace, const Onset& onset, const Arrest& arrest, const MeasureOptions& opt,
                       Measurement& m);

}  // namespace regolith::telemetry
