// Simulation-based calibration of the grid posterior (inversion/coverage.h). This CI version uses
// 300 draws per setting; the full-count version (2,000 draws per setting, Fr 0.5, 3, 10) runs with
// REGOLITH_SBC_FULL=1 set or as `regolith sbc`, tabulated in docs/inversion.md.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <random>

#include "regolith/inversion/coverage.h"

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

void run(const CoverageSetting& s, unsigned seed, int draws = kDraws) {
  const CoverageResult r = coverage_check(s, draws, seed, 2);
  const double c68 = r.coverage68(), c95 = r.coverage95();
  const bool full = draws >= kFullDraws;
  // The consistency check is a p = 0.001 test: consistent data trip it about once in 1,000.
  // At most 4 in 300 (or 8 in 2,000): a binomial tail probability below 3e-4 (1.1e-3).
  EXPECT_LE(r.inconsistent, full ? 8 : 4) << "false observations_inconsistent flags";
  EXPECT_NEAR(c68, 0.6827, full ? 0.03 : band(0.6827, draws)) << "68 % coverage";
  EXPECT_NEAR(c95, 0.95, full ? 0.02 : band(0.95, draws)) << "95 % coverage";
  std::printf("  %s: 68 %% covers %.3f, 95 %% covers %.3f (%d draws, %d flagged inconsistent)\n",
              describe(s).c_str(), c68, c95, draws, r.inconsistent);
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

TEST(Calibration, EveryDrawIsReportedOnceWhateverTheThreads) {
  std::atomic<int> done{0};
  CoverageSetting s;
  const CoverageResult r = coverage_check(s, 12, 5, 2, [&] { ++done; });
  EXPECT_EQ(done.load(), 12);
  EXPECT_EQ(r.draws, 12);
}

TEST(Calibration, FullCount) {
  if (!std::getenv("REGOLITH_SBC_FULL")) GTEST_SKIP() << "set REGOLITH_SBC_FULL=1 for 2,000 draws a setting";
  unsigned seed = 100;
  for (const CoverageSetting& s : standard_coverage_settings()) run(s, ++seed, kFullDraws);
}

}  // namespace
}  // namespace regolith::inversion
