// Stages 2 and 3 of telemetry::measure: the impact onset and the arrest, each fitted to the raw
// samples as a step and ramp of the deceleration (the arrest in reversed time).
#include <algorithm>
#include <cmath>
#include <limits>

#include "regolith/model/parameters.h"
#include "regolith/telemetry/measure_stages.h"
#include "samples.h"

namespace regolith::telemetry {

using model::message_number;
using samples::crossing;
using samples::median_of;

// The deceleration d = pre - a is c before the contact at t_c and c + J + K (t - t_c) after it;
// for every candidate t_c the level, step and ramp are least squares (closed form from running
// sums), and exp(-SSE / 2 sigma^2) weighs t_c (uniform prior over the candidates). The onset is
// the weighted mean, its sigma the weighted spread: a sharp step gives the uniform spread within
// its sample interval, dt / sqrt(12); a soft contact the spread its slope allows against the noise.
StepFit fit_step_and_ramp(const std::vector<double>& t, const std::vector<double>& a, double pre,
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
  StepFit f;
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

Onset find_onset(const Trace& tr, const FilteredTrace& f, const MeasureOptions& opt) {
  const std::vector<double>& t = tr.t_s;
  const std::vector<double>& a = tr.a_mps2;
  const std::vector<double>& af = f.a_mps2;
  const std::size_t n = t.size();
  const std::size_t w = f.step_halfwidth;
  const double g = opt.gravity_mps2, sf = f.noise_filtered_mps2;
  Onset o;
  o.t_s = t.front();
  double fitted_level = std::numeric_limits<double>::quiet_NaN();   // the free fall's, when fitted
  if (opt.impact_time_s) {
    o.t_s = *opt.impact_time_s;
    if (!(o.t_s >= t.front() && o.t_s < t.back()))
      throw TraceError("--impact-time = " + message_number(o.t_s) + " s is out of range: must lie in [" +
                       message_number(t.front()) + ", " + message_number(t.back()) + ") s, the trace's span");
    o.method = "--impact-time (taken as exact)";
  } else if (tr.own_format) {
    std::size_t i = 0;
    while (i < n && tr.z_m[i] < 0) ++i;
    if (i == n) throw TraceError(tr.source + ": z never reaches 0 (no first contact in the trace)");
    o.t_s = i == 0 ? t[0] : crossing(t, tr.z_m, i - 1, 0.0);
    o.method = "z column of the trace v1 file (first z >= 0)";
  } else {
    const std::size_t seg = f.level_samples;
    const double pre = median_of(af, 0, seg);
    const double off = std::abs(pre - g);
    if (off > f.level_tolerance_mps2) {
      // Nearer 0 (a specific force read as kinematic) or -g (the sign) than g: a slip. Nearer g, it
      // is g and a sensor bias: at 1e-3 m/s^2 an accelerometer's bias of a fraction of a percent of
      // its range is already more than g/4, and the bias estimate removes it. Beyond 5 g it is a
      // slip again: m/s^2 read as g puts the free fall at 9.81 g.
      if (std::abs(pre) <= off || std::abs(pre + g) <= off || off >= 4.0 * g)
        throw TraceError(tr.source + " does not begin in free fall: its first " + std::to_string(seg) +
                         " samples read " + message_number(pre, 4) + " m/s^2 of kinematic acceleration, not g = " +
                         message_number(g) + " +/- " + message_number(f.level_tolerance_mps2, 3) +
                         " (check --signal and --positive, or give --impact-time)");
      o.warning = "the free fall reads " + message_number(pre, 4) + " m/s^2, " + message_number(pre - g, 3) +
                  " m/s^2 off g = " + message_number(g) + " (beyond +/- " +
                  message_number(f.level_tolerance_mps2, 3) +
                  "): taken as g and a sensor bias; if the sensor has none, check --gravity, --signal and --positive";
      o.bias_mps2 = pre - g;
    }
    o.after_free_fall = true;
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
    const StepFit fit = fit_step_and_ramp(t, a, pre, fb, fe, cb, ce, f.noise_mps2);
    o.t_s = fit.t0_s;
    o.sigma_s = fit.sigma_s;
    fitted_level = pre;
    o.method = "fit of a step and ramp of the raw deceleration to the free fall, every onset "
               "time weighed by its likelihood (near the first rise above " +
               message_number(opt.onset_noise_factor, 2) + " filtered-noise sigma)";
  }
  o.index = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), o.t_s) - t.begin());
  if (o.index + 2 >= n) throw TraceError(tr.source + ": the trace ends at the impact");
  // What a misplaced onset moves the integral by, per second: the deceleration of the first
  // contact sample, which the integral holds back to the onset (noise and all, as it is used).
  // Not the fit's step at contact: on a stiff contact the deceleration falls from its first
  // value, and a step and straight ramp fitted over the window put the step up to 16 % low,
  // which understated the free-fall speed's onset error by 12 %.
  if (!std::isnan(fitted_level)) o.jump_mps2 = fitted_level - a[o.index];
  return o;
}

