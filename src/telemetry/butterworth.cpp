#include "regolith/telemetry/butterworth.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace regolith::telemetry {

Biquad butterworth_lowpass(double cutoff_hz, double sample_rate_hz) {
  assert(cutoff_hz > 0 && cutoff_hz < 0.5 * sample_rate_hz);
  constexpr double kPi = 3.14159265358979323846;
  const double k = std::tan(kPi * cutoff_hz / sample_rate_hz);   // pre-warped analogue cut-off
  const double k2 = k * k, r2 = std::sqrt(2.0);
  const double norm = 1.0 / (1.0 + r2 * k + k2);
  Biquad q;
  q.b0 = k2 * norm;
  q.b1 = 2.0 * q.b0;
  q.b2 = q.b0;
  q.a1 = 2.0 * (k2 - 1.0) * norm;
  q.a2 = (1.0 - r2 * k + k2) * norm;
  return q;
}

namespace {

// One pass, transposed direct form II, from the steady state of x[0].
void pass(const Biquad& q, std::vector<double>& x) {
  if (x.empty()) return;
  double s1 = (1.0 - q.b0) * x[0], s2 = (q.b2 - q.a2) * x[0];
  for (double& v : x) {
    const double in = v;
    const double out = q.b0 * in + s1;
    s1 = q.b1 * in - q.a1 * out + s2;
    s2 = q.b2 * in - q.a2 * out;
    v = out;
  }
}

}  // namespace

std::vector<double> filtfilt(const Biquad& q, const std::vector<double>& x, std::size_t pad,
                             std::size_t pivot) {
  const std::size_t n = x.size();
  if (n == 0) return {};
  pad = std::min(pad, n - 1);
  pivot = std::clamp<std::size_t>(pivot, 1, n);
  double p0 = 0.0, p1 = 0.0;
  for (std::size_t i = 0; i < pivot; ++i) {
    p0 += x[i];
    p1 += x[n - 1 - i];
  }
  p0 /= static_cast<double>(pivot);
  p1 /= static_cast<double>(pivot);
  std::vector<double> y(n + 2 * pad);
  for (std::size_t i = 0; i < pad; ++i) y[i] = 2.0 * p0 - x[pad - i];
  std::copy(x.begin(), x.end(), y.begin() + pad);
  for (std::size_t i = 0; i < pad; ++i) y[pad + n + i] = 2.0 * p1 - x[n - 2 - i];
  pass(q, y);
  std::reverse(y.begin(), y.end());
  pass(q, y);
  std::reverse(y.begin(), y.end());
  return std::vector<double>(y.begin() + pad, y.begin() + pad + n);
}

std::size_t default_pad(double cutoff_hz, double sample_rate_hz) {
  constexpr double kPi = 3.14159265358979323846;
  // The poles decay with time constant about 1 / (2 pi f_c cos(45 deg)) seconds.
  return static_cast<std::size_t>(std::ceil(6.0 * sample_rate_hz / (2.0 * kPi * cutoff_hz / std::sqrt(2.0)))) + 3;
}

double filtfilt_noise_gain(const Biquad& q, double cutoff_hz, double sample_rate_hz) {
  const std::size_t half = 2 * default_pad(cutoff_hz, sample_rate_hz);
  std::vector<double> impulse(2 * half + 1, 0.0);
  impulse[half] = 1.0;
  const auto h = filtfilt(q, impulse, 0);
  double s = 0.0;
  for (double v : h) s += v * v;
  return std::sqrt(s);
}

}  // namespace regolith::telemetry
