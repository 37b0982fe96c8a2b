#include "regolith/model/synthetic_trace.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace regolith::model {

SyntheticTrace synthesize_trace(const SyntheticTraceSpec& sp) {
  const double g = sp.gravity_mps2, D = sp.diameter_m;
  const double tau = std::sqrt(D / g), U = std::sqrt(g * D);
  const double dt = 1.0 / sp.sample_rate_hz;
  std::mt19937_64 rng(sp.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);

  // Grain-scale field eps(z): 24 random Fourier modes with wavenumbers drawn from N(0, 1/l^2),
  // which give a smooth Gaussian field of rms grain_rel and covariance exp(-dz^2 / (2 l^2)),
  // tabulated every l/32 to 20 D and interpolated linearly.
  const double ell = sp.grain_length_d * D, dz = ell / 32.0;
  std::vector<double> eps(static_cast<std::size_t>(20.0 * D / dz) + 2, 0.0);
  for (int mode = 0; mode < 24; ++mode) {
    const double k = normal(rng) / ell, phase = 6.283185307179586 * uniform(rng);
    for (std::size_t i = 0; i < eps.size(); ++i)
      eps[i] += sp.grain_rel * std::sqrt(2.0 / 24.0) * std::cos(k * i * dz + phase);
  }
  auto eps_at = [&](double z) {
    const double x = std::clamp(z / dz, 0.0, static_cast<double>(eps.size() - 2));
    const std::size_t k = static_cast<std::size_t>(x);
    return eps[k] + (x - k) * (eps[k + 1] - eps[k]);
  };
  const auto& d = sp.drag;
  auto resisting = [&](double z, double v) {   // [m/s^2], positive upward force per mass
    return g * (d.F * std::min(z / (d.Z1 * D), 1.0) + d.H * v * v / (g * D)) * (1.0 + eps_at(z));
  };
  auto accel = [&](double z, double v) { return g - resisting(z, v); };
  struct St {
    double z, v;
  };
  auto rk4 = [&](St s, double h) {
    const double k1v = accel(s.z, s.v), k1z = s.v;
    const double k2v = accel(s.z + 0.5 * h * k1z, s.v + 0.5 * h * k1v), k2z = s.v + 0.5 * h * k1v;
    const double k3v = accel(s.z + 0.5 * h * k2z, s.v + 0.5 * h * k2v), k3z = s.v + 0.5 * h * k2v;
    const double k4v = accel(s.z + h * k3z, s.v + h * k3v), k4z = s.v + h * k3v;
    return St{s.z + h / 6 * (k1z + 2 * k2z + 2 * k3z + k4z), s.v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)};
  };

  SyntheticTrace out;
  out.v_c_mps = sp.froude * U;
  out.t_impact_s = sp.from_rest ? out.v_c_mps / g : (std::floor(sp.pre_tstar * tau / dt) + uniform(rng)) * dt;
  const double tc = out.t_impact_s;
  const double thr_v = 1e-2 * U;

  // Integrate the collision on a sub-grid aligned with the samples; record the state at samples.
  const int sub = 4;
  std::vector<double> ts, as;   // sample times after contact and their kinematic acceleration
  St s{0.0, out.v_c_mps};
  double t = tc, vmax = s.v, peak = -accel(0.0, s.v);
  bool stopped = false, crossed = false, past_peak = false;
  std::size_t k = static_cast<std::size_t>(std::floor(tc / dt)) + 1;   // next sample
  const double t_cap = sp.end_tstar > 0 ? tc + sp.end_tstar * tau : 1e300;
  while (!stopped && t < t_cap) {
    const double tk = k * dt;
    const double hstep = (tk - t) / sub;
    for (int j = 0; j < sub && !stopped; ++j) {
      St n = rk4(s, hstep);
      if (n.v <= 0.0) {   // bisect onto the stop
        double lo = 0.0, hi = 1.0;
        for (int it = 0; it < 60; ++it) {
          const double mid = 0.5 * (lo + hi);
          (rk4(s, mid * hstep).v > 0 ? lo : hi) = mid;
        }
        n = rk4(s, lo * hstep);
        out.t_stop_s = t + lo * hstep - tc;
        out.z_stop_m = n.z;
        if (!crossed) out.t_stop_vstar_s = out.t_stop_s;
        stopped = true;
        s = n;
        break;
      }
      if (n.v < s.v) past_peak = true;
      if (past_peak && !crossed && s.v >= thr_v && n.v < thr_v) {
        out.t_stop_vstar_s = t + hstep * (s.v - thr_v) / (s.v - n.v) - tc;
        crossed = true;
      }
      vmax = std::max(vmax, n.v);
      s = n;
      t += hstep;
      peak = std::max(peak, -accel(s.z, s.v));
    }
    if (stopped) break;
    t = tk;
    ts.push_back(tk);
    as.push_back(accel(s.z, s.v));
    ++k;
  }
  out.a_peak_mps2 = peak;
  const double t_end = sp.end_tstar > 0 ? t_cap : tc + out.t_stop_s + sp.post_tstar * tau;

  // Sensor: signal form, sign, bias, white noise.
  const double sigma = sp.noise_rel * peak, bias = sp.bias_rel * peak;
  const double sign = sp.positive_up ? -1.0 : 1.0;
  const double offset = sp.specific_force ? g : 0.0;
  out.three_axes = sp.lateral_tan >= 0;
  std::size_t j = 0;
  for (std::size_t i = 0; i * dt <= t_end; ++i) {
    const double ti = i * dt;
    double a = 0.0;
    if (ti < tc) a = g;
    else if (j < ts.size() && std::abs(ts[j] - ti) < 0.5 * dt) a = as[j++];
    else a = 0.0;   // at rest after the stop
    out.t_s.push_back(ti);
    out.column.push_back(sign * (a - offset) + bias + sigma * normal(rng));
    if (out.three_axes) {
      const double lat = ti >= tc ? sp.lateral_tan * (g - a) * (a != 0.0) : 0.0;
      out.lateral1.push_back(lat + sigma * normal(rng));
      out.lateral2.push_back(sigma * normal(rng));
    }
  }
  return out;
}

}  // namespace regolith::model
