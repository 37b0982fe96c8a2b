// Stage 1 of telemetry::measure: the filter, the noise, and the sampling scales after it.
#include <algorithm>
#include <cmath>

#include "regolith/model/parameters.h"
#include "regolith/telemetry/butterworth.h"
#include "regolith/telemetry/measure_stages.h"
#include "samples.h"

namespace regolith::telemetry {

using model::message_number;
using samples::hz;

// For white noise of rms s a second difference has rms sqrt(6) s; 1.4826 turns a median absolute
// value into an rms for Gaussian noise. The median is blind to a signal that is smooth on the
// scale of a sample. At most 2^18 differences, evenly strided through the trace, are enough.
double noise_rms(const std::vector<double>& a) {
  const std::size_t stride = std::max<std::size_t>(1, a.size() / 262144);
  std::vector<double> d2;
  d2.reserve(a.size() / stride + 1);
  for (std::size_t i = 1; i + 1 < a.size(); i += stride) d2.push_back(std::abs(a[i + 1] - 2 * a[i] + a[i - 1]));
  return 1.4826 * samples::median(std::move(d2)) / std::sqrt(6.0);
}

FilteredTrace filter_trace(const Trace& tr, const MeasureOptions& opt) {
  const std::vector<double>& t = tr.t_s;
  const std::vector<double>& a = tr.a_mps2;
  const std::size_t n = t.size();
  if (n < 16 || a.size() != n) throw TraceError(tr.source + ": fewer than 16 samples");
  const double g = opt.gravity_mps2, D = opt.diameter_m;
  const double tau = std::sqrt(D / g);   // [s] the unit of t*

  FilteredTrace f;
  f.sample_interval_s = (t.back() - t.front()) / static_cast<double>(n - 1);
  f.sample_rate_hz = 1.0 / f.sample_interval_s;
  const double fs = f.sample_rate_hz;
  double gain = 1.0;
  if (opt.filter) {
    f.cutoff_hz = opt.cutoff_tstar / tau;
    if (fs < 4.0 * f.cutoff_hz)
      throw TraceError("sample rate " + hz(fs) + " of " + tr.source + " is too low for the filter: its cut-off " +
                       message_number(opt.cutoff_tstar, 4) + " / t* is " + hz(f.cutoff_hz) +
                       " at g = " + message_number(g) + " m/s^2, D = " + message_number(D) +
                       " m, which needs at least " + hz(4.0 * f.cutoff_hz) +
                       " (4 samples per cut-off period); lower --cutoff-tstar or use --no-filter");
    const Biquad q = butterworth_lowpass(f.cutoff_hz, fs);
    // Pivot of the edge padding: the mean over one cut-off period (a noisy end sample would
    // otherwise offset the filtered ends by twice the raw noise, far above the filtered noise).
    f.a_mps2 = filtfilt(q, a, default_pad(f.cutoff_hz, fs),
                        tr.own_format ? 1 : static_cast<std::size_t>(fs / f.cutoff_hz));
    gain = filtfilt_noise_gain(q, f.cutoff_hz, fs);
    f.step_halfwidth = std::max<std::size_t>(3, static_cast<std::size_t>(std::ceil(fs / f.cutoff_hz)));
    f.method = "butterworth-2 zero-phase, cut-off " + message_number(opt.cutoff_tstar, 4) +
               "/t* = " + hz(f.cutoff_hz);
  } else {
    f.a_mps2 = a;
    f.method = "none";
  }
  f.noise_mps2 = noise_rms(a);
  f.noise_filtered_mps2 = f.noise_mps2 * gain;
  f.walk_rate_m2ps3 = f.noise_mps2 * f.noise_mps2 * f.sample_interval_s;
  f.level_tolerance_mps2 = 0.25 * g + 5.0 * f.noise_filtered_mps2;
  f.level_samples = std::min(n / 4, std::max<std::size_t>(16, 2 * f.step_halfwidth));
  return f;
}

}  // namespace regolith::telemetry
