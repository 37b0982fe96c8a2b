#include "regolith/inversion/site_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "regolith/model/eq12_closed_form.h"
#include "regolith/model/eq12_duration.h"

namespace regolith::inversion {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool has_flag(const SitePosterior& p, const std::string& f) {
  return p.caveats.has(util::flag_named(f).value());
}

// Observables of the paper's 10 cm sphere of mass `mass` at `speed` on (phi, rho), built from the
// model layer directly so that the test does not check the inversion against itself.
struct Truth {
  double depth_m, duration_s;
};
Truth truth(double mass, double speed, double g, double phi_deg, double rho) {
  model::Projectile proj{mass, 0.1, {}, {}};
  model::Material mat{phi_deg * kPi / 180.0, rho};
  const auto d = model::physical_drag(proj, mat, g);
  const auto s = model::scaled(d);
  const double fr = model::froude_number(speed, g, 0.1);
  return {model::depth_scaled(s, fr) * 0.1,
          model::duration_vstar_scaled(s, fr) * std::sqrt(0.1 / g)};
}

Impact impact(double mass, double speed, double depth, double depth_sigma) {
  Impact im;
  im.label = "impact";
  im.mass_kg = {mass, 0.0};
  im.diameter_m = {0.1, 0.0};
  im.velocity_mps = {speed, 0.0};
  im.obs.depth_m = depth;
  im.obs.depth_sigma_m = depth_sigma;
  return im;
}

constexpr double kG = 0.0057;   // Phobos, paper Table 2

TEST(SiteGrid, OneImpactAgreesWithTheSingleImpactGrid) {
  // Two implementations of the same marginal posterior (velocity nuisance by Gauss-Hermite):
  // grid_posterior's and the site grid's, through different code.
  const Truth t = truth(1.0, 0.1, kG, 22.0, 1400.0);
  SiteProblem s;
  s.bulk_density_kgpm3 = {1400.0, 0.0};
  s.gravity_mps2 = {kG, 0.0};
  s.impacts.push_back(impact(1.0, 0.1, t.depth_m, 0.005));
  s.impacts[0].velocity_mps.sigma = 0.005;
  const SitePosterior site = site_grid_posterior(JointModel(s));

  Problem p;
  p.known.projectile = {1.0, 0.1, {}, {}};
  p.known.gravity_mps2 = kG;
  p.known.froude = model::froude_number(0.1, kG, 0.1);
  p.known.froude_sigma = model::froude_number(0.005, kG, 0.1);
  p.known.property = 1400.0;
  p.obs = s.impacts[0].obs;
  p.prior = {10.0, 60.0};
  const Posterior ref = grid_posterior(p);
  ASSERT_EQ(site.parameters.size(), 1u);
  // Both quadratures are converged to well below the 1e-3 deg the result is held to.
  EXPECT_NEAR(site.parameters[0].median, ref.median, 1e-3);
  EXPECT_NEAR(site.parameters[0].ci95_lo, ref.ci95_lo, 1e-3);
  EXPECT_NEAR(site.parameters[0].ci95_hi, ref.ci95_hi, 1e-3);
}

TEST(SiteGrid, TwoImpactsNarrowTheIntervalAndAnInconsistentPairIsFlagged) {
  const Truth slow = truth(1.0, 0.05, kG, 30.0, 1400.0), fast = truth(1.0, 0.3, kG, 30.0, 1400.0);
  SiteProblem s;
  s.bulk_density_kgpm3 = {1400.0, 0.0};
  s.gravity_mps2 = {kG, 0.0};
  s.impacts.push_back(impact(1.0, 0.05, slow.depth_m, 0.004));
  const SitePosterior one = site_grid_posterior(JointModel(s));
  s.impacts.push_back(impact(1.0, 0.3, fast.depth_m, 0.004));
  const SitePosterior two = site_grid_posterior(JointModel(s));
  const double w1 = one.parameters[0].ci68_hi - one.parameters[0].ci68_lo;
  const double w2 = two.parameters[0].ci68_hi - two.parameters[0].ci68_lo;
  EXPECT_LT(w2, w1);
  EXPECT_FALSE(has_flag(two, "observations_inconsistent"));
  ASSERT_TRUE(two.min_chi2.has_value());
  EXPECT_LT(*two.min_chi2, 1e-6);   // noise-free observations: fitted exactly

  // The second impact's depth made on a 50 deg bed: no single angle fits both at 1 mm.
  SiteProblem bad = s;
  bad.impacts[0].obs.depth_sigma_m = bad.impacts[1].obs.depth_sigma_m = 0.001;
  bad.impacts[1].obs.depth_m = truth(1.0, 0.3, kG, 50.0, 1400.0).depth_m;
  const SitePosterior inc = site_grid_posterior(JointModel(bad));
  EXPECT_TRUE(has_flag(inc, "observations_inconsistent"));
  EXPECT_EQ(inc.chi2_dof, 1);
}

TEST(SiteGrid, BothFromOneDepthIsDegenerate) {
  SiteProblem s;
  s.solve_for = FreeSet::both;
  s.gravity_mps2 = {kG, 0.0};
  s.impacts.push_back(impact(1.0, 0.1, truth(1.0, 0.1, kG, 25.0, 1500.0).depth_m, 0.002));
  const SitePosterior post = site_grid_posterior(JointModel(s));
  EXPECT_TRUE(has_flag(post, "degenerate"));
  ASSERT_EQ(post.parameters.size(), 2u);
  EXPECT_FALSE(post.min_chi2.has_value());   // no degree of freedom left for a check
}

TEST(SiteGrid, TwoParametersReportProgressUpToTheirTotal) {
  SiteProblem s;
  s.solve_for = FreeSet::both;
  s.gravity_mps2 = {kG, 0.0};
  s.impacts.push_back(impact(1.0, 0.1, truth(1.0, 0.1, kG, 25.0, 1500.0).depth_m, 0.002));
  SiteGridOptions opt;
  opt.panels_2d = 4;   // a small figure grid: the stages, not the numbers, are under test
  std::vector<std::pair<long, long>> calls;
  opt.progress = [&](long done, long total) { calls.emplace_back(done, total); };
  const SitePosterior with = site_grid_posterior(JointModel(s), opt);
  ASSERT_GT(calls.size(), 4u);
  for (std::size_t i = 1; i < calls.size(); ++i) {
    EXPECT_GE(calls[i].first, calls[i - 1].first);   // never backwards
    EXPECT_EQ(calls[i].second, calls[0].second);
  }
  EXPECT_EQ(calls.back().first, calls.back().second);   // ends at its total
  // The callback only observes: the same posterior without it.
  opt.progress = nullptr;
  const SitePosterior without = site_grid_posterior(JointModel(s), opt);
  EXPECT_EQ(with.parameters[0].median, without.parameters[0].median);
}

TEST(SiteGrid, NuisanceRuleNamesItsNuisancesLikeTheirFlags) {
  SiteProblem s;
  s.bulk_density_kgpm3 = {1400.0, 100.0};
  s.gravity_mps2 = {kG, 0.0};
  Impact im = impact(1.0, 0.1, truth(1.0, 0.1, kG, 25.0, 1400.0).depth_m, 0.004);
  im.velocity_mps.sigma = 0.005;
  s.impacts.push_back(im);
  const SitePosterior one = site_grid_posterior(JointModel(s));
  EXPECT_NE(one.nuisance.find("gauss-hermite "), std::string::npos) << one.nuisance;
  EXPECT_NE(one.nuisance.find("points (bulk-density)"), std::string::npos) << one.nuisance;
  EXPECT_NE(one.nuisance.find("points (velocity)"), std::string::npos) << one.nuisance;
  EXPECT_EQ(one.nuisance.find("[0]"), std::string::npos) << one.nuisance;   // one impact
  s.impacts.push_back(im);
  const SitePosterior two = site_grid_posterior(JointModel(s));
  EXPECT_NE(two.nuisance.find("points (velocity[1])"), std::string::npos) << two.nuisance;
}

TEST(SiteGrid, BothFromDepthAndDurationRecoversThePair) {
  // Depth and duration at two Froude numbers: four observables, two unknowns. Sigmas of 0.1 %
  // make a posterior narrow enough that its median must sit on the truth.
  const double phi = 25.0, rho = 1500.0;
  SiteProblem s;
  s.solve_for = FreeSet::both;
  s.gravity_mps2 = {kG, 0.0};
  for (double v : {0.03, 0.3}) {
    const Truth t = truth(1.0, v, kG, phi, rho);
    Impact im = impact(1.0, v, t.depth_m, 1e-3 * t.depth_m);
    im.obs.duration_s = t.duration_s;
    im.obs.duration_sigma_s = 1e-3 * t.duration_s;
    s.impacts.push_back(im);
  }
  const SitePosterior post = site_grid_posterior(JointModel(s));
  EXPECT_FALSE(has_flag(post, "degenerate"));
  ASSERT_EQ(post.parameters.size(), 2u);
  const auto& a = post.parameters[0];
  const auto& b = post.parameters[1];
  EXPECT_EQ(a.name, "friction_angle");
  EXPECT_EQ(b.name, "bulk_density");
  // The truth inside the 68 % interval (noise-free data: the posterior is centred on it, up to
  // the quantile interpolation's fraction of a node spacing) and the MAP on it.
  EXPECT_LT(a.ci68_lo, phi);
  EXPECT_GT(a.ci68_hi, phi);
  EXPECT_LT(b.ci68_lo, rho);
  EXPECT_GT(b.ci68_hi, rho);
  EXPECT_NEAR(a.map, phi, 0.05 * (a.ci68_hi - a.ci68_lo));
  EXPECT_NEAR(b.map, rho, 0.05 * (b.ci68_hi - b.ci68_lo));
  ASSERT_EQ(post.density.size(), post.x_nodes.size() * post.y_nodes.size());
  EXPECT_GT(post.x_nodes.size(), 10u);
}

// Every parameter's summary, the evaluation count and the flags of two runs, bit for bit.
void expect_same_bits(const SitePosterior& one, const SitePosterior& many, int threads) {
  ASSERT_EQ(many.parameters.size(), one.parameters.size());
  for (std::size_t k = 0; k < one.parameters.size(); ++k) {
    const Summary &a = one.parameters[k], &b = many.parameters[k];
    for (auto field : {&Summary::median, &Summary::map, &Summary::ci68_lo, &Summary::ci68_hi,
                       &Summary::ci95_lo, &Summary::ci95_hi})
      EXPECT_EQ(a.*field, b.*field) << threads << " threads, parameter " << k;
  }
  EXPECT_EQ(many.evaluations, one.evaluations) << threads;
  EXPECT_EQ(many.caveats.flag_names(), one.caveats.flag_names()) << threads;
}

TEST(SiteGrid, TwoParametersGiveTheSameResultOnAnyNumberOfThreads) {
  // Each worker fills its own rows and marginal; the maxima are taken in row order afterwards,
  // so the numbers, flags and the evaluation count may not depend on the thread count.
  SiteProblem s;
  s.solve_for = FreeSet::both;
  s.gravity_mps2 = {kG, 0.0};
  const Truth t = truth(1.0, 0.1, kG, 30.0, 1400.0);
  Impact im = impact(1.0, 0.1, t.depth_m, 0.003);
  im.obs.duration_s = t.duration_s;
  im.obs.duration_sigma_s = 0.03 * t.duration_s;
  im.velocity_mps.sigma = 0.002;   // a speed nuisance: the per-impact rule is copied per worker
  s.impacts.push_back(im);
  SiteGridOptions opt;
  opt.panels_2d = 6;   // a smaller figure grid keeps the test short
  const SitePosterior one = site_grid_posterior(JointModel(s), opt);
  for (const int threads : {2, 3}) {
    opt.threads = threads;
    const SitePosterior many = site_grid_posterior(JointModel(s), opt);
    expect_same_bits(one, many, threads);
    EXPECT_EQ(many.density, one.density) << threads;
  }
  opt.threads = 0;
  EXPECT_NE(opt.check().find("threads must lie in [1, 256]"), std::string::npos) << opt.check();
}

TEST(SiteGrid, ALargeSiteSharesItsImpactsOverThreadsWithTheSameResult) {
  // 30 drops at 0.05-0.2 m/s, each speed known to 3 %, on a surface whose bulk density is known
  // to 100 kg/m^3: 9 shared nodes times 30 impacts' own, past the size from which each
  // likelihood call's impact integrals are separate tasks for the threads.
  SiteProblem s;
  s.gravity_mps2 = {kG, 0.0};
  s.bulk_density_kgpm3 = {1400.0, 100.0};
  for (int i = 0; i < 30; ++i) {
    const double v = 0.05 + 0.15 * i / 29.0;
    Impact im = impact(1.0, v, truth(1.0, v, kG, 32.0, 1400.0).depth_m, 0.004);
    im.velocity_mps.sigma = 0.03 * v;
    s.impacts.push_back(im);
  }
  SiteGridOptions opt;
  opt.nuisance_points = 9;      // 9 x 30 x 9 = 2,430 nodes a call
  opt.grid.curve_points = 0;    // no figure's density curve: the summary is under test
  const SitePosterior one = site_grid_posterior(JointModel(s), opt);
  ASSERT_EQ(one.parameters.size(), 1u);
  EXPECT_LT(one.parameters[0].ci95_lo, 32.0);   // noise-free depths: the truth inside
  EXPECT_GT(one.parameters[0].ci95_hi, 32.0);
  for (const int threads : {2, 3}) {
    opt.threads = threads;
    expect_same_bits(one, site_grid_posterior(JointModel(s), opt), threads);
  }
}

TEST(SiteGrid, ExtraNuisancesWidenTheInterval) {
  const Truth t = truth(1.0, 0.1, kG, 22.0, 1400.0);
  SiteProblem s;
  s.bulk_density_kgpm3 = {1400.0, 0.0};
  s.gravity_mps2 = {kG, 0.0};
  s.impacts.push_back(impact(1.0, 0.1, t.depth_m, 0.002));
  const SitePosterior exact = site_grid_posterior(JointModel(s));
  const double w0 = exact.parameters[0].ci68_hi - exact.parameters[0].ci68_lo;
  SiteProblem g = s;
  g.gravity_mps2.sigma = 0.1 * kG;
  SiteProblem c = s;
  c.constants.covariance[0][0] = 2.0 * 2.0;   // alpha 19.6 +/- 2
  SiteProblem mass = s;
  mass.impacts[0].mass_kg.sigma = 0.1;
  for (const SiteProblem* q : {&g, &c, &mass}) {
    const SitePosterior post = site_grid_posterior(JointModel(*q));
    EXPECT_GT(post.parameters[0].ci68_hi - post.parameters[0].ci68_lo, 1.05 * w0) << post.nuisance;
    EXPECT_NE(post.nuisance, "none");
  }
}

TEST(SiteGrid, FlagsADepthNoPriorValueReachesAndANoArrestRegion) {
  SiteProblem s;
  s.bulk_density_kgpm3 = {1400.0, 0.0};
  s.gravity_mps2 = {kG, 0.0};
  s.impacts.push_back(impact(1.0, 0.1, truth(1.0, 0.1, kG, 30.0, 1400.0).depth_m, 0.002));
  s.impacts.push_back(impact(1.0, 0.1, 0.0005, 0.0001));   // far shallower than 60 deg gives
  const SitePosterior post = site_grid_posterior(JointModel(s));
  EXPECT_TRUE(has_flag(post, "observation_outside_model_range"));
  bool named = false;
  for (const auto& m : post.caveats.messages()) named = named || m.find("impact: depth 0.0005 m") != std::string::npos;
  EXPECT_TRUE(named);
  // A 100 kg/m^3 bed under 5 deg does not stop the sphere (f_o < m g).
  SiteProblem light = s;
  light.impacts.pop_back();
  light.bulk_density_kgpm3.value = 100.0;
  light.friction_angle_prior = {2.0, 60.0};
  light.impacts[0].obs.depth_m = truth(1.0, 0.1, kG, 30.0, 100.0).depth_m;
  light.impacts.push_back(light.impacts[0]);
  EXPECT_TRUE(has_flag(site_grid_posterior(JointModel(light)), "no_arrest_region"));
}

TEST(SiteGrid, RefusesARuleBeyondItsNodeBudget) {
  SiteProblem s;
  s.bulk_density_kgpm3 = {1400.0, 100.0};
  s.gravity_mps2 = {kG, 1e-4};
  for (int a = 0; a < 3; ++a) s.constants.covariance[a][a] = 0.01;
  s.impacts.push_back(impact(1.0, 0.1, 0.07, 0.005));
  SiteGridOptions opt;
  opt.nuisance_points = 10;   // 10^5 shared nodes
  EXPECT_THROW(site_grid_posterior(JointModel(s), opt), GridTooLarge);
}

}  // namespace
}  // namespace regolith::inversion
