// The three methods on the same posterior ("Methods agree"): the grid's deterministic
// quadrature as the reference, the ensemble sampler within its Monte Carlo error, the Laplace fit
// within a stated tolerance where the posterior is near-Gaussian.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "inversion/methods_fixtures.h"
#include "regolith/inversion/ensemble_sampler.h"
#include "regolith/inversion/grid_posterior.h"
#include "regolith/inversion/laplace_fit.h"

namespace regolith::inversion {
namespace {

// The grid's density at x, linearly interpolated on a fine curve of its posterior.
double grid_density(const std::vector<PosteriorSample>& curve, double x) {
  for (std::size_t i = 1; i < curve.size(); ++i)
    if (curve[i].x >= x) {
      const double t = (x - curve[i - 1].x) / (curve[i].x - curve[i - 1].x);
      return curve[i - 1].density + t * (curve[i].density - curve[i - 1].density);
    }
  return curve.back().density;
}

struct Quantiles {
  double q[5];
};
Quantiles of(const Posterior& p) {
  return {{p.ci95_lo, p.ci68_lo, p.median, p.ci68_hi, p.ci95_hi}};
}
constexpr double kLevels[5] = {0.025, 0.15865525393145707, 0.5, 0.8413447460685429, 0.975};

// Paper sphere at Phobos gravity 0.0057 m/s^2, 0.1 m/s, 1400 kg/m^3 known, depth made at 25 deg,
// depth sigma 5 mm, velocity sigma 5 %.
TEST(MethodsAgree, GridMcmcAndLsqOnANearGaussianPhobosPosterior) {
  const SiteProblem s = test::phobos_site(25.0, 0.005, 0.05);
  const Problem g = test::grid_problem(s);
  const Posterior grid = grid_posterior(g);
  const auto curve = posterior_curve(g, grid, 2001);
  const JointModel m(s);

  EnsembleOptions o;
  std::mt19937_64 rng(20260101);
  const McmcPosterior mc = sample_posterior(m, o, rng);
  ASSERT_FALSE(mc.chain.chain_too_short) << mc.chain.message;
  const double ess = mc.chain.coordinates[0].effective_sample_size;
  const Quantiles qg = of(grid), qm = of(mc.parameters[0]);
  for (int i = 0; i < 5; ++i) {
    // Monte Carlo standard error of a quantile: sqrt(p (1 - p) / ESS) / density there; 4 of them
    // (a fixed seed, so this is one draw that a wrong sampler would miss by far more).
    const double se = std::sqrt(kLevels[i] * (1.0 - kLevels[i]) / ess) / grid_density(curve, qg.q[i]);
    EXPECT_NEAR(qm.q[i], qg.q[i], 4.0 * se) << "quantile " << kLevels[i] << " se " << se;
  }

  // At this depth sigma (5 mm on 6.5 cm) the posterior is skewed enough that the Laplace band is
  // off by up to 0.25 of the 68 % width: lsq must say so rather than agree.
  const LaplaceFit lsq = laplace_fit(m);
  const auto f = lsq.parameters[0].caveats.flag_names();
  EXPECT_NE(std::find(f.begin(), f.end(), "gaussian_band_unreliable"), f.end());
}

TEST(MethodsAgree, LsqEqualsGridWhereThePosteriorIsNearGaussian) {
  // Depth sigma 1 mm, velocity 5 %: profile drops within 5 % of a Gaussian's.
  const SiteProblem s = test::phobos_site(25.0, 0.001, 0.05);
  const Posterior grid = grid_posterior(test::grid_problem(s));
  const LaplaceFit lsq = laplace_fit(JointModel(s));
  const Posterior& l = lsq.parameters[0];
  EXPECT_TRUE(l.caveats.flags().empty()) << (l.caveats.messages().empty() ? "" : l.caveats.messages()[0]);
  const double width = grid.ci68_hi - grid.ci68_lo;
  const Quantiles qg = of(grid), ql = of(l);
  // The Laplace band's error is first order in the posterior's skewness, measured ~1.5 % of the
  // 68 % width here; 3 % bounds it (a wrong covariance or MAP misses by far more).
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(ql.q[i], qg.q[i], 0.03 * width) << kLevels[i];
  EXPECT_NEAR(l.map, grid.map, 0.03 * width);
}

TEST(MethodsAgree, McmcAndGridWithANuisanceDensity) {
  // The known bulk density uncertain (1400 +/- 150 kg/m^3) as well as the speed: three
  // coordinates, still one posterior.
  SiteProblem s = test::phobos_site(30.0, 0.003, 0.05);
  s.bulk_density_kgpm3.sigma = 150.0;
  const Problem g = test::grid_problem(s);
  const Posterior grid = grid_posterior(g);
  const auto curve = posterior_curve(g, grid, 201);
  std::mt19937_64 rng(77);
  const McmcPosterior mc = sample_posterior(JointModel(s), EnsembleOptions{}, rng);
  ASSERT_FALSE(mc.chain.chain_too_short) << mc.chain.message;
  const double ess = mc.chain.coordinates[0].effective_sample_size;
  const Quantiles qg = of(grid), qm = of(mc.parameters[0]);
  for (int i = 0; i < 5; ++i) {
    const double se = std::sqrt(kLevels[i] * (1.0 - kLevels[i]) / ess) / grid_density(curve, qg.q[i]);
    EXPECT_NEAR(qm.q[i], qg.q[i], 4.0 * se) << "quantile " << kLevels[i];   // 4 MC errors
  }
}

}  // namespace
}  // namespace regolith::inversion
