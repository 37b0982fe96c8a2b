#include "regolith/telemetry/measure.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "regolith/model/eq12_closed_form.h"
#include "regolith/model/eq12_duration.h"
#include "synthetic_trace.h"

namespace regolith::telemetry {
namespace {

using test::SyntheticSpec;
using test::synthesize;

ReadOptions foreign(const SyntheticSpec& sp) {
  ReadOptions o;
  o.columns = {"time", "acc"};
  o.time_scale_s = 1.0;
  o.accel_scale_mps2 = 1.0;
  o.signal = sp.signal;
  o.positive = sp.positive;
  o.gravity_mps2 = sp.gravity_mps2;
  return o;
}

MeasureOptions options(const SyntheticSpec& sp) {
  MeasureOptions o;
  o.gravity_mps2 = sp.gravity_mps2;
  o.diameter_m = sp.diameter_m;
  return o;
}

TEST(Synthetic, NoiseFreeGeneratorMatchesTheClosedForms) {
  for (double g : {9.81, 0.001}) {
    SyntheticSpec sp;
    sp.gravity_mps2 = g;
    sp.noise_rel = sp.bias_rel = sp.grain_rel = 0.0;
    const auto s = synthesize(sp);
    const double tau = std::sqrt(sp.diameter_m / g);
    // 1e-7: RK4 at a quarter sample (t* step 2.5e-4 at 1 g) has errors near 1e-9; the kink at z_1
    // costs one low-order step.
    EXPECT_NEAR(s.z_stop_m / (model::depth_scaled(sp.drag, sp.froude) * sp.diameter_m), 1.0, 1e-7);
    EXPECT_NEAR(s.t_stop_vstar_s / (model::duration_vstar_scaled(sp.drag, sp.froude) * tau), 1.0, 1e-6);
  }
}

TEST(Measure, Probe) {
  for (double g : {9.81, 0.1, 0.001}) {
    for (int sig = 0; sig < 2; ++sig) {
      for (int pos = 0; pos < 2; ++pos) {
        SyntheticSpec sp;
        sp.gravity_mps2 = g;
        sp.signal = sig ? Signal::specific_force : Signal::kinematic;
        sp.positive = pos ? Positive::up : Positive::down;
        sp.seed = 7 + sig + 2 * pos;
        const auto s = synthesize(sp);
        const Trace tr = parse_trace(s.csv(), "synthetic", foreign(sp));
        auto o = options(sp);
        o.velocity_mps = s.v_c_mps * 1.01;
        o.velocity_sigma_mps = 0.01 * s.v_c_mps;
        const Measurement m = measure(tr, o);
        std::printf("g %g sig %d pos %d: z %.5f/%.5f (%.2f s) t %.5f/%.5f (%.2f s) ti %.6f/%.6f vc %.4f/%.4f+-%.4f ap %.1f/%.1f\n", g, sig, pos,
                    *m.z_stop_m, s.z_stop_m, (*m.z_stop_m - s.z_stop_m) / *m.z_stop_sigma_m,
                    *m.t_stop_s, s.t_stop_vstar_s, (*m.t_stop_s - s.t_stop_vstar_s) / *m.t_stop_sigma_s,
                    m.t_impact_s, s.t_impact_s, m.v_c_mps, s.v_c_mps, m.v_c_sigma_mps, m.a_peak_mps2, s.a_peak_mps2);
      }
    }
  }
}

TEST(Measure, CoverageProbe) {
  for (double g : {9.81, 0.001}) for (int vel = 0; vel < 2; ++vel) {
    int nz = 0, nt = 0, nv = 0, N = g > 1 ? 200 : 30;
    for (int seed = 0; seed < N; ++seed) {
      SyntheticSpec sp;
      sp.gravity_mps2 = g;
      sp.seed = 1000 + seed;
      sp.signal = seed % 2 ? Signal::specific_force : Signal::kinematic;
      sp.positive = seed % 3 ? Positive::up : Positive::down;
      const auto s = synthesize(sp);
      const Trace tr = parse_trace(s.csv(), "synthetic", foreign(sp));
      auto o = options(sp);
      std::mt19937_64 r(seed);
      std::normal_distribution<double> nd;
      if (vel) {
        o.velocity_mps = s.v_c_mps * (1 + 0.01 * nd(r));
        o.velocity_sigma_mps = 0.01 * s.v_c_mps;
      }
      const Measurement m = measure(tr, o);
      nz += std::abs(*m.z_stop_m - s.z_stop_m) <= *m.z_stop_sigma_m;
      nt += std::abs(*m.t_stop_s - s.t_stop_vstar_s) <= *m.t_stop_sigma_s;
      nv += std::abs(m.v_c_mps - s.v_c_mps) <= m.v_c_sigma_mps;
    }
    std::printf("g %g vel %d: z %d t %d v %d of %d\n", g, vel, nz, nt, nv, N);
  }
}

}  // namespace
}  // namespace regolith::telemetry
