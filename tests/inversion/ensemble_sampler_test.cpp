#include "regolith/inversion/ensemble_sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "inversion/methods_fixtures.h"

namespace regolith::inversion {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A correlated 2-D Gaussian: means (1, -2), sds (0.5, 3), correlation 0.9.
struct Gauss2 {
  double m0 = 1.0, m1 = -2.0, s0 = 0.5, s1 = 3.0, rho = 0.9;
  double operator()(const double* x) const {
    const double a = (x[0] - m0) / s0, b = (x[1] - m1) / s1;
    return -0.5 * (a * a - 2.0 * rho * a * b + b * b) / (1.0 - rho * rho);
  }
};

TEST(EnsembleSampler, FixedSeedReproducesTheRunBitForBit) {
  const Gauss2 g;
  EnsembleOptions o;
  o.steps = 300;
  o.extend = false;
  std::mt19937_64 r1(42), r2(42), r3(43);
  const EnsembleResult a = run_ensemble(g, {0.0, 0.0}, {1.0, 1.0}, o, r1);
  const EnsembleResult b = run_ensemble(g, {0.0, 0.0}, {1.0, 1.0}, o, r2);
  const EnsembleResult c = run_ensemble(g, {0.0, 0.0}, {1.0, 1.0}, o, r3);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  EXPECT_EQ(a.samples, b.samples);   // exact: the same doubles
  EXPECT_EQ(a.log_density, b.log_density);
  EXPECT_EQ(a.coordinates[0].median, b.coordinates[0].median);
  EXPECT_NE(a.samples, c.samples);
}

TEST(EnsembleSampler, ProgressReachesTheStepsRunAndChangesNothing) {
  const Gauss2 g;
  EnsembleOptions o;
  o.steps = 300;
  o.extend = false;
  std::vector<std::pair<long, long>> calls;
  EnsembleOptions with = o;
  with.progress = [&](long done, long total) { calls.emplace_back(done, total); };
  std::mt19937_64 r1(42), r2(42);
  const EnsembleResult a = run_ensemble(g, {0.0, 0.0}, {1.0, 1.0}, with, r1);
  const EnsembleResult b = run_ensemble(g, {0.0, 0.0}, {1.0, 1.0}, o, r2);
  ASSERT_FALSE(calls.empty());
  EXPECT_EQ(calls.back(), std::make_pair(300L, 300L));
  for (std::size_t i = 1; i < calls.size(); ++i) EXPECT_GT(calls[i].first, calls[i - 1].first);
  EXPECT_EQ(a.samples, b.samples);   // the callback observes only: the same chain
}

TEST(EnsembleSampler, RecoversAGaussianWithinItsMonteCarloError) {
  const Gauss2 g;
  EnsembleOptions o;
  o.steps = 4000;
  std::mt19937_64 rng(7);
  // Started far from the mode and in a tiny ball: burn-in has to find and fill the target.
  const EnsembleResult r = run_ensemble(g, {3.0, 5.0}, {0.01, 0.01}, o, rng);
  EXPECT_FALSE(r.chain_too_short) << r.message;
  const double mean[2] = {g.m0, g.m1}, sd[2] = {g.s0, g.s1};
  for (int k = 0; k < 2; ++k) {
    const CoordinateSummary& c = r.coordinates[k];
    ASSERT_GT(c.effective_sample_size, 1000.0);
    // 4 Monte Carlo standard errors: sd / sqrt(ESS) for the mean, var sqrt(2 / ESS) for the
    // variance of a Gaussian.
    EXPECT_NEAR(c.mean, mean[k], 4.0 * sd[k] / std::sqrt(c.effective_sample_size)) << k;
    EXPECT_NEAR(c.sd * c.sd, sd[k] * sd[k],
                4.0 * sd[k] * sd[k] * std::sqrt(2.0 / c.effective_sample_size)) << k;
    // Split R-hat of a converged chain: within 1 % of 1 (the usual 1.01 threshold).
    EXPECT_LT(c.split_rhat, 1.01) << k;
    EXPECT_GE(static_cast<double>(r.kept_steps), 50.0 * c.autocorrelation_time_steps);
  }
  // The 95 % bounds of coordinate 0: mean -/+ 1.96 sd, within 4 standard errors of a quantile,
  // sqrt(p (1 - p) / ESS) / pdf(q).
  const CoordinateSummary& c = r.coordinates[0];
  const double pdf = std::exp(-0.5 * 1.96 * 1.96) / std::sqrt(2.0 * M_PI) / g.s0;
  const double se = std::sqrt(0.025 * 0.975 / c.effective_sample_size) / pdf;
  EXPECT_NEAR(c.ci95_lo, g.m0 - 1.959964 * g.s0, 4.0 * se);
  EXPECT_NEAR(c.ci95_hi, g.m0 + 1.959964 * g.s0, 4.0 * se);
  // The stretch move's acceptance on a 2-D Gaussian is far from 0 and 1 (emcee reports ~0.6).
  EXPECT_GT(r.acceptance_fraction, 0.3);
  EXPECT_LT(r.acceptance_fraction, 0.9);
}

TEST(EnsembleSampler, AutocorrelationTimeOfAnAr1ChainIsItsKnownValue) {
  // x_t = a x_{t-1} + e_t has rho(t) = a^t, tau = (1 + a) / (1 - a) = 19 at a = 0.9.
  const double a = 0.9;
  const int walkers = 32;
  const long steps = 20000;
  std::vector<double> chain(static_cast<std::size_t>(steps) * walkers);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01;
  for (int w = 0; w < walkers; ++w) {
    double x = n01(rng) / std::sqrt(1.0 - a * a);
    for (long s = 0; s < steps; ++s) {
      x = a * x + n01(rng);
      chain[static_cast<std::size_t>(s) * walkers + w] = x;
    }
  }
  long window = 0;
  const double tau = integrated_autocorrelation_time(chain, steps, walkers, 1, 0, 5.0, &window);
  // Statistical error of tau ~ sqrt(2 (2M + 1) / N) = 2.5 % at M ~ 100, N = 6.4e5: 10 % is 4 of it.
  EXPECT_NEAR(tau, 19.0, 1.9);
  EXPECT_GE(static_cast<double>(window), 5.0 * tau - 1.0);
}

TEST(EnsembleSampler, SplitRhatSeesWalkersInDifferentPlaces) {
  const int walkers = 8;
  const long steps = 2000;
  std::vector<double> same(static_cast<std::size_t>(steps) * walkers), apart = same;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01;
  for (long s = 0; s < steps; ++s)
    for (int w = 0; w < walkers; ++w) {
      const double x = n01(rng);
      same[s * walkers + w] = x;
      apart[s * walkers + w] = x + (w % 2 == 0 ? 0.0 : 3.0);   // half the walkers 3 sd away
    }
  // Independent draws: R-hat within 1 % of 1 (its spread at 16 half-chains of 1000 is ~0.2 %).
  EXPECT_NEAR(split_rhat(same, steps, walkers, 1, 0), 1.0, 0.01);
  // Two groups 3 sd apart: the between-chain variance 2.25 dominates, R-hat ~ sqrt(3.25).
  EXPECT_GT(split_rhat(apart, steps, walkers, 1, 0), 1.5);
}

TEST(EnsembleSampler, ShortChainIsFlaggedAndExtensionFixesIt) {
  const Gauss2 g;
  EnsembleOptions o;
  o.steps = 40;   // a few autocorrelation times at most
  o.extend = false;
  std::mt19937_64 rng(11);
  const EnsembleResult r = run_ensemble(g, {1.0, -2.0}, {0.5, 3.0}, o, rng);
  EXPECT_TRUE(r.chain_too_short);
  EXPECT_NE(r.message.find("autocorrelation times"), std::string::npos);
  o.extend = true;
  o.max_steps = 60;   // the cap stops the extension first
  std::mt19937_64 rng2(11);
  const EnsembleResult capped = run_ensemble(g, {1.0, -2.0}, {0.5, 3.0}, o, rng2);
  EXPECT_TRUE(capped.chain_too_short);
  EXPECT_TRUE(capped.hit_step_cap);
  EXPECT_EQ(capped.steps, 60);
  o.max_steps = 40000;
  std::mt19937_64 rng3(11);
  const EnsembleResult grown = run_ensemble(g, {1.0, -2.0}, {0.5, 3.0}, o, rng3);
  EXPECT_FALSE(grown.chain_too_short) << grown.message;
  EXPECT_GE(static_cast<double>(grown.kept_steps), 50.0 * grown.max_autocorrelation_time_steps);
}

TEST(EnsembleSampler, NanLogDensityIsAnErrorAndBadOptionsAreRejected) {
  EnsembleOptions o;
  std::mt19937_64 rng(1);
  const LogDensityFn nan_beyond = [](const double* x) {
    return x[0] > 0.5 ? std::numeric_limits<double>::quiet_NaN() : -0.5 * x[0] * x[0];
  };
  EXPECT_THROW(run_ensemble(nan_beyond, {0.0}, {1.0}, o, rng), std::domain_error);
  const LogDensityFn zero = [](const double*) { return -kInf; };
  EXPECT_THROW(run_ensemble(zero, {0.0}, {1.0}, o, rng), std::invalid_argument);
  o.walkers = 7;
  EXPECT_EQ(o.check(), "walkers must be an even number >= 2");
  EXPECT_THROW(run_ensemble(Gauss2{}, {0.0, 0.0}, {1.0, 1.0}, o, rng), std::invalid_argument);
}

TEST(EnsembleSampler, JointModelAdapterSummarizesTheFreeParameter) {
  const SiteProblem s = test::phobos_site(25.0, 0.005, 0.05);
  const JointModel m(s);
  EnsembleOptions o;
  std::mt19937_64 rng(2026);
  const McmcPosterior p = sample_posterior(m, o, rng);
  ASSERT_EQ(p.parameters.size(), 1u);
  const Posterior& q = p.parameters[0];
  EXPECT_EQ(q.method, "mcmc");
  EXPECT_EQ(q.nuisance, "sampled jointly: velocity");
  EXPECT_EQ(q.target, Target::friction_angle);
  EXPECT_TRUE(q.caveats.flags().empty()) << q.caveats.joined_flags(",");
  EXPECT_LT(q.ci95_lo, q.ci68_lo);
  EXPECT_LT(q.ci68_lo, q.median);
  EXPECT_LT(q.median, q.ci68_hi);
  EXPECT_LT(q.ci68_hi, q.ci95_hi);
  // The samples hold both coordinates; the velocity nuisance is drawn from about its prior.
  EXPECT_EQ(p.chain.dimension, 2);
  EXPECT_NEAR(p.chain.coordinates[1].sd, 1.0, 0.3);   // the depth constrains it only weakly
}

TEST(EnsembleSampler, MassPiledAgainstAPriorBoundIsFlagged) {
  // Depth made at 58 deg with a 20 % sigma: the posterior is cut by the 60 deg bound.
  const SiteProblem s = test::phobos_site(58.0, 0.0, 0.0, 0.2);
  const JointModel m(s);
  std::mt19937_64 rng(9);
  const McmcPosterior p = sample_posterior(m, EnsembleOptions{}, rng);
  const auto f = p.parameters[0].caveats.flag_names();
  EXPECT_NE(std::find(f.begin(), f.end(), "at_prior_bound"), f.end());
  EXPECT_LE(p.parameters[0].ci95_hi, 60.0);
}

TEST(EnsembleSampler, BothFreeFromTwoImpactsGivesTwoSummariesAroundTheTruth) {
  // Two impacts at 0.1 and 2 m/s separate the angle from the density (MODEL-NOTES).
  SiteProblem s = test::phobos_site(30.0, 0.0, 0.0, 0.01);
  s.solve_for = FreeSet::both;
  SiteProblem fast = test::phobos_site(30.0, 0.0, 0.0, 0.01);
  fast.impacts[0].velocity_mps.value = 2.0;
  const Problem gp = test::grid_problem(fast);
  fast.impacts[0].obs.depth_m = test::forward_truth(gp, 30.0, gp.known.froude).depth_m;
  fast.impacts[0].obs.depth_sigma_m = 0.01 * fast.impacts[0].obs.depth_m;
  s.impacts.push_back(fast.impacts[0]);
  const JointModel m(s);
  const std::vector<double> start = {30.0, 1400.0};   // a supplied start
  std::mt19937_64 rng(4);
  const McmcPosterior p = sample_posterior(m, EnsembleOptions{}, rng, &start);
  ASSERT_EQ(p.parameters.size(), 2u);
  EXPECT_EQ(p.parameters[0].target, Target::friction_angle);
  EXPECT_EQ(p.parameters[1].target, Target::bulk_density);
  EXPECT_EQ(p.start, start);
  EXPECT_FALSE(p.chain.chain_too_short) << p.chain.message;
  // Noise-free depths: the truth lies inside each 95 % interval (a fixed-seed draw).
  EXPECT_LT(p.parameters[0].ci95_lo, 30.0);
  EXPECT_GT(p.parameters[0].ci95_hi, 30.0);
  EXPECT_LT(p.parameters[1].ci95_lo, 1400.0);
  EXPECT_GT(p.parameters[1].ci95_hi, 1400.0);
}

}  // namespace
}  // namespace regolith::inversion