Arrest find_arrest(const Trace& tr, const FilteredTrace& f, const Onset& onset, double gravity_mps2) {
  const std::vector<double>& t = tr.t_s;
  const std::vector<double>& a = tr.a_mps2;
  const std::vector<double>& af = f.a_mps2;
  const std::size_t n = t.size();
  const std::size_t w = f.step_halfwidth, seg = f.level_samples, i0 = onset.index;
  const double g = gravity_mps2, dt = f.sample_interval_s;
  const double sf = f.noise_filtered_mps2, level_tol = f.level_tolerance_mps2;
  Arrest r;
  // How the trace ends: at rest (kinematic 0), in free flight (a rebound), or still moving.
  const double tail = median_of(af, n - seg, n);
  r.tail_mps2 = tail;
  const double end_level = tail - onset.bias_mps2;   // a bias the free fall showed shifts rest and flight alike
  if (std::abs(end_level) <= level_tol) r.end = TraceEnd::rest;
  else if (std::abs(end_level - g) <= level_tol) r.end = TraceEnd::flight;
  const bool own_v = tr.own_format && tr.v_mps.size() == n;
  const bool own_ends_at_stop = own_v && tr.v_mps.back() == 0.0;
  if (r.end == TraceEnd::moving && own_ends_at_stop) r.end = TraceEnd::rest;
  if (own_v && !own_ends_at_stop) {
    // A simulation's record that ends while still moving (dem impact stops at the v* criterion
    // or at its time cap) says how it ends in its own v column. Its acceleration level alone does
    // not: the slow creep after a DEM arrest reads as a rest level, and a step to it fitted there
    // leaves the integral pinned at 0 short of the creep's speed (a false speed_inconsistent),
    // while a run capped early, still near g, reads as free flight. A rebound is free flight with
    // the v column turned upward.
    bool upward = false;
    for (std::size_t i = i0; i < n && !upward; ++i) upward = tr.v_mps[i] < 0.0;
    r.end = upward && r.end == TraceEnd::flight ? TraceEnd::flight : TraceEnd::moving;
  }

  // The arrest: where the deceleration steps down to the rest level, at half its height.
  std::size_t ja = n - 1;   // last sample before the arrest
  double t_a = t.back(), sigma_ta = 0.0, step = 0.0;
  if (r.end == TraceEnd::rest && !(own_ends_at_stop && std::abs(tail) > level_tol)) {
    const double thr = std::max(6.0 * sf, 0.05 * g);
    std::size_t ix = n;
    for (std::size_t i = n; i-- > i0;)
      if (tail - af[i] > thr) {
        ix = i;
        break;
      }
    if (ix == n) throw TraceError("no deceleration found in " + tr.source + " after the impact at t = " + message_number(onset.t_s) + " s");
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
        const StepFit fit = fit_step_and_ramp(rt, ra, tail, 0, len, hi - 1 - chi, hi - 1 - clo, f.noise_mps2);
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
    r.method = "arrest fitted as a step and ramp of the raw deceleration to the rest level, "
               "every arrest time weighed by its likelihood (near the filtered step's half-height)";
  } else if (r.end == TraceEnd::rest) {
    // The file writes a = 0 on its last row (the stop) by convention: the deceleration of the row
    // before holds up to it.
    t_a = t.back();
    ja = n - 2;
    step = -a[n - 2];
    r.method = "arrest at the last row (trace v1 file ending at v = 0)";
  }
  r.last_index = ja;
  r.rest_begin = std::min(n, ja + 2 * w + 1);
  r.t_s = t_a;
  r.sigma_s = sigma_ta;
  r.step_mps2 = step;
  return r;
}

}  // namespace regolith::telemetry
