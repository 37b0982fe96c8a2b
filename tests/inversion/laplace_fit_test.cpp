#include "regolith/inversion/laplace_fit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "inversion/methods_fixtures.h"

namespace regolith::inversion {
namespace {

bool has(const Posterior& p, const std::string& flag) {
  return p.caveats.has(util::flag_named(flag).value());
}

TEST(LaplaceFit, NoiseFreeDepthComesBackAsTheMap) {
  for (double truth : {12.0, 25.0, 45.0, 58.0}) {
    const SiteProblem s = test::phobos_site(truth, 0.0, 0.0, 1e-9);
    const LaplaceFit f = laplace_fit(JointModel(s));
    // The noise-free recovery bound; the posterior sd here is ~1e-8 deg.
    EXPECT_NEAR(f.map[0], truth, 1e-6) << truth;
    EXPECT_LT(f.sd[0], 1e-6) << truth;
    EXPECT_LT(f.min_chi2, 1e-6) << truth;   // the observation is exactly reachable
    EXPECT_EQ(f.parameters[0].method, "lsq");
    EXPECT_TRUE(f.parameters[0].caveats.flags().empty()) << truth;
  }
}

TEST(LaplaceFit, NuisanceVelocityIsFittedJointly) {
  const SiteProblem s = test::phobos_site(25.0, 0.001, 0.05);
  const LaplaceFit f = laplace_fit(JointModel(s));
  ASSERT_EQ(f.map.size(), 2u);
  EXPECT_EQ(f.parameters[0].nuisance, "maximized jointly: velocity");
  // Noise-free depth: the joint optimum is the truth with the nuisance at its prior mean.
  EXPECT_NEAR(f.map[0], 25.0, 1e-6);
  EXPECT_NEAR(f.map[1], 0.0, 1e-6);
  // Covariance is symmetric and positive on the diagonal.
  EXPECT_NEAR(f.covariance[1], f.covariance[2], 1e-12 * std::abs(f.covariance[1]));
  EXPECT_GT(f.covariance[3], 0.0);
}

TEST(LaplaceFit, SkewedPosteriorIsFlagged) {
  // Depth sigma 5 mm on a 6.5 cm depth without other nuisances: the angle posterior is skewed
  // (depth ~ 1 / tan(phi)); far from the bounds, only the Gaussian check can see it.
  const SiteProblem s = test::phobos_site(25.0, 0.005, 0.0);
  const LaplaceFit f = laplace_fit(JointModel(s));
  const Posterior& p = f.parameters[0];
  EXPECT_TRUE(has(p, "gaussian_band_unreliable"));
  EXPECT_FALSE(has(p, "at_prior_bound"));
  EXPECT_TRUE(f.gaussian_band_unreliable);
  ASSERT_FALSE(p.caveats.messages().empty());
  EXPECT_NE(p.caveats.messages()[0].find("not near-Gaussian"), std::string::npos);
  // The skew is toward small angles: the profile falls faster below the MAP than above.
  EXPECT_GT(f.profile_drop[0][0], f.profile_drop[0][3]);
}

TEST(LaplaceFit, WideSigmaNearThePriorEdgeIsFlaggedAndClipped) {
  const SiteProblem s = test::phobos_site(50.0, 0.0, 0.0, 0.3);
  const LaplaceFit f = laplace_fit(JointModel(s));
  const Posterior& p = f.parameters[0];
  EXPECT_TRUE(has(p, "at_prior_bound"));
  EXPECT_TRUE(has(p, "gaussian_band_unreliable"));
  EXPECT_LE(p.ci95_hi, 60.0);   // clipped to the prior
  EXPECT_EQ(p.ci95_hi, 60.0);   // the unclipped band ends beyond it
}

TEST(LaplaceFit, BothFreeWithOneDepthIsRankDeficient) {
  // MODEL-NOTES "Sensitivity": one depth cannot separate phi from rho_g.
  SiteProblem s = test::phobos_site(30.0, 0.005, 0.0);
  s.solve_for = FreeSet::both;
  const LaplaceFit f = laplace_fit(JointModel(s));
  ASSERT_EQ(f.parameters.size(), 2u);
  EXPECT_TRUE(f.rank_deficient);
  EXPECT_GT(f.condition_number, 1e12);
  for (const Posterior& p : f.parameters) {
    EXPECT_TRUE(has(p, "rank_deficient"));
    ASSERT_FALSE(p.caveats.messages().empty());
    EXPECT_NE(p.caveats.messages().back().find("condition number"), std::string::npos);
  }
  // The band is the prior, not Ceres's pseudo-inverse.
  EXPECT_EQ(f.parameters[0].ci95_lo, 10.0);
  EXPECT_EQ(f.parameters[0].ci95_hi, 60.0);
  EXPECT_EQ(f.parameters[1].ci95_lo, 300.0);
  EXPECT_EQ(f.parameters[1].ci95_hi, 3500.0);
}

TEST(LaplaceFit, TwoImpactsAtDifferentSpeedsSeparateThePair) {
  // A second impact at another Froude number is the second observable (MODEL-NOTES).
  SiteProblem s = test::phobos_site(30.0, 0.0, 0.0, 1e-4);
  s.solve_for = FreeSet::both;
  SiteProblem fast = test::phobos_site(30.0, 0.0, 0.0, 1e-4);
  fast.impacts[0].velocity_mps.value = 0.5;
  const Problem gp = test::grid_problem(fast);
  fast.impacts[0].obs.depth_m = test::forward_truth(gp, 30.0, gp.known.froude).depth_m;
  fast.impacts[0].obs.depth_sigma_m = 1e-4 * fast.impacts[0].obs.depth_m;
  s.impacts.push_back(fast.impacts[0]);
  const LaplaceFit f = laplace_fit(JointModel(s));
  EXPECT_FALSE(f.rank_deficient) << f.condition_number;
  // Noise-free depths: the pair comes back (tolerance: a small fraction of the sd).
  EXPECT_NEAR(f.map[0], 30.0, 0.05 * f.sd[0] + 1e-6);
  EXPECT_NEAR(f.map[1], 1400.0, 0.05 * f.sd[1] + 1e-4);
}

TEST(LaplaceFit, BadOptionsAreRejected) {
  LaplaceOptions o;
  o.gaussian_tolerance = 0.0;
  EXPECT_EQ(o.check(), "gaussian_tolerance must be > 0");
  EXPECT_THROW(laplace_fit(JointModel(test::phobos_site(25.0, 0.005, 0.0)), o),
               std::invalid_argument);
}

}  // namespace
}  // namespace regolith::inversion
