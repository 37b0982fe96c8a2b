// Second-order Butterworth low-pass, applied forward and backward (zero phase), as the paper's
// Appendix B filters its acceleration data.
//
// Written here: Debian 12 packages no C++ IIR-design library (no iir1), and libliquid-dev (a C
// library for software radio) designs Butterworth sections but has no zero-phase filtering or
// edge padding, which would still have to be written here. One biquad is a dozen lines.
#pragma once

#include <vector>

namespace regolith::telemetry {

// Coefficients of H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2), designed by the
// bilinear transform with the cut-off pre-warped, so |H| = 1/sqrt(2) exactly at cutoff_hz.
struct Biquad {
  double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0;
};
// Requires 0 < cutoff_hz < sample_rate_hz / 2.
Biquad butterworth_lowpass(double cutoff_hz, double sample_rate_hz);

// Forward then backward pass (|H|^2, zero phase: a cut-off amplitude of 1/2). The ends are padded
// over `pad` samples by odd reflection about a pivot (scipy's filtfilt uses the end sample itself;
// here the mean of the `pivot` samples at that end, so that the noise of one sample does not offset
// the whole padded stretch), and each pass starts from the steady state of its first value: a
// constant passes unchanged; with pivot = 1 a ramp passes up to what is left, at the record's
// ends, of the start-up transient after the padding (about e^-6 of the ramp's lag).
std::vector<double> filtfilt(const Biquad& q, const std::vector<double>& x, std::size_t pad,
                             std::size_t pivot = 1);

// The padding used for a filter with this cut-off: six time constants of the poles.
std::size_t default_pad(double cutoff_hz, double sample_rate_hz);

// The rms of white noise of unit rms after filtfilt (the root of the summed squares of its
// impulse response), computed from that response.
double filtfilt_noise_gain(const Biquad& q, double cutoff_hz, double sample_rate_hz);

}  // namespace regolith::telemetry
