// The composition of telemetry::measure's stages (measure_stages.h), and what every client writes
// of a measurement.
#include "regolith/telemetry/measure.h"

#include <algorithm>
#include <cmath>

#include "regolith/model/parameters.h"
#include "regolith/telemetry/measure_stages.h"
#include "samples.h"

namespace regolith::telemetry {

using model::message_number;
using samples::mean_of;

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

void read_own_columns(const Trace& tr, const Onset& onset, const MeasureOptions& opt, Measurement& m) {
  // A trace v1 file carries the simulation's own z and v: depth and duration are read from them
  // (exact to the sampling), not integrated from a. Duration: the first v* < threshold after the
  // speed peak; depth: the last row when the file ends at v = 0 (predict), else z there (a DEM
  // run stops at that criterion while the projectile may still creep).
  const std::vector<double>& t = tr.t_s;
  const std::size_t n = t.size(), i0 = onset.index;
  const double t0 = onset.t_s, sigma_t0 = onset.sigma_s;
  const double thr_v = opt.stop_speed_mps();
  if (!(tr.own_format && tr.v_mps.size() == n && tr.z_m.size() == n && !m.caveats.has(util::Flag::rebound)))
    return;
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

void raise_trace_flags(const Trace& tr, const Onset& onset, const Arrest& arrest, const MeasureOptions& opt,
                       Measurement& m) {
  const std::vector<double>& t = tr.t_s;
  const std::size_t n = t.size(), i0 = onset.index, rest_begin = arrest.rest_begin;
  const double D = opt.diameter_m, speed_scale = std::sqrt(opt.gravity_mps2 * D);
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
}

Measurement measure(const Trace& tr, const MeasureOptions& opt) {
  if (const std::string e = opt.check(); !e.empty()) throw TraceError(e);
  const FilteredTrace f = filter_trace(tr, opt);
  Measurement m;
  m.sample_rate_hz = f.sample_rate_hz;
  m.cutoff_hz = f.cutoff_hz;
  m.noise_mps2 = f.noise_mps2;
  m.noise_filtered_mps2 = f.noise_filtered_mps2;
  m.filter_method = f.method;

  const Onset onset = find_onset(tr, f, opt);
  m.t_impact_s = onset.t_s;
  m.t_impact_sigma_s = onset.sigma_s;
  m.onset_method = onset.method;
  if (!onset.warning.empty()) m.caveats.warnings.push_back(onset.warning);
  const Arrest arrest = find_arrest(tr, f, onset, opt.gravity_mps2);
  m.end_method = arrest.method;
  const Bias bias = estimate_bias(tr, f, onset, arrest, opt.gravity_mps2);
  m.bias_mps2 = bias.mps2;
  m.bias_sigma_mps2 = bias.sigma_mps2;
  m.bias_method = bias.method;
  const SpeedPrior prior = speed_prior(tr, f, onset, arrest, bias, opt);
  m.v_c_method = prior.method;

  // The processed trace: filtered, bias removed; the integrals fill v and z.
  m.t_s = tr.t_s;
  m.a_mps2.resize(f.a_mps2.size());
  for (std::size_t i = 0; i < f.a_mps2.size(); ++i) m.a_mps2[i] = f.a_mps2[i] - bias.mps2;
  m.sigma_method = "white noise (rms from second differences) integrated, bias-estimate error, "
                   "onset and arrest timing (each fit's spread), sampling "
                   "of the integrals (Richardson) and v_c uncertainty propagated; arrest-pinned "
                   "(Gaussian conditioning); one error model for z_stop, t_stop and v_c (covariance)";
  if (arrest.end == TraceEnd::rest) integrate_pinned(tr, f, onset, arrest, bias, prior, opt, m);
  else integrate_unpinned(tr, f, onset, arrest, bias, prior, opt, m);

  read_own_columns(tr, onset, opt, m);
  raise_trace_flags(tr, onset, arrest, opt, m);
  // Where the joint error model of the pinned integration does not make the numbers (a trace v1
  // file's own columns, a rebound, a truncated trace), the errors are taken as independent.
  if (tr.own_format || !m.t_arrest_s) {
    m.covariance = {};
    m.uniform_timing.clear();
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
