// Simulation-based calibration of the grid posterior: draw the truth from the prior, simulate a
// noisy observation with the forward model, invert, and count how often the 68 % and 95 %
// intervals cover the truth. This CI version uses 300 draws per setting; the full-count version
// (2,000 draws per setting, Fr 0.5, 3, 10) runs with REGOLITH_SBC_FULL=1 set and is tabulated in
// docs/inversion.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "regolith/inversion/grid_posterior.h"
#include "inversion/forward_truth.h"

namespace regolith::inversion {
namespace {

constexpr int kDraws = 300;
constexpr int kFullDraws = 2000;

// Acceptance band: 3.5 binomial standard errors at n draws, sqrt(p (1 - p) / n): at n = 300,
// 0.0269 for the 68 % interval and 0.0126 for the 95 % one, so |coverage - p| < 0.094 and < 0.044.
// A calibrated method fails one of the 12 CI checks below with probability about 0.6 % (two-sided
// 3.5 sigma each); the seed is fixed, so the outcome is reproducible. At n = 2000 the project's
// bounds (68 +/- 3 %, 95 +/- 2 %) are used instead.
double band(double p, int n) { return 3.5 * std::sqrt(p * (1.0 - p) / n); }

struct Setting {
  Target target;
  double gravity;
  double froude;
  bool with_duration;
  double velocity_rel_sigma;   // 0: speed known exactly
};

using test::Forward;
using test::forward_truth;

void run(const Setting& s, unsigned seed, int draws = kDraws) {
  Problem p;
  p.target = s.target;
  p.known.projectile.mass_kg = 1.0;
  p.known.projectile.diameter_m = 0.1;
  p.known.gravity_mps2 = s.gravity;
  p.known.froude = s.froude;
  p.known.froude_sigma = s.velocity_rel_sigma * s.froude;
  p.known.property = s.target == Target::friction_angle ? 1400.0 : 30.0;
  p.prior = default_prior(s.target);
  // Observation sigmas are fixed per setting (5 % of the mid-prior values), as an instrument's are.
  const Forward mid = forward_truth(p, 0.5 * (p.prior.lo + p.prior.hi), s.froude);
  const double sz = 0.05 * mid.depth_m, st = 0.05 * mid.duration_s;

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> prior(p.prior.lo, p.prior.hi);
  std::normal_distribution<double> normal(0.0, 1.0);
  int in68 = 0, in95 = 0, inconsistent = 0;
  for (int i = 0; i < draws; ++i) {
    const double truth = prior(rng);
    double fr = s.froude;
    if (p.known.froude_sigma > 0.0) fr = std::max(0.0, s.froude + p.known.froude_sigma * normal(rng));
    const Forward f = forward_truth(p, truth, fr);
    Problem q = p;
    q.obs.depth_m = f.depth_m + sz * normal(rng);
    q.obs.depth_sigma_m = sz;
    if (s.with_duration) {
      q.obs.duration_s = f.duration_s + st * normal(rng);
      q.obs.duration_sigma_s = st;
    }
    const Posterior post = grid_posterior(q);
    for (const auto& f : post.flags) inconsistent += f == "observations_inconsistent";
    in68 += post.ci68_lo <= truth && truth <= post.ci68_hi;
    in95 += post.ci95_lo <= truth && truth <= post.ci95_hi;
  }
  const double c68 = double(in68) / draws, c95 = double(in95) / draws;
  const bool full = draws >= kFullDraws;
  // The consistency check is a p = 0.001 test: consistent data trip it about once in 1,000.
  // At most 4 in 300 (or 8 in 2,000): a binomial tail probability below 3e-4 (1.1e-3).
  EXPECT_LE(inconsistent, full ? 8 : 4) << "false observations_inconsistent flags";
  EXPECT_NEAR(c68, 0.6827, full ? 0.03 : band(0.6827, draws)) << "68 % coverage";
  EXPECT_NEAR(c95, 0.95, full ? 0.02 : band(0.95, draws)) << "95 % coverage";
  std::printf("  %s g %g Fr %g%s%s: 68 %% covers %.3f, 95 %% covers %.3f (%d draws, %d flagged "
              "inconsistent)\n",
              target_name(s.target), s.gravity, s.froude, s.with_duration ? " +duration" : "",
              s.velocity_rel_sigma > 0 ? " +velocity nuisance" : "", c68, c95, draws, inconsistent);
}

TEST(Calibration, FrictionAngleFromDepthAtTwoGravities) {
  run({Target::friction_angle, 9.81, 3.0, false, 0.0}, 11);
  run({Target::friction_angle, 0.006, 3.0, false, 0.0}, 12);
}

TEST(Calibration, FrictionAngleFromDepthAndDurationAtTwoGravities) {
  run({Target::friction_angle, 9.81, 3.0, true, 0.0}, 21);
  run({Target::friction_angle, 0.006, 3.0, true, 0.0}, 22);
}

TEST(Calibration, BulkDensityFromDepth) {
  run({Target::bulk_density, 1.62, 3.0, false, 0.0}, 31);
}

TEST(Calibration, FrictionAngleWithUncertainSpeed) {
  // A 5 % speed uncertainty, marginalized by Gauss-Hermite quadrature; the truth's speed is drawn.
  run({Target::friction_angle, 9.81, 3.0, false, 0.05}, 41);
}

TEST(Calibration, FullCount) {
  if (!std::getenv("REGOLITH_SBC_FULL")) GTEST_SKIP() << "set REGOLITH_SBC_FULL=1 for 2,000 draws a setting";
  unsigned seed = 100;
  for (Target t : {Target::friction_angle, Target::bulk_density})
    for (double g : {9.81, 0.006})
      for (double fr : {0.5, 3.0, 10.0})
        for (bool dur : {false, true}) {
          if (t == Target::bulk_density && dur) continue;
          run({t, g, fr, dur, 0.0}, ++seed, kFullDraws);
        }
  run({Target::friction_angle, 9.81, 3.0, false, 0.05}, ++seed, kFullDraws);
  run({Target::friction_angle, 9.81, 3.0, true, 0.05}, ++seed, kFullDraws);
}

}  // namespace
}  // namespace regolith::inversion
