// Stages 4 to 6 of telemetry::measure: the bias, the speed prior, and the integration of the raw
// samples from the onset, pinned to rest at the arrest (docs/telemetry.md, "Uncertainties").
#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>

#include "regolith/model/parameters.h"
#include "regolith/telemetry/measure_stages.h"
#include "samples.h"

namespace regolith::telemetry {

namespace {

using model::message_number;
using samples::crossing;
using samples::hz;
using samples::interp;
using samples::mean_of;
constexpr double kInf = std::numeric_limits<double>::infinity();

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

// The raw samples integrated (trapezoid), bias removed, from the onset at speed v0.
void integrate_raw(const Trace& tr, const Onset& onset, double b, double v0, std::vector<double>& v,
                   std::vector<double>& z) {
  const std::vector<double>& t = tr.t_s;
  const std::vector<double>& a = tr.a_mps2;
  const std::size_t n = t.size(), i0 = onset.index;
  v.assign(n, 0.0);
  z.assign(n, 0.0);
  const double h0 = t[i0] - onset.t_s;
  v[i0] = v0 + (a[i0] - b) * h0;
  z[i0] = v0 * h0 + 0.5 * (a[i0] - b) * h0 * h0;
  for (std::size_t i = i0 + 1; i < n; ++i) {
    const double h = t[i] - t[i - 1];
    v[i] = v[i - 1] + 0.5 * (a[i] + a[i - 1] - 2 * b) * h;
    z[i] = z[i - 1] + 0.5 * (v[i] + v[i - 1]) * h;
  }
}

// Before the impact: integrated backward from it at speed vc, for the output file.
void fill_before(const Trace& tr, const Onset& onset, double b, double vc, std::vector<double>& v,
                 std::vector<double>& z) {
  const std::vector<double>& t = tr.t_s;
  const std::vector<double>& a = tr.a_mps2;
  const std::size_t i0 = onset.index;
  if (i0 == 0) return;
  double vv = vc, zz = 0.0, tp = onset.t_s, ap = a[i0 - 1] - b;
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
}

// The velocity profile's constant offset: the prior's error and the onset timing's. The
// integral starts at the estimated onset with the first contact sample held back to it, so a
// late onset (by d0) leaves out the jump times d0 of the deceleration, an early one counts it
// in: the offset is J d0 whichever speed it starts from (given, or a free fall held at g up
// to the same onset, whose own g d0 the speed's error carries, err_v below).
double offset_variance(const SpeedPrior& prior, const Onset& onset) {
  const double u = prior.variance_m2ps2;
  if (u == kInf) return u;
  return u + (onset.jump_mps2 * onset.sigma_s) * (onset.jump_mps2 * onset.sigma_s);
}

}  // namespace

Bias estimate_bias(const Trace& tr, const FilteredTrace& f, const Onset& onset, const Arrest& arrest,
                   double gravity_mps2) {
  const std::vector<double>& a = tr.a_mps2;
  const std::size_t n = tr.t_s.size(), i0 = onset.index, w = f.step_halfwidth;
  const std::size_t rest_begin = arrest.rest_begin;
  const std::size_t ff_end = i0 > 2 * w ? i0 - 2 * w : 0;
  Bias bias;
  if (tr.own_format) {
    // A trace v1 file is a simulation's kinematic record (regolith predict or dem impact): no
    // sensor, no bias; and "rest" after a DEM arrest may be a slow creep, not a zero reading.
    bias.method = "none (trace v1 file: a simulation's kinematic signal has no sensor bias)";
  } else if (arrest.end == TraceEnd::rest && n - rest_begin >= 16) {
    bias.mps2 = mean_of(a, rest_begin, n);
    bias.sigma_mps2 = f.noise_mps2 / std::sqrt(static_cast<double>(n - rest_begin));
    bias.method = "mean of the " + std::to_string(n - rest_begin) + " rest samples after the arrest";
  } else if (onset.after_free_fall && ff_end >= 16) {
    bias.mps2 = mean_of(a, 0, ff_end) - gravity_mps2;
    bias.sigma_mps2 = f.noise_mps2 / std::sqrt(static_cast<double>(ff_end));
    bias.method = "mean of the " + std::to_string(ff_end) + " free-fall samples before the impact, less g";
  } else {
    bias.method = "none removed (no rest or free-fall segment of 16 samples)";
  }
  return bias;
}

SpeedPrior speed_prior(const Trace& tr, const FilteredTrace& f, const Onset& onset, const Arrest& arrest,
                       const Bias& bias, const MeasureOptions& opt) {
  const std::vector<double>& t = tr.t_s;
  const std::vector<double>& a = tr.a_mps2;
  const std::size_t i0 = onset.index;
  const double b = bias.mps2, t0 = onset.t_s;
  SpeedPrior p;
  if (opt.velocity_mps) {
    p.v_mps = *opt.velocity_mps;
    p.variance_m2ps2 = opt.velocity_sigma_mps * opt.velocity_sigma_mps;
    p.method = "--velocity";
  } else if (tr.own_format) {
    p.v_mps = interp(t, tr.v_mps, t0);
    p.variance_m2ps2 = 0.0;
    p.method = "v column of the trace v1 file at the impact";
  } else if (opt.released_at_start) {
    // Free fall from rest at the first sample: the speed at the onset is the integral of the free
    // fall (bias removed) up to the estimated onset, the last free-fall sample held over the part
    // interval to it. Its error is the walk over the fall (the variance below), the bias
    // estimate's error times the fall's duration (the same bias error that slopes the
    // collision's integral: the lever) and g times the onset's error (the fall's acceleration
    // held to a misplaced onset).
    if (i0 < 2) throw TraceError("--released-at-start: the trace has no free fall before the impact");
    double v0 = 0.0;
    for (std::size_t i = 1; i < i0; ++i) v0 += 0.5 * (a[i] + a[i - 1] - 2 * b) * (t[i] - t[i - 1]);
    v0 += (a[i0 - 1] - b) * (t0 - t[i0 - 1]);
    const double tf = t0 - t.front();
    p.v_mps = v0;
    p.variance_m2ps2 = f.noise_mps2 * f.noise_mps2 * f.sample_interval_s * tf;
    p.bias_lever_s = tf;
    p.at_contact = false;
    p.method = "free fall integrated from rest at the first sample (--released-at-start)";
  } else if (arrest.end != TraceEnd::rest) {
    throw TraceError(std::string("the trace ") +
                     (arrest.end == TraceEnd::flight
                          ? "shows a rebound (it ends in free flight)"
                          : "ends before the projectile stops (truncated: its last samples read " +
                                message_number(arrest.tail_mps2, 4) +
                                " m/s^2 of kinematic acceleration where rest reads " +
                                message_number(onset.bias_mps2, 4) + "; if it does "
                                "end at rest, check --signal and --positive)") +
                     ", so the impact speed cannot be taken from it: give --velocity (or --released-at-start)");
  } else {
    p.method = "deceleration integrated from the impact to the arrest (v = 0 there)";
  }
  return p;
}

void integrate_pinned(const Trace& tr, const FilteredTrace& f, const Onset& onset, const Arrest& arrest,
                      const Bias& bias, const SpeedPrior& prior, const MeasureOptions& opt, Measurement& m) {
  const std::vector<double>& t = tr.t_s;
  const std::vector<double>& a = tr.a_mps2;
  const std::vector<double>& af = f.a_mps2;
  const std::size_t n = t.size(), i0 = onset.index, ja = arrest.last_index;
  const double g = opt.gravity_mps2, fs = f.sample_rate_hz;
  const double t0 = onset.t_s, sigma_t0 = onset.sigma_s, jump_e0 = onset.jump_mps2;
  const double t_a = arrest.t_s, sigma_ta = arrest.sigma_s, step = arrest.step_mps2;
  const double b = bias.mps2, sb2 = bias.sigma_mps2 * bias.sigma_mps2;
  const double v0 = prior.v_mps, u_prior = prior.variance_m2ps2, B = prior.bias_lever_s;
  const bool onset_in_prior = prior.at_contact;
  const double u = offset_variance(prior, onset);
  const double q = f.walk_rate_m2ps3;
  const double thr_v = opt.stop_speed_mps();
  std::vector<double>& v = m.v_mps;
  std::vector<double>& z = m.z_m;
  integrate_raw(tr, onset, b, v0, v, z);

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
  fill_before(tr, onset, b, m.v_c_mps, v, z);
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
  // Of each timing's variance, the uniform spread within one sample interval (dt^2 / 12, or all
  // of it where the fit placed the step more closely) is uniform; the rest, the noise's
  // blurring of a soft step over several samples, Gaussian.
  const double dt = f.sample_interval_s;
  m.uniform_timing.clear();
  const std::tuple<const char*, double, double ErrorTerms::*> timings[2] = {
      {"onset", src.onset, &ErrorTerms::onset}, {"arrest", src.arrest, &ErrorTerms::arrest}};
  for (const auto& [what, var, term] : timings) {
    const double var_u = std::min(var, dt * dt / 12.0);
    if (!(var_u > 0.0)) continue;
    Measurement::UniformTiming u;
    u.what = what;
    u.half_width_s = std::sqrt(3.0 * var_u);
    u.coefficients = {err_z.*term, err_t.*term, err_v.*term};
    m.uniform_timing.push_back(u);
  }
  m.z_stop_sigma_m = std::sqrt(std::max(0.0, m.covariance[kDepth][kDepth]));
  m.t_stop_sigma_s = std::sqrt(std::max(0.0, m.covariance[kDuration][kDuration]));
  m.v_c_sigma_mps = std::sqrt(std::max(0.0, m.covariance[kSpeed][kSpeed]));

  // Peak deceleration, filtered, between impact and arrest.
  double peak = -kInf;
  for (std::size_t i = i0; i <= ja && i < n; ++i) peak = std::max(peak, -(af[i] - b));
  m.a_peak_mps2 = peak;
  m.a_peak_sigma_mps2 = std::sqrt(f.noise_filtered_mps2 * f.noise_filtered_mps2 + sb2);
}

void integrate_unpinned(const Trace& tr, const FilteredTrace& f, const Onset& onset, const Arrest& arrest,
                        const Bias& bias, const SpeedPrior& prior, const MeasureOptions& opt, Measurement& m) {
  const std::vector<double>& t = tr.t_s;
  const std::vector<double>& af = f.a_mps2;
  const std::size_t n = t.size(), i0 = onset.index;
  const double t0 = onset.t_s, sigma_t0 = onset.sigma_s, dt = f.sample_interval_s;
  const double b = bias.mps2, sb2 = bias.sigma_mps2 * bias.sigma_mps2;
  const double v0 = prior.v_mps, B = prior.bias_lever_s;
  const double u = offset_variance(prior, onset);
  const double q = f.walk_rate_m2ps3;
  const double thr_v = opt.stop_speed_mps();
  const double tail = arrest.tail_mps2;
  std::vector<double>& v = m.v_mps;
  std::vector<double>& z = m.z_m;
  integrate_raw(tr, onset, b, v0, v, z);

  // No arrest: integrate forward from the given speed, unpinned.
  m.v_c_mps = v0;
  m.v_c_sigma_mps = std::sqrt(u + sb2 * B * B);
  fill_before(tr, onset, b, v0, v, z);
  double peak = -kInf;
  for (std::size_t i = i0; i < n; ++i) peak = std::max(peak, -(af[i] - b));
  m.a_peak_mps2 = peak;
  if (arrest.end == TraceEnd::flight) {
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
    const double decel = -(tail - b);
    m.caveats.raise(util::Flag::truncated, "the trace ends at t = " + message_number(t.back()) + " s still " +
                         (decel >= 0.0 ? "decelerating (" + message_number(decel, 3)
                                       : "accelerating (" + message_number(-decel, 3)) +
                         " m/s^2) at v = " + message_number(v.back(), 3) + " m/s, z = " +
                         message_number(z.back(), 4) + " m: z_stop and t_stop exceed these and are not reported " +
                         (tr.own_format ? "(a simulation's record cut short, e.g. by a time cap)"
                                        : "(if the trace does end at rest, check --signal and --positive)"));
  }
  m.a_peak_sigma_mps2 = std::sqrt(f.noise_filtered_mps2 * f.noise_filtered_mps2 + sb2);
}

}  // namespace regolith::telemetry
