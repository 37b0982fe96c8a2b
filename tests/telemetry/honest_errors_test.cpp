// The telemetry layer's stated errors against the truth of synthesized traces, over fixed sets of
// seeds held to binomial (or sampling) bands: the onset on soft and stiff contacts, and the joint
// covariance of depth, duration and speed (docs/telemetry.md, "Uncertainties").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "regolith/model/parameters.h"
#include "regolith/telemetry/measure.h"
#include "synthetic_trace.h"

namespace regolith::telemetry {
namespace {

constexpr double kPi = 3.14159265358979323846;

Trace kinematic_trace(const model::SyntheticTrace& s) {
  Trace tr;
  tr.source = "synthetic";
  tr.t_s = s.t_s;
  tr.a_mps2 = s.column;   // kinematic, positive down
  return tr;
}

// A sphere of diameter D and density rho_p into sand (35 deg, 1600 kg/m^3) at Froude number fr.
model::SyntheticTraceSpec sand_impact(double D, double rho_p, double fr, double g) {
  model::SyntheticTraceSpec sp;
  sp.gravity_mps2 = g;
  sp.diameter_m = D;
  sp.froude = fr;
  model::Projectile pr;
  pr.diameter_m = D;
  pr.mass_kg = rho_p * kPi * D * D * D / 6.0;
  const model::Material sand{35.0 * kPi / 180.0, 1600.0};
  sp.drag = model::scaled(model::physical_drag(pr, sand, g));
  sp.grain_rel = 0.0;   // an exact Eq. 12 trace
  return sp;
}

struct OnsetTally {
  int n = 0, in1 = 0, in2 = 0;
  double sum_z = 0.0, sum_z2 = 0.0;
  void add(double err, double sigma) {
    const double z = err / sigma;
    ++n;
    in1 += std::abs(z) <= 1.0;
    in2 += std::abs(z) <= 2.0;
    sum_z += z;
    sum_z2 += z * z;
  }
  // The stated sigma is the error's rms: the mean of z^2 within 3.5 standard errors of 1
  // (sqrt(2 / n): a Gaussian's; a sharp step's error is uniform in its sample interval, whose
  // z^2 varies less, and only 57.7 % of it lies inside 1 sigma, so the 68 % count is not the
  // test); the mean of z (a bias) within 3.5 standard errors of 0; at least 95.45 % inside
  // 2 sigma less 3.5 binomial standard errors.
  void expect_honest(const char* what) const {
    const double p2 = 0.9545;
    std::printf("%s: %d traces, inside 1 sigma %d, 2 sigma %d, mean error %.3f sigma, rms %.3f sigma\n",
                what, n, in1, in2, sum_z / n, std::sqrt(sum_z2 / n));
    EXPECT_NEAR(sum_z2 / n, 1.0, 3.5 * std::sqrt(2.0 / n)) << what;
    EXPECT_NEAR(sum_z / n, 0.0, 3.5 / std::sqrt(double(n))) << what;
    EXPECT_GE(in2, p2 * n - 3.5 * std::sqrt(n * p2 * (1 - p2))) << what;
  }
};

// The soft contact of the reported case: a 5 cm steel ball (0.514 kg) at 0.3 m/s into sand at
// 1 g, 10 kHz, 1.5 % noise. The deceleration rises from near zero, where a threshold or a
// half-height is late (it was 0.17 ms late against a stated 0.029 ms).
TEST(HonestOnset, SoftContactOfASteelBallInSand) {
  OnsetTally tally;
  for (unsigned seed = 0; seed < 120; ++seed) {
    const double D = 0.05, rho = 0.514 / (kPi * D * D * D / 6.0);
    auto sp = sand_impact(D, rho, 0.3 / std::sqrt(9.81 * D), 9.81);
    sp.noise_rel = 0.015;
    sp.seed = 7000 + seed;
    const auto s = model::synthesize_trace(sp);
    MeasureOptions o;
    o.gravity_mps2 = 9.81;
    o.diameter_m = D;
    const Measurement m = measure(kinematic_trace(s), o);
    tally.add(m.t_impact_s - s.t_impact_s, m.t_impact_sigma_s);
  }
  tally.expect_honest("steel ball at 0.3 m/s");
}

// Contact stiffness from soft to sharp (Fr 0.3-6, projectile density 1000-8000 kg/m^3), noise
// 0.5-3 %, sample rates 2-20 kHz: two seeds per combination, 216 traces (at 2 kHz with the
// cut-off lowered to fs / 5). One pass tallies both ends of the collision: the onset and the
// arrest. The arrest's step (the friction's f(z_stop) less the weight) sits far below the peak
// at high Fr, where 3 % noise of the peak is near the step itself: a filtered half-height was off
// by up to 1.6 samples there against a stated dt/sqrt(12) (rms 0.46 dt over 1 g draws).
struct TimingTallies {
  OnsetTally onset, arrest;
  // Errors beyond the stated uniform interval and 3 sigma of the Gaussian rest (onset, arrest).
  int onset_outside = 0, arrest_outside = 0;
};

// Beyond the uniform half-width h and 3 sigma of the Gaussian rest (sigma^2 - h^2 / 3)?
bool outside_uniform(double err, double sigma, double h) {
  return std::abs(err) > h + 3.0 * std::sqrt(std::max(0.0, sigma * sigma - h * h / 3.0));
}

const TimingTallies& timing_over_stiffness() {
  static const TimingTallies tallies = [] {
    TimingTallies out;
    unsigned seed = 100;
    for (double fr : {0.3, 1.0, 3.0, 6.0})
      for (double rho : {1000.0, 3000.0, 8000.0})
        for (double noise : {0.005, 0.015, 0.03})
          for (double fs : {2e3, 6e3, 2e4})
            for (int rep = 0; rep < 2; ++rep) {
              auto sp = sand_impact(0.1, rho, fr, 9.81);
              sp.noise_rel = noise;
              sp.sample_rate_hz = fs;
              sp.seed = ++seed;
              const auto s = model::synthesize_trace(sp);
              MeasureOptions o;
              o.gravity_mps2 = 9.81;
              o.diameter_m = 0.1;
              // 2 kHz is below the default cut-off's 4 samples per period (500 Hz here): lower
              // the cut-off to fs / 5, as the error message says.
              const double tau = std::sqrt(0.1 / 9.81);
              if (fs < 4.0 * o.cutoff_tstar / tau) o.cutoff_tstar = fs / 5.0 * tau;
              // The shortest collisions at 2 kHz have fewer than 50 samples: refused, naming
              // the rate needed (tested elsewhere); they are not counted.
              try {
                const Measurement m = measure(kinematic_trace(s), o);
                const double e_on = m.t_impact_s - s.t_impact_s;
                const double e_ar = *m.t_arrest_s - (s.t_impact_s + s.t_stop_s);
                out.onset.add(e_on, m.t_impact_sigma_s);
                out.arrest.add(e_ar, *m.t_arrest_sigma_s);
                EXPECT_EQ(m.uniform_timing.size(), 2u);
                if (m.uniform_timing.size() == 2) {
                  EXPECT_EQ(m.uniform_timing[0].what, "onset");
                  EXPECT_EQ(m.uniform_timing[1].what, "arrest");
                  out.onset_outside += outside_uniform(e_on, m.t_impact_sigma_s, m.uniform_timing[0].half_width_s);
                  out.arrest_outside += outside_uniform(e_ar, *m.t_arrest_sigma_s, m.uniform_timing[1].half_width_s);
                }
              } catch (const TraceError& e) {
                EXPECT_NE(std::string(e.what()).find("too low for this collision"), std::string::npos) << e.what();
              }
            }
    return out;
  }();
  return tallies;
}

TEST(HonestOnset, OverStiffnessNoiseAndSampleRate) {
  const OnsetTally& tally = timing_over_stiffness().onset;
  EXPECT_GT(tally.n, 190);   // of 216
  tally.expect_honest("onset, Fr 0.3-6, 1000-8000 kg/m^3, 0.5-3 %, 2-20 kHz");
}

// The timing errors' stated shape: uniform within a sample interval plus a Gaussian rest, which
// the inversion's likelihood takes exactly. A sharp step's error then never leaves its interval
// (widened by 3 sigma of the rest: 0.27 % of draws at most), where a Gaussian of the same sigma
// would put 8.3 % of them beyond it. Held to that 0.27 % plus 3.5 binomial standard errors.
TEST(HonestOnset, TimingErrorsStayInsideTheirUniformInterval) {
  const TimingTallies& t = timing_over_stiffness();
  const double p = 0.0027;
  std::printf("beyond the uniform interval and 3 sigma of the rest: onset %d, arrest %d of %d\n",
              t.onset_outside, t.arrest_outside, t.onset.n);
  EXPECT_LE(t.onset_outside, p * t.onset.n + 3.5 * std::sqrt(t.onset.n * p * (1 - p)));
  EXPECT_LE(t.arrest_outside, p * t.arrest.n + 3.5 * std::sqrt(t.arrest.n * p * (1 - p)));
}

// An onset given as exact (--impact-time) has no timing error, uniform or not: only the arrest's
// is stated, and its half-width is half a sample where the step is sharp.
TEST(HonestOnset, AGivenImpactTimeLeavesOnlyTheArrestsUniformError) {
  auto sp = sand_impact(0.1, 2000.0, 2.0, 9.81);
  sp.seed = 4242;
  const auto s = model::synthesize_trace(sp);
  MeasureOptions o;
  o.gravity_mps2 = 9.81;
  o.diameter_m = 0.1;
  const Measurement fitted = measure(kinematic_trace(s), o);
  ASSERT_EQ(fitted.uniform_timing.size(), 2u);
  o.impact_time_s = s.t_impact_s;
  const Measurement m = measure(kinematic_trace(s), o);
  ASSERT_EQ(m.uniform_timing.size(), 1u);
  EXPECT_EQ(m.uniform_timing[0].what, "arrest");
  // At most half the sample interval (dt^2 / 12 of uniform variance at most); 1e-12: rounding.
  EXPECT_LE(m.uniform_timing[0].half_width_s, 0.5 / sp.sample_rate_hz + 1e-12);
  EXPECT_GT(m.uniform_timing[0].half_width_s, 0.0);
}

TEST(HonestArrest, OverStiffnessNoiseAndSampleRate) {
  const OnsetTally& tally = timing_over_stiffness().arrest;
  EXPECT_GT(tally.n, 190);   // of 216
  tally.expect_honest("arrest, Fr 0.3-6, 1000-8000 kg/m^3, 0.5-3 %, 2-20 kHz");
}

// The stated covariance of (z_stop, t_stop, v_c) against the errors' empirical one, over 200
// traces (Fr 0.5-6, 15-51 deg, speed from the trace, given to 1 % or from the free fall of a drop
// released at the first sample): each standardized product's
// mean must match the stated correlation within 4 of its standard errors (about 0.07 for a
// variance, 0.03-0.06 for a correlation), and before the joint model the depth-speed correlation
// (0.9) was dropped altogether. The free fall's depth-speed correlation was stated 0.88 against
// 0.67 measured before the speed's onset term was corrected (g d0, not -J d0).
enum class Speed { from_trace, given, free_fall };

// The paper's 1 kg, 10 cm sphere at 1 g into a 1400 kg/m^3 bed at angle phi, an exact Eq. 12
// trace (the default noise and bias), released at its first sample or not; and its options.
model::SyntheticTraceSpec paper_sphere(double froude, double phi_deg, unsigned seed, bool from_rest) {
  model::SyntheticTraceSpec sp;
  sp.grain_rel = 0.0;
  sp.froude = froude;
  sp.seed = seed;
  sp.from_rest = from_rest;
  const model::Projectile pr{1.0, 0.1, {}, {}};
  const model::Material mat{phi_deg * kPi / 180.0, 1400.0};
  sp.drag = model::scaled(model::physical_drag(pr, mat, 9.81));
  return sp;
}

MeasureOptions at_1g(bool released_at_start) {
  MeasureOptions o;
  o.gravity_mps2 = 9.81;
  o.diameter_m = 0.1;
  o.released_at_start = released_at_start;
  return o;
}

void expect_covariance(Speed speed) {
  const bool give_velocity = speed == Speed::given;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  double emp[3][3] = {}, stated[3][3] = {};
  int n = 0;
  for (int k = 0; k < 200; ++k) {
    const auto s = model::synthesize_trace(paper_sphere(0.5 + 5.5 * (k % 11) / 10.0, 15.0 + (k % 7) * 6.0,
                                                        3000 + k, speed == Speed::free_fall));
    MeasureOptions o = at_1g(speed == Speed::free_fall);
    if (give_velocity) {
      o.velocity_mps = s.v_c_mps * (1.0 + 0.01 * normal(rng));
      o.velocity_sigma_mps = 0.01 * *o.velocity_mps;
    }
    const Measurement m = measure(kinematic_trace(s), o);
    const double e[3] = {*m.z_stop_m - s.z_stop_m, *m.t_stop_s - s.t_stop_vstar_s, m.v_c_mps - s.v_c_mps};
    double sd[3];
    for (int a = 0; a < 3; ++a) sd[a] = std::sqrt(m.covariance[a][a]);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        emp[a][b] += e[a] * e[b] / (sd[a] * sd[b]);
        stated[a][b] += m.covariance[a][b] / (sd[a] * sd[b]);
      }
    ++n;
  }
  const char* name[3] = {"z_stop", "t_stop", "v_c"};
  for (int a = 0; a < 3; ++a)
    for (int b = a; b < 3; ++b) {
      const double e = emp[a][b] / n, st = stated[a][b] / n;
      // Standard error of the mean of a product of two unit normals of correlation rho:
      // sqrt((1 + rho^2) / n).
      const double se = std::sqrt((1.0 + st * st) / n);
      std::printf("%s %s-%s: empirical %.3f, stated %.3f (se %.3f)\n",
                  speed == Speed::given ? "--velocity" : speed == Speed::free_fall ? "--released-at-start" : "trace alone",
                  name[a], name[b], e, st, se);
      EXPECT_NEAR(e, st, 4.0 * se) << name[a] << "-" << name[b];
    }
  EXPECT_GT(stated[kDepth][kSpeed] / n, 0.5);   // the correlation is there and large
}

TEST(HonestCovariance, StatedCovarianceMatchesTheErrorsSpeedFromTheTrace) { expect_covariance(Speed::from_trace); }
TEST(HonestCovariance, StatedCovarianceMatchesTheErrorsSpeedGiven) { expect_covariance(Speed::given); }
TEST(HonestCovariance, StatedCovarianceMatchesTheErrorsSpeedFromTheFreeFall) { expect_covariance(Speed::free_fall); }

// The onset's share of the free-fall speed's error: a misplaced onset moves v_c by its stated
// coefficient (uniform_timing) times the onset's error. Regressing the speed's error on that
// product over stiff contacts (Fr 3-6, 40-55 deg, where the deceleration falls fastest from its
// first value) must give a slope of 1 within 4 standard errors (about 0.035 here). With the
// fit's step at contact as the coefficient it was 1.28 on these traces (1.12 over 1,500 draws of
// the calibration's mix); with the first contact sample's deceleration 1.09.
TEST(HonestOnset, ItsShareOfTheFreeFallSpeedIsAsStated) {
  double sxx = 0.0, sxe = 0.0, see = 0.0;
  int n = 0;
  for (int k = 0; k < 300; ++k) {
    const auto s = model::synthesize_trace(paper_sphere(3.0 + 3.0 * (k % 13) / 12.0, 40.0 + (k % 7) * 2.5,
                                                        9000 + k, /*from_rest=*/true));
    const Measurement m = measure(kinematic_trace(s), at_1g(/*released_at_start=*/true));
    ASSERT_EQ(m.uniform_timing.size(), 2u);
    const double sv = std::sqrt(m.covariance[kSpeed][kSpeed]);
    const double x = m.uniform_timing[0].coefficients[kSpeed] * (m.t_impact_s - s.t_impact_s) / sv;
    const double e = (m.v_c_mps - s.v_c_mps) / sv;
    sxx += x * x;
    sxe += x * e;
    see += e * e;
    ++n;
  }
  const double slope = sxe / sxx;
  const double resid = std::sqrt(std::max(0.0, (see - slope * sxe) / (n - 1)));
  const double se = resid / std::sqrt(sxx);
  std::printf("free-fall speed's error on its stated onset part: slope %.3f (se %.3f) over %d traces\n", slope, se, n);
  EXPECT_NEAR(slope, 1.0, 4.0 * se);
}

}  // namespace
}  // namespace regolith::telemetry
