// The forecast against what it approximates: its expected widths against a brute-force loop of
// full inversions (inversion::solve, as `regolith invert` runs it) over draws of another seed,
// its coverage against 95 %, the depth sigma for a target width against the forward search it
// answers, and its reproducibility.
#include "regolith/inversion/forecast.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "inversion/forward_truth.h"
#include "regolith/inversion/solve.h"

namespace regolith::inversion {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The MMX rover on Phobos (mission_cases/mmx-rover.toml): 25 kg, D' 0.44 m, 0.5 m/s at
// 0.006 m/s^2, friction angle 30-50 deg.
ForecastSetting rover() {
  ForecastSetting s;
  s.projectile.mass_kg = 25.0;
  s.projectile.diameter_m = 0.44;
  s.projectile.area_m2 = kPi * 0.44 * 0.44 / 4.0;
  s.projectile.density_kgpm3 = 25.0 / 0.059292;
  s.gravity_mps2 = 0.006;
  s.speed_mps = {0.5, 0.0};
  s.friction_angle_range = {30.0, 50.0};
  s.bulk_density_range = {1300.0, 2400.0};
  s.bulk_density_kgpm3 = {1850.0, 0.0};
  s.depth_sigma = {0.005, false};
  return s;
}

struct Brute {
  std::vector<double> width68, width95;   // per free parameter
  int used = 0, in95 = 0;
};

// Full inversions of `draws` draws made here, independently of the forecast's own draws.
Brute brute_force(const ForecastSetting& s, int draws, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const bool both = s.solve_for == FreeSet::both;
  Brute b;
  b.width68.assign(both ? 2 : 1, 0.0);
  b.width95.assign(both ? 2 : 1, 0.0);
  for (int i = 0; i < draws; ++i) {
    const double phi = std::uniform_real_distribution<double>(s.friction_angle_range.lo,
                                                              s.friction_angle_range.hi)(rng);
    double rho = s.bulk_density_kgpm3.value;
    if (both)
      rho = std::uniform_real_distribution<double>(s.bulk_density_range.lo, s.bulk_density_range.hi)(rng);
    else if (s.bulk_density_kgpm3.sigma > 0.0)
      rho += s.bulk_density_kgpm3.sigma * normal(rng);
    double v = s.speed_mps.value;
    if (s.speed_mps.sigma > 0.0) v += s.speed_mps.sigma * normal(rng);
    Problem p;
    p.known.projectile = s.projectile;
    p.known.gravity_mps2 = s.gravity_mps2;
    p.known.property = rho;
    const double unit_speed = std::sqrt(s.gravity_mps2 * s.projectile.diameter_m);
    const test::Forward f = test::forward_truth(p, phi, v / unit_speed);
    if (!std::isfinite(f.depth_m)) continue;
    SiteProblem site;
    site.solve_for = s.solve_for;
    site.friction_angle_prior = s.friction_angle_range;
    site.bulk_density_prior = s.bulk_density_range;
    site.bulk_density_kgpm3 = s.bulk_density_kgpm3;
    site.gravity_mps2 = {s.gravity_mps2, 0.0};
    Impact im;
    im.label = "draw";
    im.mass_kg = {s.projectile.mass_kg, 0.0};
    im.diameter_m = {s.projectile.diameter_m, 0.0};
    im.area_m2 = s.projectile.area_m2;
    im.projectile_density_kgpm3 = s.projectile.density_kgpm3;
    im.velocity_mps = s.speed_mps;
    im.obs.depth_sigma_m = s.depth_sigma.of(f.depth_m);
    im.obs.depth_m = f.depth_m + im.obs.depth_sigma_m * normal(rng);
    if (s.duration_sigma) {
      im.obs.duration_sigma_s = s.duration_sigma->of(f.duration_s);
      im.obs.duration_s = f.duration_s + *im.obs.duration_sigma_s * normal(rng);
    }
    site.impacts.push_back(im);
    SolveOptions opt;
    opt.grid.grid.curve_points = 0;
    opt.grid.threads = 2;
    const SitePosterior post = solve(site, opt);
    ++b.used;
    for (std::size_t k = 0; k < post.parameters.size(); ++k) {
      const auto& q = post.parameters[k];
      b.width68[k] += q.ci68_hi - q.ci68_lo;
      b.width95[k] += q.ci95_hi - q.ci95_lo;
      if (k == 0) b.in95 += q.ci95_lo <= phi && phi <= q.ci95_hi;
    }
  }
  for (auto& w : b.width68) w /= b.used;
  for (auto& w : b.width95) w /= b.used;
  return b;
}

// Within 10 % of the full inversions. The brute-force loop's own mean over its draws moves by
// ~2-5 % (the widths spread by a factor 2 between draws, q10 to q90), so 10 % is 2-4 of its
// standard errors; measured: 0.7 % (one parameter, 300 draws), 3 % (both, 120 draws).
void expect_widths_near(const ForecastResult& r, const Brute& b) {
  for (std::size_t k = 0; k < b.width68.size(); ++k) {
    EXPECT_NEAR(r.parameters[k].width68_mean / b.width68[k], 1.0, 0.10) << r.parameters[k].name;
    EXPECT_NEAR(r.parameters[k].width95_mean / b.width95[k], 1.0, 0.10) << r.parameters[k].name;
  }
}

// 3.5 binomial standard errors of 95 % at the draws used: a calibrated forecast fails it
// once in ~2000 runs.
void expect_coverage(const ForecastResult& r) {
  const double band = 3.5 * std::sqrt(0.95 * 0.05 / r.used);
  for (const auto& p : r.parameters) EXPECT_NEAR(p.coverage95, 0.95, band) << p.name;
}

TEST(Forecast, DepthAloneMatchesFullInversionsAndCovers) {
  const ForecastSetting s = rover();
  ForecastOptions o;
  o.draws = 2000;
  o.seed = 11;
  o.threads = 2;
  const ForecastResult r = forecast(s, o);
  EXPECT_EQ(r.used, 2000);
  EXPECT_EQ(r.no_arrest, 0);
  expect_widths_near(r, brute_force(s, 300, 12));
  expect_coverage(r);
  EXPECT_GT(r.info_bits, 0.0);
  // At most the prior's entropy: no reading pins the angle beyond its sigma, and the bits of a
  // 20 deg range read to a 2 deg band are about log2(20 / (2 * sqrt(2 pi e) / 2)) ~ 2.
  EXPECT_LT(r.info_bits, 4.0);
}

TEST(Forecast, WithADurationAndADensitySpreadMatchesFullInversions) {
  ForecastSetting s = rover();
  s.duration_sigma = NoiseSigma{0.05, true};
  s.bulk_density_kgpm3.sigma = 150.0;
  ForecastOptions o;
  o.draws = 600;
  o.seed = 21;
  o.threads = 2;
  const ForecastResult r = forecast(s, o);
  expect_widths_near(r, brute_force(s, 150, 22));
  expect_coverage(r);
}

TEST(Forecast, BothParametersMatchTheSiteGrid) {
  ForecastSetting s = rover();
  s.solve_for = FreeSet::both;
  s.duration_sigma = NoiseSigma{0.05, true};
  ForecastOptions o;
  o.draws = 1000;
  o.seed = 31;
  o.threads = 2;
  const ForecastResult r = forecast(s, o);
  ASSERT_EQ(r.parameters.size(), 2u);
  EXPECT_EQ(r.degenerate, 0);   // a duration beside the depth: two observables
  expect_widths_near(r, brute_force(s, 120, 32));
  expect_coverage(r);
  // The depth alone cannot separate the two: every draw is flagged degenerate.
  s.duration_sigma.reset();
  o.draws = 100;
  EXPECT_EQ(forecast(s, o).degenerate, 100);
}

TEST(Forecast, SameResultOnAnyNumberOfThreads) {
  ForecastSetting s = rover();
  s.speed_mps.sigma = 0.02;
  ForecastOptions o;
  o.draws = 300;
  o.seed = 5;
  o.threads = 1;
  const ForecastResult a = forecast(s, o);
  o.threads = 3;
  const ForecastResult b = forecast(s, o);
  EXPECT_EQ(a.parameters[0].width68_mean, b.parameters[0].width68_mean);
  EXPECT_EQ(a.parameters[0].coverage95, b.parameters[0].coverage95);
  EXPECT_EQ(a.info_bits, b.info_bits);
}

TEST(Forecast, NoArrestIsCountedNotMeasured) {
  // The MMX sampler (mission_cases/mmx-sampler.toml): a 2 cm steel cylinder that the saturated
  // friction cannot hold at any angle of the range.
  ForecastSetting s = rover();
  s.projectile.mass_kg = 0.25;
  s.projectile.diameter_m = 0.02;
  s.projectile.area_m2 = kPi * 0.02 * 0.02 / 4.0;
  s.projectile.density_kgpm3 = 7958.0;
  s.speed_mps = {0.001, 0.0};
  s.depth_sigma = {0.01, false};
  ForecastOptions o;
  o.draws = 200;
  const ForecastResult r = forecast(s, o);
  EXPECT_EQ(r.no_arrest, 200);
  EXPECT_EQ(r.used, 0);
  EXPECT_EQ(r.flagged, 200);
  EXPECT_DOUBLE_EQ(r.flagged_fraction(), 1.0);
}

TEST(Forecast, TargetWidthIsWhereTheForwardSearchReachesIt) {
  const ForecastSetting s = rover();
  ForecastOptions o;
  o.draws = 400;
  o.seed = 3;
  const double target = 3.0;   // deg: between the widths of a 0.5 mm and a 5 cm depth sigma
  const SigmaSearch q = depth_sigma_for_width(s, target, 5e-4, 0.05, o);
  ASSERT_EQ(q.outcome, SigmaSearch::Outcome::found);
  ForecastSetting at = s;
  at.depth_sigma.value = q.depth_sigma;
  // The same draws at the sigma found give the target (to the search's 1e-3 in log sigma, on a
  // width that grows about as the sigma: 0.2 %) ...
  EXPECT_NEAR(forecast(at, o).parameters[0].width68_mean, target, 0.01 * target);
  // ... and a tenth less or more sigma falls short of it or passes it.
  at.depth_sigma.value = 0.9 * q.depth_sigma;
  EXPECT_LT(forecast(at, o).parameters[0].width68_mean, target);
  at.depth_sigma.value = 1.1 * q.depth_sigma;
  EXPECT_GT(forecast(at, o).parameters[0].width68_mean, target);
  // A density known only to +/- 300 kg/m^3 sets a floor no depth sigma passes.
  ForecastSetting floor = s;
  floor.bulk_density_kgpm3.sigma = 300.0;
  EXPECT_EQ(depth_sigma_for_width(floor, 1.0, 1e-5, 0.05, o).outcome,
            SigmaSearch::Outcome::floor_above_target);
  // A width wider than the prior's own 68 % needs no measurement.
  EXPECT_EQ(depth_sigma_for_width(s, 15.0, 1e-3, 0.05, o).outcome,
            SigmaSearch::Outcome::prior_suffices);
}

TEST(Forecast, ResolvableMapIsTheNoiseFreeInversion) {
  const ForecastSetting s = rover();
  const auto pts = resolvable_map(s, {1.0, 9.73}, {35.0, 45.0}, 2);
  ASSERT_EQ(pts.size(), 4u);
  for (const auto& p : pts) {
    Problem pr;
    pr.target = Target::friction_angle;
    pr.known.projectile = s.projectile;
    pr.known.gravity_mps2 = s.gravity_mps2;
    pr.known.froude = p.froude;
    pr.known.property = s.bulk_density_kgpm3.value;
    pr.prior = s.friction_angle_range;
    const test::Forward f = test::forward_truth(pr, p.value, p.froude);
    pr.obs.depth_m = f.depth_m;
    pr.obs.depth_sigma_m = s.depth_sigma.value;
    const Posterior post = grid_posterior(pr);
    // 1e-3 relative: the forecast's panels stop at 1e-5 of the mass, the full grid's at 1e-7.
    EXPECT_NEAR(p.width68 / (post.ci68_hi - post.ci68_lo), 1.0, 1e-3);
  }
  // The bulk density's map: the angle known, the density free.
  ForecastSetting d = s;
  d.solve_for = FreeSet::bulk_density;
  d.friction_angle_deg = {40.0, 0.0};
  const auto rho = resolvable_map(d, {9.73}, {1500.0, 2000.0}, 1);
  EXPECT_TRUE(std::isfinite(rho[0].width68) && rho[0].width68 > 0.0);
  EXPECT_GT(rho[1].width68, 0.0);
  // The sampler's light end does not arrest: an unbounded width, not an error.
  ForecastSetting light = s;
  light.projectile = {0.25, 0.02, kPi * 0.02 * 0.02 / 4.0, 7958.0};
  EXPECT_TRUE(std::isinf(resolvable_map(light, {0.09}, {30.0}, 1)[0].width68));
}

TEST(Forecast, InvalidSettingsAreRejectedNamingTheField) {
  ForecastSetting s = rover();
  s.depth_sigma.value = 0.0;
  EXPECT_NE(s.check().find("depth-sigma = 0"), std::string::npos) << s.check();
  s = rover();
  s.friction_angle_range = {40.0, 40.0};
  EXPECT_NE(s.check().find("friction-angle range 40:40"), std::string::npos) << s.check();
  ForecastOptions o;
  EXPECT_THROW(forecast(s, o), std::invalid_argument);
}

}  // namespace
}  // namespace regolith::inversion
