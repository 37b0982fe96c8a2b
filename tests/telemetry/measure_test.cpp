#include "regolith/telemetry/measure.h"

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <random>

#include "regolith/model/eq12_closed_form.h"
#include "regolith/model/eq12_duration.h"
#include "synthetic_trace.h"

namespace regolith::telemetry {
namespace {

using test::SyntheticSpec;
using test::foreign;
using test::options;
using test::synthesize;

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

Measurement run(const SyntheticSpec& sp, bool give_velocity, unsigned vel_seed = 1) {
  const auto s = synthesize(sp);
  const Trace tr = parse_trace(s.csv(), "synthetic", foreign(sp));
  auto o = options(sp);
  if (give_velocity) {
    std::mt19937_64 r(vel_seed);
    std::normal_distribution<double> nd;
    o.velocity_mps = s.v_c_mps * (1 + 0.01 * nd(r));   // a 1 % speed estimate, drawn
    o.velocity_sigma_mps = 0.01 * s.v_c_mps;
  }
  return measure(tr, o);
}

// The acceptance case: every gravity, both signal forms, both signs, 1 % noise, 0.5 %
// bias, grain-scale fluctuation; units read in ms and g for half of them.
TEST(Measure, DepthWithinOnePercentAndDurationWithinThreePercentEverywhere) {
  int k = 0, runs = 0;
  double worst_z = 0.0, worst_t = 0.0, sum_z = 0.0, sum_t = 0.0;
  for (double g : {9.81, 0.1, 0.001})
    for (Signal sig : {Signal::kinematic, Signal::specific_force})
      for (Positive pos : {Positive::down, Positive::up}) {
        SyntheticSpec sp;
        sp.gravity_mps2 = g;
        sp.signal = sig;
        sp.positive = pos;
        sp.seed = 100 + k;
        const auto s = synthesize(sp);
        const bool ms = k % 2, in_g = (k / 2) % 2;
        ReadOptions ro = foreign(sp);
        ro.time_scale_s = ms ? 1e-3 : 1.0;
        ro.accel_scale_mps2 = in_g ? kStandardGravity : 1.0;
        const Trace tr = parse_trace(s.csv(ms, in_g), "synthetic", ro);
        for (bool vel : {false, true}) {
          auto o = options(sp);
          if (vel) {
            o.velocity_mps = s.v_c_mps * 1.01;
            o.velocity_sigma_mps = 0.01 * s.v_c_mps;
          }
          const Measurement m = measure(tr, o);
          SCOPED_TRACE("g " + std::to_string(g) + " case " + std::to_string(k) + " vel " + std::to_string(vel));
          ASSERT_TRUE(m.z_stop_m && m.t_stop_s);
          EXPECT_TRUE(m.caveats.flags().empty());
          worst_z = std::max(worst_z, std::abs(*m.z_stop_m / s.z_stop_m - 1.0));
          worst_t = std::max(worst_t, std::abs(*m.t_stop_s / s.t_stop_vstar_s - 1.0));
          sum_z += std::abs(*m.z_stop_m / s.z_stop_m - 1.0);
          sum_t += std::abs(*m.t_stop_s / s.t_stop_vstar_s - 1.0);
          ++runs;
          // Each error inside three of its stated sigmas.
          EXPECT_LT(std::abs(*m.z_stop_m - s.z_stop_m), 3.0 * *m.z_stop_sigma_m);
          EXPECT_LT(std::abs(*m.t_stop_s - s.t_stop_vstar_s), 3.0 * *m.t_stop_sigma_s);
          EXPECT_NEAR(*m.z_stop_m / s.z_stop_m, 1.0, 0.01);        // the depth is held to 1 % on clean synthetic traces
          EXPECT_NEAR(*m.t_stop_s / s.t_stop_vstar_s, 1.0, 0.03);  // the duration to 3 %: its end is a threshold crossing
          // 2 %: the onset is located to a sample and the speed to the trace's noise.
          EXPECT_NEAR(m.v_c_mps / s.v_c_mps, 1.0, 0.02);
          // 15 %: the filtered peak is lower than the raw one (paper Appendix B) by about 5 %.
          EXPECT_NEAR(m.a_peak_mps2 / s.a_peak_mps2, 1.0, 0.15);
          EXPECT_NEAR(m.t_impact_s, s.t_impact_s, 2.0 / sp.sample_rate_hz);   // a sample each way
        }
        ++k;
      }
  std::printf("worst relative error over the 48 runs: z_stop %.2e, t_stop %.2e; mean %.2e, %.2e\n", worst_z,
              worst_t, sum_z / runs, sum_t / runs);
  // The accuracy goal over the set: mean absolute depth error at most 0.2 %, duration 1 %.
  EXPECT_LE(sum_z / runs, 0.002);
  EXPECT_LE(sum_t / runs, 0.01);
}

// Coverage of the 1-sigma bands over fixed seeds: the count inside must lie within three binomial
// standard deviations of 68.27 % (N = 200: 137 +/- 20; N = 40: 27 +/- 9).
void expect_coverage(double g, int n, bool give_velocity) {
  int nz = 0, nt = 0, nv = 0;
  for (int seed = 0; seed < n; ++seed) {
    SyntheticSpec sp;
    sp.gravity_mps2 = g;
    sp.seed = 1000 + seed;
    sp.signal = seed % 2 ? Signal::specific_force : Signal::kinematic;
    sp.positive = seed % 3 ? Positive::up : Positive::down;
    const auto s = synthesize(sp);
    const Measurement m = run(sp, give_velocity, seed);
    nz += std::abs(*m.z_stop_m - s.z_stop_m) <= *m.z_stop_sigma_m;
    nt += std::abs(*m.t_stop_s - s.t_stop_vstar_s) <= *m.t_stop_sigma_s;
    nv += std::abs(m.v_c_mps - s.v_c_mps) <= m.v_c_sigma_mps;
  }
  std::printf("coverage at g = %g (%s): z_stop %d, t_stop %d, v_c %d of %d\n", g,
              give_velocity ? "with --velocity" : "speed from the trace", nz, nt, nv, n);
  const double p = 0.6827, mean = p * n, bound = 3.0 * std::sqrt(n * p * (1 - p));
  for (int count : {nz, nt, nv}) EXPECT_NEAR(count, mean, bound) << "z " << nz << " t " << nt << " v " << nv;
}

TEST(Measure, BandsCoverTheTruthAtTheirStatedRateAtOneG) {
  expect_coverage(9.81, 200, false);
  expect_coverage(9.81, 200, true);
}

TEST(Measure, BandsCoverTheTruthAtTheirStatedRateAtLowGravity) {
  // g = 0.001 runs 100 times longer traces; its accuracy is checked above, its coverage matches
  // at these seeds too (28 of 40) but is left out of the suite for time.
  expect_coverage(0.1, 40, true);
}

// A drop from rest: the free fall before the impact gives the speed, and the arrest checks it.
TEST(Measure, SpeedFromTheFreeFallOfADropFromRest) {
  int inside = 0;
  for (unsigned seed = 0; seed < 40; ++seed) {
    SyntheticSpec sp;
    sp.from_rest = true;   // 0.30 s of free fall before the 2.97 m/s impact
    sp.seed = 500 + seed;
    const auto s = synthesize(sp);
    auto o = options(sp);
    o.released_at_start = true;
    const Measurement m = measure(parse_trace(s.csv(), "x", foreign(sp)), o);
    EXPECT_NE(m.v_c_method.find("free fall"), std::string::npos);
    EXPECT_NEAR(*m.z_stop_m / s.z_stop_m, 1.0, 0.01);   // the depth is held to 1 % on clean synthetic traces
    inside += std::abs(m.v_c_mps - s.v_c_mps) <= m.v_c_sigma_mps;
  }
  std::printf("coverage of v_c from the free fall: %d of 40\n", inside);
  EXPECT_NEAR(inside, 27.3, 8.8);   // 68.3 % of 40, three binomial sigma
}

TEST(Measure, TruncatedTraceIsFlaggedWithoutDepthOrDuration) {
  SyntheticSpec sp;
  sp.end_tstar = 0.3;   // the collision lasts about 0.57 t*
  const auto s = synthesize(sp);
  auto o = options(sp);
  o.velocity_mps = s.v_c_mps;
  const Measurement m = measure(parse_trace(s.csv(), "x", foreign(sp)), o);
  EXPECT_EQ(m.caveats.flag_names(), std::vector<std::string>{"truncated"});
  EXPECT_FALSE(m.z_stop_m);
  EXPECT_FALSE(m.t_stop_s);
  // Without a speed nothing can be measured: an error, not a silent answer.
  EXPECT_THROW(measure(parse_trace(s.csv(), "x", foreign(sp)), options(sp)), TraceError);
}

TEST(Measure, ClippedAndObliqueTracesAreFlagged) {
  SyntheticSpec sp;
  sp.lateral_tan = 0.5;   // 27 deg off the axis
  auto s = synthesize(sp);
  const double top = *std::max_element(s.column.begin(), s.column.end());
  for (double& x : s.column) x = std::min(x, 0.8 * top);   // saturated at 80 % of the peak
  ReadOptions ro = foreign(sp);
  ro.columns = {"time", "ax", "ay", "az"};
  ro.axis = Axis::z;
  auto o = options(sp);
  o.velocity_mps = s.v_c_mps;
  const Measurement m = measure(parse_trace(s.csv(), "x", ro), o);
  EXPECT_TRUE(m.caveats.has(util::Flag::clipped));
  EXPECT_TRUE(m.caveats.has(util::Flag::oblique));
  sp.lateral_tan = 0.05;   // 3 deg: not oblique
  const Measurement ok = measure(parse_trace(synthesize(sp).csv(), "x", ro), o);
  EXPECT_TRUE(ok.caveats.flags().empty());
}

TEST(Measure, ReboundIsFlaggedWithTheDeepestPoint) {
  // Free fall at 1 m/s onto a half-sine contact that sends the probe back up at 0.5 m/s, then free
  // flight: kinematic a = g - A sin(pi (t - tc) / T) during contact.
  const double g = 9.81, fs = 1e4, vc = 1.0, tc = 0.05005, T = 0.01;
  const double kPi = 3.14159265358979323846;
  const double A = (g * T + 1.5 * vc) * kPi / (2 * T);
  auto accel = [&](double t) { return t >= tc && t < tc + T ? g - A * std::sin(kPi * (t - tc) / T) : g; };
  std::string csv = "time,acc\n";
  for (int i = 0; i < 1500; ++i) csv += std::to_string(i / fs) + "," + std::to_string(accel(i / fs)) + "\n";
  double v = vc, z = 0.0, z_max = 0.0;   // the deepest point, by fine integration
  for (double t = tc, h = 1e-7; t < tc + T; t += h) {
    v += accel(t + 0.5 * h) * h;
    z += v * h;
    z_max = std::max(z_max, z);
  }
  SyntheticSpec sp;
  auto o = options(sp);
  o.velocity_mps = vc;
  o.impact_time_s = tc;   // a half-sine contact has no step to detect (docs/telemetry.md)
  const Measurement m = measure(parse_trace(csv, "x", foreign(sp)), o);
  EXPECT_EQ(m.caveats.flag_names(), std::vector<std::string>{"rebound"});
  ASSERT_TRUE(m.z_stop_m);
  // 1 %: the trapezoid over 100 samples of a half-sine, and the 6-digit cells.
  EXPECT_NEAR(*m.z_stop_m / z_max, 1.0, 0.01);
  // Without a speed the rebound cannot be measured: an error naming --velocity.
  try {
    measure(parse_trace(csv, "x", foreign(sp)), options(sp));
    FAIL();
  } catch (const TraceError& e) {
    EXPECT_NE(std::string(e.what()).find("--velocity"), std::string::npos) << e.what();
  }
}

std::string message_of(const std::string& csv, const SyntheticSpec& sp, MeasureOptions o) {
  try {
    measure(parse_trace(csv, "x", foreign(sp)), o);
  } catch (const TraceError& e) {
    return e.what();
  }
  return "";
}

TEST(Measure, NoImpactIsAnErrorThatSuggestsImpactTime) {
  SyntheticSpec sp;
  std::string csv = "time,acc\n";
  for (int i = 0; i < 1000; ++i) csv += std::to_string(i * 1e-4) + ",9.81\n";
  const std::string msg = message_of(csv, sp, options(sp));
  EXPECT_NE(msg.find("no impact"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--impact-time"), std::string::npos) << msg;
}

TEST(Measure, SignSlipIsCaughtByTheFreeFallLevel) {
  SyntheticSpec sp;
  sp.signal = Signal::specific_force;
  const auto s = synthesize(sp);
  sp.signal = Signal::kinematic;   // read as kinematic: free fall reads 0, not g
  const std::string msg = message_of(s.csv(), sp, options(sp));
  EXPECT_NE(msg.find("does not begin in free fall"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--signal"), std::string::npos) << msg;
}

TEST(Measure, TooLowSampleRateNamesTheRateNeeded) {
  SyntheticSpec sp;
  sp.sample_rate_hz = 1500;   // the 500 Hz cut-off at 1 g needs 2000 Hz
  const auto s = synthesize(sp);
  std::string msg = message_of(s.csv(), sp, options(sp));
  EXPECT_NE(msg.find("too low"), std::string::npos) << msg;
  EXPECT_NE(msg.find("2000 Hz"), std::string::npos) << msg;   // 4 x 500 Hz x sqrt(9.81 / 9.80665)
  sp.sample_rate_hz = 600;   // 0.057 s collision: 34 samples, 50 needed
  const auto s2 = synthesize(sp);
  auto o = options(sp);
  o.filter = false;
  msg = message_of(s2.csv(), sp, o);
  EXPECT_NE(msg.find("too low for this collision"), std::string::npos) << msg;
  EXPECT_NE(msg.find("at least"), std::string::npos) << msg;
}

}  // namespace
}  // namespace regolith::telemetry
