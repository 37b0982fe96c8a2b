#include "regolith/telemetry/measure.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

#include "regolith/model/parameters.h"
#include "regolith/telemetry/butterworth.h"

namespace regolith::telemetry {

namespace {

using model::message_number;
constexpr double kInf = std::numeric_limits<double>::infinity();

double median(std::vector<double> x) {
  const std::size_t m = x.size() / 2;
  std::nth_element(x.begin(), x.begin() + m, x.end());
  return x[m];
}

double median_of(const std::vector<double>& x, std::size_t b, std::size_t e) {
  return median(std::vector<double>(x.begin() + b, x.begin() + e));
}

double mean_of(const std::vector<double>& x, std::size_t b, std::size_t e) {
  return std::accumulate(x.begin() + b, x.begin() + e, 0.0) / static_cast<double>(e - b);
}

// White-noise rms from the second differences: robust (median absolute value) against the steps
// of onset and arrest, and blind to a signal that is smooth on the scale of a sample. For white
// noise of rms s a second difference has rms sqrt(6) s; 1.4826 turns a median absolute value into
// an rms for Gaussian noise.
// At most 2^18 differences, evenly strided through the trace, are enough for the median.
double noise_rms(const std::vector<double>& a) {
  const std::size_t stride = std::max<std::size_t>(1, a.size() / 262144);
  std::vector<double> d2;
  d2.reserve(a.size() / stride + 1);
  for (std::size_t i = 1; i + 1 < a.size(); i += stride) d2.push_back(std::abs(a[i + 1] - 2 * a[i] + a[i - 1]));
  return 1.4826 * median(std::move(d2)) / std::sqrt(6.0);
}

// Time where the samples y[j] >= level > y[j + 1] (or the reverse) cross `level`, linearly.
double crossing(const std::vector<double>& t, const std::vector<double>& y, std::size_t j,
                double level) {
  const double dy = y[j + 1] - y[j];
  const double f = dy != 0 ? std::clamp((level - y[j]) / dy, 0.0, 1.0) : 0.0;
  return t[j] + f * (t[j + 1] - t[j]);
}

double interp(const std::vector<double>& t, const std::vector<double>& y, double at) {
  const auto it = std::upper_bound(t.begin(), t.end(), at);
  if (it == t.begin()) return y.front();
  if (it == t.end()) return y.back();
  const std::size_t j = static_cast<std::size_t>(it - t.begin()) - 1;
  const double f = (at - t[j]) / (t[j + 1] - t[j]);
  return y[j] + f * (y[j + 1] - y[j]);
}

std::string hz(double f) { return message_number(f, 4) + " Hz"; }

// Sampling error of the integrals over [b, e]: the trapezoid rule at the sample interval against
// every other sample, on the filtered (smooth) signal; for a second-order rule the error of the
// finer one is a third of the difference (Richardson). Returns {velocity, depth} errors.
std::pair<double, double> sampling_error(const std::vector<double>& t, const std::vector<double>& af,
                                         std::size_t b, std::size_t e) {
  if (e < b + 4) return {0.0, 0.0};
  if ((e - b) % 2) --e;
  double v1 = 0, z1 = 0, v2 = 0, z2 = 0;
  for (std::size_t i = b + 1; i <= e; ++i) {
    const double h = t[i] - t[i - 1], dv = 0.5 * (af[i] + af[i - 1]) * h;
    z1 += (v1 + 0.5 * dv) * h;
    v1 += dv;
  }
  for (std::size_t i = b + 2; i <= e; i += 2) {
    const double h = t[i] - t[i - 2], dv = 0.5 * (af[i] + af[i - 2]) * h;
    z2 += (v2 + 0.5 * dv) * h;
    v2 += dv;
  }
  return {std::abs(v1 - v2) / 3.0, std::abs(z1 - z2) / 3.0};
}

// The onset fitted to raw samples a[b, e): deceleration d = pre - a is c before the contact at
// t_c and c + J + K (t - t_c) after it; for every t_c on a grid of 16 per sample interval in
// [t[cb], t[ce]] the level, step and ramp are least squares (closed form from running sums), and
// exp(-SSE / 2 sigma^2) weighs t_c (uniform prior over the candidates). The onset is the weighted
// mean, its sigma the weighted spread: a sharp step gives the uniform spread within its sample
// interval, dt / sqrt(12); a soft contact the spread its slope allows against the noise.
struct OnsetFit {
  double t0_s = 0.0, sigma_s = 0.0;
  double step_mps2 = 0.0;   // J at the most likely onset
};

OnsetFit fit_onset(const std::vector<double>& t, const std::vector<double>& a, double pre,
                   std::size_t b, std::size_t e, std::size_t cb, std::size_t ce, double sigma) {
  // Suffix sums over [i, e) of 1, t, t^2, d, d t; and totals over [b, e) of d, d^2.
  const std::size_t m = e - b;
  std::vector<double> s1(m + 1, 0.0), st(m + 1, 0.0), stt(m + 1, 0.0), sd(m + 1, 0.0), sdt(m + 1, 0.0);
  const double tr = t[cb];   // reference time, for conditioning
  double D = 0.0, DD = 0.0;
  for (std::size_t k = m; k-- > 0;) {
    const std::size_t i = b + k;
    const double x = t[i] - tr, d = pre - a[i];
    s1[k] = s1[k + 1] + 1.0;
    st[k] = st[k + 1] + x;
    stt[k] = stt[k + 1] + x * x;
    sd[k] = sd[k + 1] + d;
    sdt[k] = sdt[k + 1] + d * x;
    D += d;
    DD += d * d;
  }
  const double N = static_cast<double>(m);
  const int M = 16;
  std::vector<double> tc_all, sse_all, step_all;
  for (std::size_t j = cb; j < ce; ++j) {
    const std::size_t k = j + 1 - b;   // samples from j + 1 on are after a t_c in (t_j, t_j+1)
    const double na = s1[k], Sa = sd[k];
    for (int q = 0; q < M; ++q) {
      const double tc = (t[j] - tr) + (q + 0.5) / M * (t[j + 1] - t[j]);
      const double S1 = st[k] - na * tc;
      const double S2 = stt[k] - 2.0 * tc * st[k] + na * tc * tc;
      const double Ds = sdt[k] - tc * sd[k];
      // Normal equations for (c, J, K) on columns 1, H, H s.
      const double A[3][3] = {{N, na, S1}, {na, na, S1}, {S1, S1, S2}};
      const double y[3] = {D, Sa, Ds};
      const double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
                         A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                         A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
      if (!(std::abs(det) > 0.0)) continue;
      double beta[3];
      for (int c = 0; c < 3; ++c) {   // Cramer's rule
        double B[3][3];
        for (int r = 0; r < 3; ++r)
          for (int cc = 0; cc < 3; ++cc) B[r][cc] = cc == c ? y[r] : A[r][cc];
        beta[c] = (B[0][0] * (B[1][1] * B[2][2] - B[1][2] * B[2][1]) -
                   B[0][1] * (B[1][0] * B[2][2] - B[1][2] * B[2][0]) +
                   B[0][2] * (B[1][0] * B[2][1] - B[1][1] * B[2][0])) / det;
      }
      const double sse = DD - (beta[0] * y[0] + beta[1] * y[1] + beta[2] * y[2]);
      tc_all.push_back(tc);
      sse_all.push_back(sse);
      step_all.push_back(beta[1]);
    }
  }
  OnsetFit f;
  if (tc_all.empty()) {
    f.t0_s = t[ce];
    f.sigma_s = t[ce] - t[cb];
    return f;
  }
  const std::size_t best =
      static_cast<std::size_t>(std::min_element(sse_all.begin(), sse_all.end()) - sse_all.begin());
  const double s2 = std::max(sigma * sigma, 1e-300);
  double W = 0.0, W1 = 0.0, W2 = 0.0;
  for (std::size_t i = 0; i < tc_all.size(); ++i) {
    const double w = std::exp(-(sse_all[i] - sse_all[best]) / (2.0 * s2));
    W += w;
    W1 += w * tc_all[i];
    W2 += w * tc_all[i] * tc_all[i];
  }
  const double mean = W1 / W;
  const double h = (t[cb + 1] - t[cb]) / M;   // the grid's own resolution
  f.t0_s = tr + mean;
  f.sigma_s = std::sqrt(std::max(0.0, W2 / W - mean * mean) + h * h / 12.0);
  f.step_mps2 = step_all[best];
  return f;
}

// One estimate's error (estimate less truth) as a linear combination of the independent error
// sources of the arrest-pinned integration (docs/telemetry.md, step 9): the speed prior's error,
// the onset's and the arrest's timing, the bias estimate's error, the sampling errors of the
// velocity and depth integrals, and the noise's walk W through three functionals of it: W(T),
// its integral over [0, T] and W(s) at the duration's end s.
struct ErrorTerms {
  double prior = 0, onset = 0, arrest = 0, bias = 0, sampling_v = 0, sampling_z = 0;
  double walk_end = 0, walk_integral = 0, walk_at_s = 0;
};

ErrorTerms operator-(ErrorTerms a, const ErrorTerms& b) {
  a.prior -= b.prior;
  a.onset -= b.onset;
  a.arrest -= b.arrest;
  a.bias -= b.bias;
  a.sampling_v -= b.sampling_v;
  a.sampling_z -= b.sampling_z;
  a.walk_end -= b.walk_end;
  a.walk_integral -= b.walk_integral;
  a.walk_at_s -= b.walk_at_s;
  return a;
}

ErrorTerms operator*(double k, ErrorTerms a) {
  for (double* x : {&a.prior, &a.onset, &a.arrest, &a.bias, &a.sampling_v, &a.sampling_z,
                    &a.walk_end, &a.walk_integral, &a.walk_at_s})
    *x *= k;
  return a;
}

// Variances of the sources; the walk has variance rate q, over [0, T], read at s <= T.
struct ErrorSources {
  double prior = 0, onset = 0, arrest = 0, bias = 0, sampling_v = 0, sampling_z = 0;
  double q = 0, T = 0, s = 0;
};

double covariance(const ErrorTerms& a, const ErrorTerms& b, const ErrorSources& v) {
  const double T = v.T, s = v.s;
  // Cov(W(x), W(y)) = q min(x, y), so Cov(W(T), int W) = q T^2/2, Cov(int W, W(s)) = q (s T -
  // s^2/2), Var(int W) = q T^3/3.
  const double walk =
      a.walk_end * b.walk_end * T + a.walk_integral * b.walk_integral * T * T * T / 3.0 +
      a.walk_at_s * b.walk_at_s * s +
      (a.walk_end * b.walk_integral + a.walk_integral * b.walk_end) * T * T / 2.0 +
      (a.walk_end * b.walk_at_s + a.walk_at_s * b.walk_end) * s +
      (a.walk_integral * b.walk_at_s + a.walk_at_s * b.walk_integral) * (s * T - s * s / 2.0);
  return a.prior * b.prior * v.prior + a.onset * b.onset * v.onset + a.arrest * b.arrest * v.arrest +
         a.bias * b.bias * v.bias + a.sampling_v * b.sampling_v * v.sampling_v +
         a.sampling_z * b.sampling_z * v.sampling_z + v.q * walk;
}

}  // namespace

std::string MeasureOptions::check() const {
  auto bad = [](const std::string& f, double v, const std::string& range) {
    return f + " = " + message_number(v) + " is out of range: " + range;
  };
  if (!(gravity_mps2 > 0 && std::isfinite(gravity_mps2)))
    return bad("--gravity", gravity_mps2, "must be > 0 and finite (m/s^2)");
  if (!(diameter_m > 0 && std::isfinite(diameter_m)))
    return bad("--diameter", diameter_m, "must be > 0 and finite (m)");
  if (!(cutoff_tstar > 0 && std::isfinite(cutoff_tstar)))
    return bad("--cutoff-tstar", cutoff_tstar, "must be > 0 and finite (1/t*)");
  if (!(vstar_threshold > 0 && vstar_threshold < 1))
    return bad("--vstar-threshold", vstar_threshold, "must be in (0, 1)");
  if (velocity_mps && !(*velocity_mps >= 0 && std::isfinite(*velocity_mps)))
    return bad("--velocity", *velocity_mps, "must be >= 0 and finite (m/s)");
  if (!(velocity_sigma_mps >= 0 && std::isfinite(velocity_sigma_mps)))
    return bad("--velocity-sigma", velocity_sigma_mps, "must be >= 0 and finite (m/s)");
  if (impact_time_s && !std::isfinite(*impact_time_s))
    return bad("--impact-time", *impact_time_s, "must be finite (s)");
  if (released_at_start && velocity_mps)
    return "--released-at-start cannot be given with --velocity: one speed source";
  if (velocity_sigma_mps > 0 && !velocity_mps) return "--velocity-sigma needs --velocity";
  return {};
}

Measurement measure(const Trace& tr, const MeasureOptions& opt) {
  if (const std::string e = opt.check(); !e.empty()) throw TraceError(e);
  const std::vector<double>& t = tr.t_s;
  const std::vector<double>& a = tr.a_mps2;
  const std::size_t n = t.size();
  if (n < 16 || a.size() != n) throw TraceError(tr.source + ": fewer than 16 samples");
  const double g = opt.gravity_mps2, D = opt.diameter_m;
  const double tau = std::sqrt(D / g);            // [s] the unit of t*
  const double speed_scale = std::sqrt(g * D);    // [m/s] the unit of v*
  const double dt = (t.back() - t.front()) / static_cast<double>(n - 1);

  Measurement m;
  m.sample_rate_hz = 1.0 / dt;
  const double fs = m.sample_rate_hz;

  // Filter (Appendix B: second order Butterworth, cut-off fixed in t*, applied forward-backward).
  std::vector<double> af;
  double gain = 1.0;
  std::size_t w = 3;   // samples over which a step is smeared (half-width)
  if (opt.filter) {
    m.cutoff_hz = opt.cutoff_tstar / tau;
    if (fs < 4.0 * m.cutoff_hz)
      throw TraceError("sample rate " + hz(fs) + " of " + tr.source + " is too low for the filter: its cut-off " +
                       message_number(opt.cutoff_tstar, 4) + " / t* is " + hz(m.cutoff_hz) +
                       " at g = " + message_number(g) + " m/s^2, D = " + message_number(D) +
                       " m, which needs at least " + hz(4.0 * m.cutoff_hz) +
                       " (4 samples per cut-off period); lower --cutoff-tstar or use --no-filter");
    const Biquad q = butterworth_lowpass(m.cutoff_hz, fs);
    // Pivot of the edge padding: the mean over one cut-off period (a noisy end sample would
    // otherwise offset the filtered ends by twice the raw noise, far above the filtered noise).
    af = filtfilt(q, a, default_pad(m.cutoff_hz, fs),
                  tr.own_format ? 1 : static_cast<std::size_t>(fs / m.cutoff_hz));
    gain = filtfilt_noise_gain(q, m.cutoff_hz, fs);
    w = std::max<std::size_t>(3, static_cast<std::size_t>(std::ceil(fs / m.cutoff_hz)));
    m.filter_method = "butterworth-2 zero-phase, cut-off " + message_number(opt.cutoff_tstar, 4) +
                      "/t* = " + hz(m.cutoff_hz);
  } else {
    af = a;
    m.filter_method = "none";
  }
  m.noise_mps2 = noise_rms(a);
  m.noise_filtered_mps2 = m.noise_mps2 * gain;
  const double sf = m.noise_filtered_mps2;
  const double level_tol = 0.25 * g + 5.0 * sf;   // how far a free-fall or rest level may lie
  const std::size_t seg = std::min(n / 4, std::max<std::size_t>(16, 2 * w));

  // Onset.
  double t0 = t.front(), sigma_t0 = 0.0, jump = 0.0;
  bool pre_free_fall = false;
  if (opt.impact_time_s) {
    t0 = *opt.impact_time_s;
    if (!(t0 >= t.front() && t0 < t.back()))
      throw TraceError("--impact-time = " + message_number(t0) + " s is out of range: must lie in [" +
                       message_number(t.front()) + ", " + message_number(t.back()) + ") s, the trace's span");
    m.onset_method = "--impact-time (taken as exact)";
  } else if (tr.own_format) {
    std::size_t i = 0;
    while (i < n && tr.z_m[i] < 0) ++i;
    if (i == n) throw TraceError(tr.source + ": z never reaches 0 (no first contact in the trace)");
    t0 = i == 0 ? t[0] : crossing(t, tr.z_m, i - 1, 0.0);
    m.onset_method = "z column of the trace v1 file (first z >= 0)";
  } else {
    const double pre = median_of(af, 0, seg);
    if (std::abs(pre - g) > level_tol)
      throw TraceError(tr.source + " does not begin in free fall: its first " + std::to_string(seg) +
                       " samples read " + message_number(pre, 4) + " m/s^2 of kinematic acceleration, not g = " +
                       message_number(g) + " +/- " + message_number(level_tol, 3) +
                       " (check --signal and --positive, or give --impact-time)");
    pre_free_fall = true;
    const double thr = std::max(opt.onset_noise_factor * sf, 1e-3 * g);
    std::size_t i1 = n;
    // The first rise that lasts a filter width: a noise excursion of the filtered free fall is
    // about one width long, a contact's deceleration persists.
    for (std::size_t i = 0; i < n; ++i) {
      if (!(pre - af[i] > thr)) continue;
      std::size_t k = i;
      while (k < n && k < i + w && pre - af[k] > thr) ++k;
      if (k == n || k == i + w) {
        i1 = i;
        break;
      }
      i = k;
    }
    if (i1 == n)
      throw TraceError("no impact in " + tr.source + ": the deceleration never rises " +
                       message_number(opt.onset_noise_factor, 2) + " noise sigma (" +
                       message_number(thr, 3) + " m/s^2) above free fall; give --impact-time");
    // The contact is fitted, not thresholded: the raw deceleration is a level before it and a
    // step plus a ramp after it (the drag's step h v_c^2 and the friction's rise f_o v_c t / z_1),
    // and the fit weighs every onset time in the window by its likelihood. A threshold or a
    // half-height is late wherever the deceleration rises from near zero (a soft contact).
    const std::size_t fb = i1 > 8 * w + 1 ? i1 - 8 * w : 1;     // fit window: well into free fall
    const std::size_t fe = std::min(n, i1 + 3 * w + 1);         // to past the crossing
    const std::size_t cb = i1 > 6 * w + 1 ? i1 - 6 * w : 1;     // candidate intervals
    const std::size_t ce = std::min(n - 1, i1 + w);
    if (cb + 1 >= ce || fe <= cb + 2)
      throw TraceError(tr.source + ": the impact lies at the first samples; give --impact-time");
    const OnsetFit fit = fit_onset(t, a, pre, fb, fe, cb, ce, m.noise_mps2);
    t0 = fit.t0_s;
    sigma_t0 = fit.sigma_s;
    jump = std::max(0.0, fit.step_mps2);
    m.onset_method = "fit of a step and ramp of the raw deceleration to the free fall, every onset "
                     "time weighed by its likelihood (near the first rise above " +
                     message_number(opt.onset_noise_factor, 2) + " filtered-noise sigma)";
  }
  m.t_impact_s = t0;
  m.t_impact_sigma_s = sigma_t0;
  const std::size_t i0 = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t0) - t.begin());
  if (i0 + 2 >= n) throw TraceError(tr.source + ": the trace ends at the impact");

  // How the trace ends: at rest (kinematic 0), in free flight (a rebound), or still moving.
  enum class End { rest, flight, moving } end = End::moving;
  const double tail = median_of(af, n - seg, n);
  if (std::abs(tail) <= level_tol) end = End::rest;
  else if (std::abs(tail - g) <= level_tol) end = End::flight;
  const bool own_ends_at_stop = tr.own_format && tr.v_mps.back() == 0.0;
  if (end == End::moving && own_ends_at_stop) end = End::rest;

  // The arrest: where the deceleration steps down to the rest level, at half its height.
  std::size_t ja = n - 1;   // last sample before the arrest
  double t_a = t.back(), sigma_ta = 0.0, step = 0.0;
  if (end == End::rest && !(own_ends_at_stop && std::abs(tail) > level_tol)) {
    const double thr = std::max(6.0 * sf, 0.05 * g);
    std::size_t ix = n;
    for (std::size_t i = n; i-- > i0;)
      if (tail - af[i] > thr) {
        ix = i;
        break;
      }
    if (ix == n) throw TraceError("no deceleration found in " + tr.source + " after the impact at t = " + message_number(t0) + " s");
    const std::size_t hb = ix > i0 + 3 * w ? ix - 3 * w : i0;
    const std::size_t he = std::max(hb + 1, ix > i0 + w ? ix - w : i0 + 1);
    step = 0.0;
    for (std::size_t i = hb; i < he; ++i) step += tail - af[i];
    step /= static_cast<double>(he - hb);
    const double level = std::max(0.5 * step, thr);
    std::size_t j = n - 1;
    while (j > i0 && tail - af[j] < level) --j;
    if (j + 1 < n) {
      // The half-height crossing of the filtered step only places the window; the arrest itself
      // is fitted to the raw samples as the onset is, in reversed time (the rest level before,
      // the deceleration's step and ramp after): every arrest time in the window weighed by its
      // likelihood. On a step well above the noise this is the uniform spread within the sample
      // interval, dt/sqrt(12); near the noise, where a filtered half-height is off by several
      // samples and its noise-over-slope sigma too small, the spread the noise allows.
      const std::size_t lo = std::max({i0 + 1, j > 3 * w ? j - 3 * w : 0, (i0 + j) / 2});
      // Candidates reach further after the filtered crossing than before it: a step near the
      // noise falls below the crossing's threshold (6 filtered sigma) before it ends.
      const std::size_t hi = std::min(n, j + 12 * w + 1);
      const std::size_t clo = std::max(lo + 1, j > 2 * w ? j - 2 * w : 0);
      const std::size_t chi = std::min(hi > 4 * w + 2 ? hi - 4 * w : hi - 2, j + 8 * w);
      if (lo + 4 < clo + 1 && clo < chi) {
        const std::size_t len = hi - lo;
        std::vector<double> rt(len), ra(len);
        for (std::size_t k = 0; k < len; ++k) {
          rt[k] = -t[hi - 1 - k];
          ra[k] = a[hi - 1 - k];
        }
        // Real interval (i, i + 1) is reversed interval (hi - 2 - i, hi - 1 - i).
        const OnsetFit fit = fit_onset(rt, ra, tail, 0, len, hi - 1 - chi, hi - 1 - clo, m.noise_mps2);
        t_a = -fit.t0_s;
        sigma_ta = fit.sigma_s;
        j = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t_a) - t.begin());
        j = std::clamp<std::size_t>(j, i0 + 1, n - 1) - 1;   // the last sample before the arrest
      } else {
        std::vector<double> d{tail - af[j], tail - af[j + 1]};
        std::vector<double> tt{t[j], t[j + 1]};
        t_a = crossing(tt, d, 0, level);
        const double slope = std::max(std::abs(d[0] - d[1]) / dt, step / (2.0 * w * dt));
        sigma_ta = std::hypot(sf / slope, dt / std::sqrt(12.0));
      }
    }
    ja = j;
    m.end_method = "arrest fitted as a step and ramp of the raw deceleration to the rest level, "
                   "every arrest time weighed by its likelihood (near the filtered step's half-height)";
  } else if (end == End::rest) {
    // The file writes a = 0 on its last row (the stop) by convention: the deceleration of the row
    // before holds up to it.
    t_a = t.back();
    ja = n - 2;
    step = -a[n - 2];
    m.end_method = "arrest at the last row (trace v1 file ending at v = 0)";
  }

  // Bias: the mean of the rest segment after the arrest, else of the free fall before the impact.
  const std::size_t rest_begin = std::min(n, ja + 2 * w + 1);
  const std::size_t ff_end = i0 > 2 * w ? i0 - 2 * w : 0;
  if (tr.own_format) {
    // A trace v1 file is a simulation's kinematic record (regolith predict or dem impact): no
    // sensor, no bias; and "rest" after a DEM arrest may be a slow creep, not a zero reading.
    m.bias_method = "none (trace v1 file: a simulation's kinematic signal has no sensor bias)";
  } else if (end == End::rest && n - rest_begin >= 16) {
    m.bias_mps2 = mean_of(a, rest_begin, n);
    m.bias_sigma_mps2 = m.noise_mps2 / std::sqrt(static_cast<double>(n - rest_begin));
    m.bias_method = "mean of the " + std::to_string(n - rest_begin) + " rest samples after the arrest";
  } else if (pre_free_fall && ff_end >= 16) {
    m.bias_mps2 = mean_of(a, 0, ff_end) - g;
    m.bias_sigma_mps2 = m.noise_mps2 / std::sqrt(static_cast<double>(ff_end));
    m.bias_method = "mean of the " + std::to_string(ff_end) + " free-fall samples before the impact, less g";
  } else {
    m.bias_method = "none removed (no rest or free-fall segment of 16 samples)";
  }
  const double b = m.bias_mps2, sb2 = m.bias_sigma_mps2 * m.bias_sigma_mps2;

  // Impact speed before the trace's own evidence.
  double v0 = 0.0, u = kInf;   // prior value and variance; u infinite: from the trace alone
  double prior_bias_s = 0.0;   // B: the prior's error holds the bias error times this [s]
  bool onset_in_prior = true;  // the prior is the speed at contact, not at the estimated onset
  // (with a free fall integrated to the estimated onset, its error holds g times the onset's)
  if (opt.velocity_mps) {
    v0 = *opt.velocity_mps;
    u = opt.velocity_sigma_mps * opt.velocity_sigma_mps;
    m.v_c_method = "--velocity";
  } else if (tr.own_format) {
    v0 = interp(t, tr.v_mps, t0);
    u = 0.0;
    m.v_c_method = "v column of the trace v1 file at the impact";
  } else if (opt.released_at_start) {
    // Free fall from rest at the first sample: the speed at the onset is the integral of the free
    // fall (bias removed) up to the estimated onset, the last free-fall sample held over the part
    // interval to it. Its error is the walk over the fall (u below), the bias estimate's error
    // times the fall's duration (the same bias error that slopes the collision's integral, B
    // below) and g times the onset's error (the fall's acceleration held to a misplaced onset).
    if (i0 < 2) throw TraceError("--released-at-start: the trace has no free fall before the impact");
    for (std::size_t i = 1; i < i0; ++i) v0 += 0.5 * (a[i] + a[i - 1] - 2 * b) * (t[i] - t[i - 1]);
    v0 += (a[i0 - 1] - b) * (t0 - t[i0 - 1]);
    const double tf = t0 - t.front();
    u = m.noise_mps2 * m.noise_mps2 * dt * tf;
    prior_bias_s = tf;
    onset_in_prior = false;
    m.v_c_method = "free fall integrated from rest at the first sample (--released-at-start)";
  } else if (end != End::rest) {
    throw TraceError(std::string("the trace ") +
                     (end == End::flight ? "shows a rebound (it ends in free flight)"
                                         : "ends before the projectile stops (truncated: its last samples read " +
                                               message_number(tail, 4) +
                                               " m/s^2 of kinematic acceleration where rest reads 0; if it does "
                                               "end at rest, check --signal and --positive)") +
                     ", so the impact speed cannot be taken from it: give --velocity (or --released-at-start)");
  } else {
    m.v_c_method = "deceleration integrated from the impact to the arrest (v = 0 there)";
  }
  // The velocity profile's constant offset: the prior's error and the onset timing's. The
  // integral starts at the estimated onset with the first contact sample held back to it, so a
  // late onset (by d0) leaves out the jump times d0 of the deceleration, an early one counts it
  // in: the offset is J d0 whichever speed it starts from (given, or a free fall held at g up
  // to the same onset, whose own g d0 the speed's error carries, err_v below).
  const double u_prior = u;
  const double jump_e0 = jump;   // the onset's part of the offset
  const double B = prior_bias_s;
  if (u != kInf) u += (jump_e0 * sigma_t0) * (jump_e0 * sigma_t0);

  // Integration of the raw samples (trapezoid), bias removed, from the impact.
  m.t_s = t;
  m.a_mps2.resize(n);
  for (std::size_t i = 0; i < n; ++i) m.a_mps2[i] = af[i] - b;
  std::vector<double>& v = m.v_mps;
  std::vector<double>& z = m.z_m;
  v.assign(n, 0.0);
  z.assign(n, 0.0);
  {
    const double h0 = t[i0] - t0;
    v[i0] = v0 + (a[i0] - b) * h0;
    z[i0] = v0 * h0 + 0.5 * (a[i0] - b) * h0 * h0;
    for (std::size_t i = i0 + 1; i < n; ++i) {
      const double h = t[i] - t[i - 1];
      v[i] = v[i - 1] + 0.5 * (a[i] + a[i - 1] - 2 * b) * h;
      z[i] = z[i - 1] + 0.5 * (v[i] + v[i - 1]) * h;
    }
  }

  const double q = m.noise_mps2 * m.noise_mps2 * dt;   // variance rate of the velocity's walk
  m.sigma_method = "white noise (rms from second differences) integrated, bias-estimate error, "
                   "onset and arrest timing (each fit's spread), sampling "
                   "of the integrals (Richardson) and v_c uncertainty propagated; arrest-pinned "
                   "(Gaussian conditioning); one error model for z_stop, t_stop and v_c (covariance)";

  auto fill_before = [&](double vc) {
    // Before the impact: integrated backward from it, for the output file.
    if (i0 == 0) return;
    double vv = vc, zz = 0.0, tp = t0, ap = a[i0 - 1] - b;
    for (std::size_t i = i0; i-- > 0;) {
      const double h = tp - t[i];
      const double vn = vv - 0.5 * (ap + a[i] - b) * h;
      zz -= 0.5 * (vv + vn) * h;
      vv = vn;
      v[i] = vv;
      z[i] = zz;
      tp = t[i];
      ap = a[i] - b;
    }
  };

  const double thr_v = opt.vstar_threshold * speed_scale;
  if (end == End::rest) {
    const double T = t_a - t0;
    if (T * fs < opt.min_collision_samples)
      throw TraceError("sample rate " + hz(fs) + " of " + tr.source + " is too low for this collision of " +
                       message_number(T, 3) + " s: at least " + hz(opt.min_collision_samples / T) +
                       " needed (" + std::to_string(opt.min_collision_samples) + " samples over the collision)");
    // What the velocity misses of 0 at the arrest: the last decelerating sample is held up to the
    // arrest (the trapezoid across the step would count half of it over the whole interval).
    const double h_a = std::max(0.0, t_a - t[ja]);
    const double r = v[ja] + (a[ja] - b) * h_a;
    const double z_end = z[ja] + v[ja] * h_a + 0.5 * (a[ja] - b) * h_a * h_a;
    // Timing errors: a misplaced onset moves the integral by the deceleration jump there, a
    // misplaced arrest by the step to rest (both over the interval of the error).
    const double e_arrest = step * sigma_ta;
    const double C = q * T + sb2 * (B + T) * (B + T) + (u == kInf ? 0.0 : e_arrest * e_arrest);
    // The velocity error e(s) = e(0) + walk + bias slope is Gaussian and e(T) = r is known: the
    // conditional mean E[e(s) | e(T) = r] is removed, with the gains k_v (the prior's error),
    // k_z (the depth integral's) and, below, k_s (the velocity's at the duration's end).
    std::vector<double> corr_v(n, 0.0), corr_z(n, 0.0);
    double corr_z_T = 0.0;   // the correction of the depth at the arrest
    double k = 0.0, k_v = 1.0, k_z = T;   // with no prior (u infinite): r itself
    // The trapezoid rule's own error of the velocity and depth integrals (Richardson).
    const auto [e_sv, e_sz] = sampling_error(t, af, i0, ja);
    if (u == kInf) {
      for (std::size_t i = i0; i < n; ++i) {
        const double s = std::min(t[i], t_a) - t0;
        corr_v[i] = r;
        corr_z[i] = r * s;
      }
      corr_z_T = r * T;
      m.v_c_mps = v0 - r;
    } else {
      const double den = u + C;
      k = den > 0 ? 1.0 / den : 0.0;
      for (std::size_t i = i0; i < n; ++i) {
        const double s = std::min(t[i], t_a) - t0;
        // Cov(e(s), r) and its integral over [0, s], the bias error shared through B.
        corr_v[i] = (u + q * s + sb2 * (B + s) * (B + T)) * k * r;
        corr_z[i] = (u * s + 0.5 * q * s * s + sb2 * (B + T) * (B * s + 0.5 * s * s)) * k * r;
      }
      k_z = (u * T + 0.5 * q * T * T + sb2 * (B + T) * (B * T + 0.5 * T * T)) * k;
      k_v = (u_prior + sb2 * B * (B + T)) * k;
      corr_z_T = k_z * r;
      m.v_c_mps = v0 - k_v * r;
      // The given (or free-fall) speed against the trace's own: the pin's residual r has variance
      // u + C under the error model, and the integral's own error e_sv beside it (what a
      // noise-free record, a simulation's, is left with); beyond 5 sigma the two speeds disagree
      // (a wrong --velocity, a unit slip, a trace that does not begin at release).
      const double den_check = den + e_sv * e_sv;
      if (den_check > 0.0 && std::abs(r) > 5.0 * std::sqrt(den_check)) {
        m.caveats.raise(util::Flag::speed_inconsistent, "the " +
                             std::string(opt.released_at_start ? "free-fall speed " : "given speed ") +
                             message_number(v0, 4) + " m/s and the deceleration integrated to the arrest (" +
                             message_number(v0 - r, 4) + " m/s) differ by " + message_number(std::abs(r) / std::sqrt(den_check), 3) +
                             " sigma; check " + (opt.released_at_start ? "--released-at-start" : "--velocity (m/s)"));
      }
      if (u > 0) m.v_c_method += " combined with the deceleration integral to the arrest";
    }
    for (std::size_t i = i0; i < n; ++i) {
      v[i] -= corr_v[i];
      z[i] -= corr_z[i];
      if (t[i] >= t_a) v[i] = 0.0;
    }
    fill_before(m.v_c_mps);
    const double z_a = z_end - corr_z_T;
    for (std::size_t i = i0; i < n; ++i)
      if (t[i] >= t_a) z[i] = z_a;
    m.z_stop_m = z_a;
    m.t_arrest_s = t_a;
    m.t_arrest_sigma_s = sigma_ta;

    // Duration: first v* < threshold after the speed peak.
    std::size_t ip = i0;
    for (std::size_t i = i0; i <= ja && i < n; ++i)
      if (v[i] > v[ip]) ip = i;
    double ts = t_a;
    const bool to_arrest = !(v[ip] > thr_v);
    if (v[ip] > thr_v) {
      for (std::size_t i = ip + 1; i < n && t[i] <= t_a; ++i)
        if (v[i] < thr_v) {
          ts = crossing(t, v, i - 1, thr_v);
          break;
        }
      m.end_method += "; duration to the first v* < " + message_number(opt.vstar_threshold, 3) + " after the speed peak";
    } else {
      m.end_method += "; duration to the arrest (v* never exceeds " + message_number(opt.vstar_threshold, 3) + ")";
    }
    const double s = ts - t0;
    const double k_s = u == kInf ? 1.0 : (u + q * s + sb2 * (B + s) * (B + T)) * k;
    const double decel = std::max(step, 1e-300);
    m.t_stop_s = s;

    // The three estimates' errors, each a combination of the same sources, and so their
    // covariance. A late onset (by d0) lowers v_c by the jump there times d0 and the depth by
    // v_c d0, and shortens the duration by d0; the pin r = e(T) - step d_arrest.
    ErrorTerms pin;   // r
    pin.prior = 1.0;
    pin.onset = jump_e0;
    pin.bias = B + T;
    pin.walk_end = 1.0;
    pin.arrest = -step;
    ErrorTerms err_v;   // v_c: the prior's error less what the pin says of it
    err_v.prior = 1.0;
    err_v.bias = B;
    // A free fall held at g up to the estimated onset is g d0 off the speed at contact (before,
    // this was taken as -J d0, the true speed at the misplaced onset, and overstated the speed's
    // error and its correlation with the depth: 0.88 stated against 0.67 over 400 drops).
    err_v.onset = onset_in_prior ? 0.0 : g;
    err_v.sampling_v = 1.0;
    err_v = err_v - k_v * pin;
    ErrorTerms err_z;   // depth: the integral of e less the pin's part, and the onset's travel
    err_z.prior = T;
    err_z.onset = jump_e0 * T - m.v_c_mps;
    err_z.bias = B * T + 0.5 * T * T;
    err_z.walk_integral = 1.0;
    err_z.sampling_z = 1.0;
    err_z = err_z - k_z * pin;
    ErrorTerms err_t;   // duration
    if (to_arrest) {
      err_t.onset = -1.0;
      err_t.arrest = 1.0;
    } else {   // the velocity's error at s over the deceleration there, and the onset's shift
      ErrorTerms e_s;
      e_s.prior = 1.0;
      e_s.onset = jump_e0;
      e_s.bias = B + s;
      e_s.walk_at_s = 1.0;
      e_s.sampling_v = 1.0;
      err_t = (1.0 / decel) * (e_s - k_s * pin);
      err_t.onset -= 1.0;
    }
    ErrorSources src;
    src.prior = u_prior == kInf ? 0.0 : u_prior;   // with no prior its coefficients cancel
    src.onset = sigma_t0 * sigma_t0;
    src.arrest = sigma_ta * sigma_ta;
    src.bias = sb2;
    src.sampling_v = e_sv * e_sv;
    src.sampling_z = e_sz * e_sz;
    src.q = q;
    src.T = T;
    src.s = std::clamp(s, 0.0, T);
    const ErrorTerms* e3[3] = {&err_z, &err_t, &err_v};
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c) m.covariance[a][c] = covariance(*e3[a], *e3[c], src);
    m.z_stop_sigma_m = std::sqrt(std::max(0.0, m.covariance[kDepth][kDepth]));
    m.t_stop_sigma_s = std::sqrt(std::max(0.0, m.covariance[kDuration][kDuration]));
    m.v_c_sigma_mps = std::sqrt(std::max(0.0, m.covariance[kSpeed][kSpeed]));

    // Peak deceleration, filtered, between impact and arrest.
    double peak = -kInf;
    for (std::size_t i = i0; i <= ja && i < n; ++i) peak = std::max(peak, -(af[i] - b));
    m.a_peak_mps2 = peak;
  } else {
    // No arrest: integrate forward from the given speed, unpinned.
    m.v_c_mps = v0;
    m.v_c_sigma_mps = std::sqrt(u + sb2 * B * B);
    fill_before(v0);
    double peak = -kInf;
    for (std::size_t i = i0; i < n; ++i) peak = std::max(peak, -(af[i] - b));
    m.a_peak_mps2 = peak;
    if (end == End::flight) {
      // Deepest point: the first v = 0 after the speed peak; duration to v* < threshold there.
      std::size_t ip = i0;
      for (std::size_t i = i0; i < n; ++i)
        if (v[i] > v[ip]) ip = i;
      std::size_t k = n;
      for (std::size_t i = ip + 1; i < n; ++i)
        if (v[i] <= 0) {
          k = i;
          break;
        }
      if (k == n) throw TraceError(tr.source + ": ends in free flight but the integrated velocity never turns upward; check --velocity");
      const double tz = crossing(t, v, k - 1, 0.0);
      double ts = tz;
      for (std::size_t i = ip + 1; i <= k; ++i)
        if (v[i] < thr_v) {
          ts = crossing(t, v, i - 1, thr_v);
          break;
        }
      const double T = tz - t0;
      const double var_Z = u * T * T + q * T * T * T / 3.0 + sb2 * std::pow(B * T + 0.5 * T * T, 2);
      const double var_v = u + q * T + sb2 * (B + T) * (B + T);
      double vmin = 0.0;
      for (std::size_t i = k; i < n; ++i) vmin = std::min(vmin, v[i]);
      m.z_stop_m = interp(t, z, tz);
      m.z_stop_sigma_m = std::sqrt(var_Z + std::pow(v0 * sigma_t0, 2));
      const double decel = std::max(1e-300, std::abs((v[k - 1] - v[k]) / (t[k] - t[k - 1])));
      m.t_stop_s = ts - t0;
      m.t_stop_sigma_s = std::sqrt(var_v / (decel * decel) + sigma_t0 * sigma_t0 + dt * dt / 12.0);
      m.end_method = "rebound: depth at the first v = 0 (deepest point), duration to v* < threshold before it";
      m.caveats.raise(util::Flag::rebound, "the projectile moves back up (up to " + message_number(-vmin, 3) +
                                               " m/s) and the trace ends in free flight; z_stop is the deepest point");
    } else {
      m.end_method = "none: the trace ends before the projectile stops";
      m.caveats.raise(util::Flag::truncated, "the trace ends at t = " + message_number(t.back()) +
                           " s still decelerating (" + message_number(-(tail - b), 3) +
                           " m/s^2) at v = " + message_number(v.back(), 3) + " m/s, z = " +
                           message_number(z.back(), 4) + " m: z_stop and t_stop exceed these and are not reported "
                           "(if the trace does end at rest, check --signal and --positive)");
    }
  }
  m.a_peak_sigma_mps2 = std::sqrt(sf * sf + sb2);

  // A trace v1 file carries the simulation's own z and v: depth and duration are read from them
  // (exact to the sampling), not integrated from a. Duration: the first v* < threshold after the
  // speed peak; depth: the last row when the file ends at v = 0 (predict), else z there (a DEM
  // run stops at that criterion while the projectile may still creep).
  if (tr.own_format && tr.v_mps.size() == n && tr.z_m.size() == n &&
      !m.caveats.has(util::Flag::rebound)) {
    std::size_t ip = i0;
    for (std::size_t i = i0; i < n; ++i)
      if (tr.v_mps[i] > tr.v_mps[ip]) ip = i;
    std::size_t k = n;
    for (std::size_t i = ip + 1; i < n; ++i)
      if (tr.v_mps[i] < thr_v) {
        k = i;
        break;
      }
    if (k < n) {
      const double f = tr.v_mps[k - 1] > tr.v_mps[k]
                           ? (tr.v_mps[k - 1] - thr_v) / (tr.v_mps[k - 1] - tr.v_mps[k]) : 1.0;
      const double tc = t[k - 1] + f * (t[k] - t[k - 1]);
      const bool ends_at_rest = tr.v_mps.back() == 0.0;
      const double zc = ends_at_rest ? tr.z_m.back()
                                     : tr.z_m[k - 1] + f * (tr.z_m[k] - tr.z_m[k - 1]);
      m.t_stop_s = tc - t0;
      m.t_stop_sigma_s = std::sqrt(std::pow((t[k] - t[k - 1]) / std::sqrt(12.0), 2) +
                                   sigma_t0 * sigma_t0);
      m.z_stop_m = zc;
      // The sampling: a third of the depth change over the sample step at the end (the file's
      // states themselves are taken as exact).
      m.z_stop_sigma_m = ends_at_rest ? std::abs(tr.z_m[n - 1] - tr.z_m[n - 2]) / 3.0
                                      : std::abs(tr.z_m[k] - tr.z_m[k - 1]) / 3.0;
      // Ending at the criterion is the end of the collision, even while still decelerating.
      m.caveats.lower(util::Flag::truncated);
      m.end_method = std::string("trace v1 file: its own v column, first v* < ") +
                     message_number(opt.vstar_threshold, 3) + " after the speed peak; depth from its z column " +
                     (ends_at_rest ? "at the last row (v = 0)" : "at that instant");
    }
  }

  if (tr.clipped_runs > 0) {
    m.caveats.raise(util::Flag::clipped, std::to_string(tr.clipped_runs) +
                         " runs of 3 or more equal samples at the column's extreme (saturated "
                         "sensor): a_peak is a lower bound");
  }
  if (!tr.lateral1_mps2.empty()) {
    const double te = m.t_arrest_s ? *m.t_arrest_s : t.back();
    double l1 = 0.0, l2 = 0.0, m1 = 0.0, m2 = 0.0;
    if (rest_begin + 16 <= n) {
      m1 = mean_of(tr.lateral1_mps2, rest_begin, n);
      m2 = mean_of(tr.lateral2_mps2, rest_begin, n);
    }
    for (std::size_t i = i0 + 1; i < n && t[i] <= te; ++i) {
      const double h = t[i] - t[i - 1];
      l1 += 0.5 * (tr.lateral1_mps2[i] + tr.lateral1_mps2[i - 1] - 2 * m1) * h;
      l2 += 0.5 * (tr.lateral2_mps2[i] + tr.lateral2_mps2[i - 1] - 2 * m2) * h;
    }
    const double ratio = std::hypot(l1, l2) / std::max(m.v_c_mps, 1e-300);
    if (ratio > opt.oblique_tan) {
      m.caveats.raise(util::Flag::oblique, "the lateral axes take up " + message_number(ratio, 3) +
                           " of the vertical speed change over the collision (impact about " +
                           message_number(std::atan(ratio) * 180.0 / 3.14159265358979323846, 3) +
                           " deg off the axis; the vertical model applies to normal impacts)");
    }
  }
  // Depths no continuum model of this kind was tested at, or implausible for the stated diameter
  // (a diameter in cm or mm given as m): named flags, the numbers stand.
  if (m.z_stop_m && *m.z_stop_m > 10.0 * D) {
    m.caveats.raise(util::Flag::beyond_10_diameters, "z_stop = " + message_number(*m.z_stop_m, 4) + " m is " +
                         message_number(*m.z_stop_m / D, 3) + " diameters deep (--diameter " + message_number(D) +
                         " m): beyond 10 D the collision model is untested; check --diameter (m) and the units");
  } else if (m.z_stop_m && *m.z_stop_m < 0.02 * D && !tr.own_format) {
    m.caveats.raise(util::Flag::shallow_for_diameter, "z_stop / D = " + message_number(*m.z_stop_m / D, 3) + " and Fr = " +
                         message_number(m.v_c_mps / speed_scale, 3) + " for --diameter " + message_number(D) +
                         " m: implausibly shallow and slow; is the diameter in cm or mm? (--diameter is in m, and "
                         "it sets the filter's cut-off)");
  }
  for (const auto& s : tr.warnings) m.caveats.warnings.push_back(s);
  // Where the joint error model of the pinned integration does not make the numbers (a trace v1
  // file's own columns, a rebound, a truncated trace), the errors are taken as independent.
  if (tr.own_format || !m.t_arrest_s) {
    m.covariance = {};
    m.covariance[kDepth][kDepth] = std::pow(m.z_stop_sigma_m.value_or(0.0), 2);
    m.covariance[kDuration][kDuration] = std::pow(m.t_stop_sigma_s.value_or(0.0), 2);
    m.covariance[kSpeed][kSpeed] = m.v_c_sigma_mps * m.v_c_sigma_mps;
  }
  return m;
}

std::vector<Observable> observables(const Measurement& m) {
  return {{"v_c", "m/s", m.v_c_mps, m.v_c_sigma_mps},
          {"a_peak", "m/s^2", m.a_peak_mps2, m.a_peak_sigma_mps2},
          {"z_stop", "m", m.z_stop_m, m.z_stop_sigma_m},
          {"t_stop", "s", m.t_stop_s, m.t_stop_sigma_s},
          {"t_impact", "s", m.t_impact_s, m.t_impact_sigma_s}};
}

std::vector<std::pair<const char*, std::string>> method_sentences(const Measurement& m) {
  return {{"filter", m.filter_method}, {"onset", m.onset_method}, {"v_c", m.v_c_method},
          {"end", m.end_method},       {"bias", m.bias_method},   {"sigma", m.sigma_method}};
}

}  // namespace regolith::telemetry
