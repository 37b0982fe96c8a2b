#include "regolith/inversion/grid_posterior.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "inversion/forward_truth.h"
#include "regolith/model/eq12_closed_form.h"

namespace regolith::inversion {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool has_flag(const Posterior& p, const std::string& f) {
  return p.caveats.has(util::flag_named(f).value());
}

// The paper's 1 kg, 10 cm sphere.
Known sphere(double g, double fr, double known_property) {
  Known k;
  k.projectile.mass_kg = 1.0;
  k.projectile.diameter_m = 0.1;
  k.gravity_mps2 = g;
  k.froude = fr;
  k.property = known_property;
  return k;
}

double forward_depth(const Problem& p, double x) {
  return test::forward_truth(p, x, p.known.froude).depth_m;
}

double forward_duration(const Problem& p, double x) {
  return test::forward_truth(p, x, p.known.froude).duration_s;
}

Problem noise_free(Target t, double g, double fr, double truth, double known, double rel_sigma) {
  Problem p;
  p.target = t;
  p.known = sphere(g, fr, known);
  p.prior = default_prior(t);
  p.obs.depth_m = forward_depth(p, truth);
  p.obs.depth_sigma_m = rel_sigma * p.obs.depth_m;
  return p;
}

TEST(GaussHermite, IntegratesPolynomialsAndGaussians) {
  for (int n : {1, 2, 5, 12, 31, 64}) {
    std::vector<double> x, w;
    gauss_hermite(n, x, w);
    // sum w = sqrt(pi), sum w x^2 = sqrt(pi)/2: exact for n >= 2; 1e-13 allows rounding of 64 terms.
    EXPECT_NEAR(std::accumulate(w.begin(), w.end(), 0.0), std::sqrt(kPi), 1e-13) << n;
    if (n >= 2) {
      double m2 = 0.0;
      for (int i = 0; i < n; ++i) m2 += w[i] * x[i] * x[i];
      EXPECT_NEAR(m2, std::sqrt(kPi) / 2.0, 1e-13) << n;
    }
  }
}

TEST(GridPosterior, NoiseFreeFrictionAngleIsRecoveredAcrossGravityAndFroude) {
  for (double g : {1e-5, 6e-3, 1.62, 9.81}) {
    for (double fr : {0.0, 0.5, 3.0, 10.0, 15.0}) {
      for (double phi : {15.0, 22.0, 45.0}) {
        const Problem p = noise_free(Target::friction_angle, g, fr, phi, 1400.0, 1e-9);
        const Posterior post = grid_posterior(p);
        // 1e-6 deg: the project's noise-free recovery target (sigma 1e-9 relative is far finer).
        EXPECT_NEAR(post.median, phi, 1e-6) << "g " << g << " Fr " << fr << " phi " << phi;
        EXPECT_NEAR(post.map, phi, 1e-6) << "g " << g << " Fr " << fr;
        EXPECT_LT(post.ci95_lo, post.median);
        EXPECT_GT(post.ci95_hi, post.median);
        EXPECT_TRUE(post.caveats.flags().empty()) << post.caveats.joined_flags(",");
      }
    }
  }
}

TEST(GridPosterior, NoiseFreeBulkDensityIsRecoveredAcrossGravityAndFroude) {
  for (double g : {1e-5, 6e-3, 9.81, 10.0}) {
    for (double fr : {0.0, 1.0, 3.0, 15.0}) {
      for (double rho : {500.0, 1400.0, 2500.0}) {
        const Problem p = noise_free(Target::bulk_density, g, fr, rho, 30.0, 1e-9);
        const Posterior post = grid_posterior(p);
        // 1e-8 relative: the project's target for the density.
        EXPECT_NEAR(post.median / rho, 1.0, 1e-8) << "g " << g << " Fr " << fr << " rho " << rho;
        EXPECT_NEAR(post.map / rho, 1.0, 1e-8);
      }
    }
  }
}

TEST(GridPosterior, NoiseFreeDepthAndDurationRecoverTheAngle) {
  for (double g : {1e-5, 1.62, 10.0}) {
    for (double fr : {0.5, 5.0, 15.0}) {
      Problem p = noise_free(Target::friction_angle, g, fr, 33.0, 1400.0, 1e-9);
      p.obs.duration_s = forward_duration(p, 33.0);
      p.obs.duration_sigma_s = 1e-9 * *p.obs.duration_s;
      const Posterior post = grid_posterior(p);
      // 1e-6 deg: the noise-free recovery target.
      EXPECT_NEAR(post.median, 33.0, 1e-6) << "g " << g << " Fr " << fr;
      EXPECT_TRUE(post.caveats.flags().empty()) << post.caveats.joined_flags(",") << " g " << g << " Fr " << fr;
      // 1e-3: both observables fit exactly at the truth, up to the duration's ~1e-10 accuracy
      // measured in sigmas of 1e-9.
      EXPECT_LT(*post.min_chi2, 1e-3);
    }
  }
}

// A plain reference: trapezoid rule on a very fine grid over the whole prior.
struct Reference {
  double median, lo68, hi68, lo95, hi95;
};
Reference brute_force(const Problem& p, int n, const NuisanceRule& rule = {1, 1, NuisanceAxis::none}) {
  const Likelihood like(p, rule);
  std::vector<double> xs(n), ls(n), cdf(n, 0.0);
  double lmax = -1e300;
  for (int i = 0; i < n; ++i) {
    xs[i] = p.prior.lo + (p.prior.hi - p.prior.lo) * i / (n - 1);
    ls[i] = like.log_likelihood(xs[i]);
    lmax = std::max(lmax, ls[i]);
  }
  for (int i = 1; i < n; ++i)
    cdf[i] = cdf[i - 1] + 0.5 * (std::exp(ls[i] - lmax) + std::exp(ls[i - 1] - lmax)) * (xs[i] - xs[i - 1]);
  auto q = [&](double prob) {
    const double t = prob * cdf[n - 1];
    const auto it = std::lower_bound(cdf.begin(), cdf.end(), t);
    const std::size_t i = std::max<std::size_t>(1, it - cdf.begin());
    return xs[i - 1] + (xs[i] - xs[i - 1]) * (t - cdf[i - 1]) / (cdf[i] - cdf[i - 1]);
  };
  return {q(0.5), q(0.15865525393145705), q(0.84134474606854295), q(0.025), q(0.975)};
}

TEST(GridPosterior, QuantilesMatchAFineTrapezoidReference) {
  // A 10 % depth sigma makes a posterior several degrees wide, skewed by the nonlinearity.
  Problem p = noise_free(Target::friction_angle, 1.62, 3.0, 30.0, 1400.0, 0.1);
  const Posterior post = grid_posterior(p);
  const Reference ref = brute_force(p, 200001);
  // 1e-4 deg: the trapezoid reference on a 2.5e-4 deg grid is good to ~1e-6 deg; the target is 1e-3.
  EXPECT_NEAR(post.median, ref.median, 1e-4);
  EXPECT_NEAR(post.ci68_lo, ref.lo68, 1e-4);
  EXPECT_NEAR(post.ci68_hi, ref.hi68, 1e-4);
  // Halving the panels changes nothing at the 1e-3 deg level (a self-convergence check).
  GridOptions coarse;
  coarse.panels = 16;
  const Posterior p16 = grid_posterior(p, coarse);
  EXPECT_NEAR(p16.median, post.median, 1e-6);   // 1e-6: GL-10 on 16 panels is already converged
  EXPECT_NEAR(p16.ci95_hi, post.ci95_hi, 1e-6);
}

TEST(GridPosterior, ANarrowPeakOnALongTailMatchesBruteForce) {
  // A 5 cm, 2 cm sphere at 0.48 m/s on Earth, 12 diameters deep to 14 %, the speed to 1 %: the
  // posterior peaks 0.1 deg wide just above the no-arrest edge (14 deg) and trails to 60 deg.
  // Its support is then the whole upper prior, and 32 uniform panels (1.4 deg each) stepped over
  // the peak: the 95 % upper bound came out 0.08 deg low. The panels now refine on it.
  Problem p;
  p.target = Target::friction_angle;
  p.known.projectile.mass_kg = 0.05;
  p.known.projectile.diameter_m = 0.02;
  p.known.gravity_mps2 = 9.81;
  const double s = std::sqrt(9.81 * 0.02);
  p.known.froude = 0.480819 / s;
  p.known.froude_sigma = 0.00480819 / s;
  p.known.property = 1400.0;
  p.obs.depth_m = 0.246919052;
  p.obs.depth_sigma_m = 0.0338328;
  p.prior = default_prior(p.target);
  const Posterior post = grid_posterior(p);
  const Reference ref = brute_force(p, 400001, post.rule);
  // 1e-4 deg: the trapezoid reference, 1.25e-4 deg apart (800 points across the peak), is good
  // to ~1e-6 deg; the old uniform panels missed by up to 0.08 deg.
  EXPECT_NEAR(post.median, ref.median, 1e-4);
  EXPECT_NEAR(post.ci68_lo, ref.lo68, 1e-4);
  EXPECT_NEAR(post.ci68_hi, ref.hi68, 1e-4);
  EXPECT_NEAR(post.ci95_lo, ref.lo95, 1e-4);
  EXPECT_NEAR(post.ci95_hi, ref.hi95, 1e-4);
}

TEST(GridPosterior, RegimeBreaksAreWhereANodeChangesRegime) {
  // The speed to 5 % on 8 nodes: each node's impact passes Z1 below some angle.
  Problem p = noise_free(Target::friction_angle, 0.006, 2.0, 30.0, 1400.0, 0.05);
  p.known.froude_sigma = 0.1;
  const NuisanceRule rule{8, 1, NuisanceAxis::none};
  const Likelihood like(p, rule);
  const std::vector<double> breaks = like.regime_breaks(p.prior.lo, p.prior.hi);
  ASSERT_FALSE(breaks.empty());
  EXPECT_LE(breaks.size(), 8u);
  EXPECT_TRUE(std::is_sorted(breaks.begin(), breaks.end()));
  std::vector<double> fr, w;
  gauss_hermite(8, fr, w);
  for (double x : breaks) {
    // Just below a break some node is in regime II and just above it in regime I (1e-9 deg:
    // the bisection runs to the doubles' resolution).
    int changed = 0;
    for (double t : fr) {
      const double f = p.known.froude + std::sqrt(2.0) * p.known.froude_sigma * t;
      model::Material m;
      m.bulk_density_kgpm3 = 1400.0;
      auto regime = [&](double phi) {
        m.friction_angle_rad = phi * kPi / 180.0;
        return model::regime_of(model::scaled(model::physical_drag(p.known.projectile, m,
                                                                   p.known.gravity_mps2,
                                                                   p.known.constants)),
                                f);
      };
      if (regime(x - 1e-9) == model::Regime::II && regime(x + 1e-9) == model::Regime::I) ++changed;
    }
    EXPECT_EQ(changed, 1) << x;
  }
  // The adaptive rule's nodes move with x: no fixed breaks.
  EXPECT_TRUE(Likelihood(p, NuisanceRule{16, 1, NuisanceAxis::froude}).regime_breaks(10, 60).empty());
}

// Brute force with the same nuisance quadrature, on a uniform grid over the whole prior.
Reference brute_force_nuisance(const Problem& p, const Posterior& post, int n) {
  return brute_force(p, n, post.rule);
}

TEST(GridPosterior, RandomCasesAreOrderedFiniteAndMatchBruteForce) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int compared = 0;
  for (int c = 0; c < 40; ++c) {
    const Target t = c % 2 ? Target::bulk_density : Target::friction_angle;
    const double g = std::pow(10.0, -5.0 + 6.0 * u(rng));
    const double fr = 15.0 * u(rng);
    const Prior pr = default_prior(t);
    const double truth = pr.lo + (pr.hi - pr.lo) * (0.05 + 0.9 * u(rng));
    Problem p = noise_free(t, g, fr, truth, t == Target::friction_angle ? 1400.0 : 30.0,
                           0.03 + 0.2 * u(rng));
    if (c % 4 == 1) p.known.froude_sigma = 0.05 * fr;
    if (c % 4 == 2) p.known.property_sigma = 0.05 * p.known.property;
    const bool with_t = c % 5 == 3 && t == Target::friction_angle;
    if (with_t) {
      p.obs.duration_s = forward_duration(p, truth);
      p.obs.duration_sigma_s = 0.05 * *p.obs.duration_s;
    }
    const Posterior post = grid_posterior(p);
    for (double x : {post.ci95_lo, post.ci68_lo, post.median, post.ci68_hi, post.ci95_hi, post.map})
      ASSERT_TRUE(std::isfinite(x)) << c;
    EXPECT_LE(pr.lo, post.ci95_lo);
    EXPECT_LE(post.ci95_lo, post.ci68_lo);
    EXPECT_LE(post.ci68_lo, post.median);
    EXPECT_LE(post.median, post.ci68_hi);
    EXPECT_LE(post.ci68_hi, post.ci95_hi);
    EXPECT_LE(post.ci95_hi, pr.hi);
    // The reference grid must resolve the posterior: at least ~200 points across the 68 % interval.
    const int n = with_t ? 20001 : 100001;
    if (post.ci68_hi - post.ci68_lo < 200.0 * (pr.hi - pr.lo) / (n - 1)) continue;
    ++compared;
    const Reference ref = brute_force_nuisance(p, post, n);
    // 1e-3 deg / 1e-3 relative: the project's quantile accuracy target (the reference itself is
    // good to about 1e-5 of the interval width at this resolution).
    const double tol = t == Target::friction_angle ? 1e-3 : 1e-3 * post.median;
    EXPECT_NEAR(post.median, ref.median, tol) << "case " << c;
    EXPECT_NEAR(post.ci68_lo, ref.lo68, tol) << "case " << c;
    EXPECT_NEAR(post.ci68_hi, ref.hi68, tol) << "case " << c;
  }
  EXPECT_GE(compared, 20);
}

TEST(GridPosterior, NuisanceVelocityWidensTheInterval) {
  Problem p = noise_free(Target::friction_angle, 9.81, 3.0, 30.0, 1400.0, 0.02);
  const Posterior fixed = grid_posterior(p);
  p.known.froude_sigma = 0.3;   // 10 % speed uncertainty
  const Posterior marg = grid_posterior(p);
  EXPECT_GT(marg.ci68_hi - marg.ci68_lo, 1.5 * (fixed.ci68_hi - fixed.ci68_lo));
  EXPECT_NE(marg.nuisance.find("gauss-hermite"), std::string::npos) << marg.nuisance;
  EXPECT_EQ(fixed.nuisance, "none");
  // More points do not move the quantiles: the automatic choice resolves the nuisance.
  GridOptions many;
  many.nuisance_points = 64;
  const Posterior ref = grid_posterior(p, many);
  // 1e-3 deg: the project's quantile accuracy target.
  EXPECT_NEAR(marg.median, ref.median, 1e-3);
  EXPECT_NEAR(marg.ci95_lo, ref.ci95_lo, 1e-3);
  EXPECT_NEAR(marg.ci95_hi, ref.ci95_hi, 1e-3);
}

// x where the noise-free depth at (Froude fr, known property k) equals the observed depth.
double root_at(Problem p, double fr, double k) {
  p.known.froude = fr;
  p.known.property = k;
  double lo = p.prior.lo, hi = p.prior.hi;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (forward_depth(p, mid) > p.obs.depth_m) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

// In the limit of an exact depth, the posterior with nuisances u ~ N(0, 1) is
//   p(x) = E_u[ delta(x - x*(u)) / |dz/dx (x*(u), u)| ]
// (the delta function of the likelihood, changed to the variable x): the roots x*(u) weighted by
// the inverse depth sensitivity. Weighted quantiles of weighted samples give the reference.
struct WeightedSample {
  double x, w;
};
double weighted_quantile(std::vector<WeightedSample> v, double prob) {
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.x < b.x; });
  double total = 0.0;
  for (const auto& s : v) total += s.w;
  double acc = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double next = acc + v[i].w;
    if (next >= prob * total) {   // interpolate between neighbours, mid-weight convention
      if (i == 0) return v[0].x;
      const double f = (prob * total - (acc - 0.5 * v[i - 1].w)) / (0.5 * v[i - 1].w + 0.5 * v[i].w);
      return v[i - 1].x + std::clamp(f, 0.0, 1.0) * (v[i].x - v[i - 1].x);
    }
    acc = next;
  }
  return v.back().x;
}
WeightedSample delta_limit_sample(const Problem& p, double fr, double k, double density_weight) {
  Problem q = p;
  q.known.froude = fr;
  q.known.property = k;
  const double x = root_at(p, fr, k);
  const double h = 1e-6 * x;
  const double dzdx = (forward_depth(q, x + h) - forward_depth(q, x - h)) / (2 * h);
  return {x, density_weight / std::abs(dzdx)};
}

TEST(GridPosterior, DominantSpeedNuisanceMatchesTheDeltaLimit) {
  // Depth known to 1e-7 relative, speed to 5 %: plain Gauss-Hermite would need thousands of
  // points; the adaptive rule must reproduce the delta-limit posterior, here integrated over the
  // speed on a fine deterministic grid.
  for (double g : {9.81, 0.006}) {
    Problem p = noise_free(Target::friction_angle, g, 3.0, 30.0, 1400.0, 1e-7);
    p.known.froude_sigma = 0.15;
    const Posterior post = grid_posterior(p);
    EXPECT_EQ(post.rule.adaptive, NuisanceAxis::froude) << post.nuisance;
    EXPECT_NE(post.nuisance.find("adaptive gauss-hermite"), std::string::npos);
    std::vector<WeightedSample> ref;
    for (double u = -8.0; u <= 8.0; u += 1e-3)
      ref.push_back(delta_limit_sample(p, 3.0 + 0.15 * u, 1400.0, std::exp(-0.5 * u * u)));
    // 1e-3 deg: the quantile target; the depth sigma adds ~1e-5 deg to the delta limit and the
    // reference grid (1e-3 of a speed sigma) errs by less than 1e-4 deg.
    EXPECT_NEAR(post.median, weighted_quantile(ref, 0.5), 1e-3);
    EXPECT_NEAR(post.ci68_lo, weighted_quantile(ref, 0.15865525393145705), 1e-3);
    EXPECT_NEAR(post.ci68_hi, weighted_quantile(ref, 0.84134474606854295), 1e-3);
    EXPECT_NEAR(post.ci95_lo, weighted_quantile(ref, 0.025), 1e-3);
    EXPECT_NEAR(post.ci95_hi, weighted_quantile(ref, 0.975), 1e-3);
  }
}

TEST(GridPosterior, DominantPropertyNuisanceMatchesTheDeltaLimit) {
  // Friction angle known to +/- 2 deg, depth to 1e-7: the density posterior.
  Problem p = noise_free(Target::bulk_density, 1.62, 2.0, 1500.0, 30.0, 1e-7);
  p.known.property_sigma = 2.0;
  const Posterior post = grid_posterior(p);
  EXPECT_EQ(post.rule.adaptive, NuisanceAxis::property) << post.nuisance;
  std::vector<WeightedSample> ref;
  for (double u = -8.0; u <= 8.0; u += 1e-3)
    ref.push_back(delta_limit_sample(p, 2.0, 30.0 + 2.0 * u, std::exp(-0.5 * u * u)));
  // 1e-3 relative: the quantile target.
  EXPECT_NEAR(post.median / weighted_quantile(ref, 0.5), 1.0, 1e-3);
  EXPECT_NEAR(post.ci68_lo / weighted_quantile(ref, 0.15865525393145705), 1.0, 1e-3);
  EXPECT_NEAR(post.ci68_hi / weighted_quantile(ref, 0.84134474606854295), 1.0, 1e-3);
}

TEST(GridPosterior, TwoDominantNuisancesMatchMonteCarlo) {
  Problem p = noise_free(Target::friction_angle, 9.81, 3.0, 30.0, 1400.0, 1e-6);
  p.known.froude_sigma = 0.15;
  p.known.property_sigma = 100.0;
  const Posterior post = grid_posterior(p);
  EXPECT_NE(post.rule.adaptive, NuisanceAxis::none);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<WeightedSample> ref;
  for (int i = 0; i < 20000; ++i)
    ref.push_back(delta_limit_sample(p, 3.0 + 0.15 * n(rng), 1400.0 + 100.0 * n(rng), 1.0));
  // 0.05 deg: the Monte Carlo error of a quantile from 2e4 (weighted) draws is about
  // 2.5 / sqrt(2e4) sigma_x ~ 0.02 deg with sigma_x ~ 1 deg; 0.05 deg is 2.5 of those.
  EXPECT_NEAR(post.median, weighted_quantile(ref, 0.5), 0.05);
  EXPECT_NEAR(post.ci68_lo, weighted_quantile(ref, 0.15865525393145705), 0.05);
  EXPECT_NEAR(post.ci68_hi, weighted_quantile(ref, 0.84134474606854295), 0.05);
  EXPECT_LE(post.ci95_lo, post.ci68_lo);
  EXPECT_LE(post.ci68_hi, post.ci95_hi);
}

TEST(GridPosterior, NuisanceKnownPropertyIsMarginalized) {
  Problem p = noise_free(Target::friction_angle, 0.006, 1.0, 30.0, 1400.0, 0.02);
  const Posterior fixed = grid_posterior(p);
  p.known.property_sigma = 200.0;
  const Posterior marg = grid_posterior(p);
  EXPECT_GT(marg.ci68_hi - marg.ci68_lo, fixed.ci68_hi - fixed.ci68_lo);
  EXPECT_NE(marg.nuisance.find("bulk-density"), std::string::npos) << marg.nuisance;
}

TEST(GridPosteriorFlags, Unconstrained) {
  Problem p = noise_free(Target::friction_angle, 9.81, 3.0, 30.0, 1400.0, 1.0);   // 100 % sigma
  const Posterior post = grid_posterior(p);
  EXPECT_TRUE(has_flag(post, "unconstrained"));
}

TEST(GridPosteriorFlags, ObservationOutsideModelRangeGivesTheReachableInterval) {
  Problem p = noise_free(Target::friction_angle, 9.81, 3.0, 30.0, 1400.0, 1e-3);
  p.obs.depth_m = 1e-4;   // far shallower than phi = 60 deg gives
  p.obs.depth_sigma_m = 1e-5;
  const Posterior post = grid_posterior(p);
  EXPECT_TRUE(has_flag(post, "observation_outside_model_range"));
  EXPECT_TRUE(has_flag(post, "at_prior_bound"));
  EXPECT_NEAR(post.map, 60.0, 1e-9);   // 1e-9: the MAP is clamped to the bound, not solved for
  EXPECT_NEAR(post.reachable_depth_lo_m, forward_depth(p, 60.0), 1e-15);
  EXPECT_NEAR(post.reachable_depth_hi_m, forward_depth(p, 10.0), 1e-15);
  bool said = false;
  for (const auto& m : post.caveats.messages()) said |= m.find("reaches, [") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(GridPosteriorFlags, NoArrestRegion) {
  // A 20 kg, 10 cm probe: f_o < m g for the small angles of the prior.
  Problem p;
  p.target = Target::friction_angle;
  p.known = sphere(1.62, 2.0, 1400.0);
  p.known.projectile.mass_kg = 20.0;
  p.prior = default_prior(p.target);
  p.obs.depth_m = forward_depth(p, 50.0);
  p.obs.depth_sigma_m = 0.05 * p.obs.depth_m;
  const Posterior post = grid_posterior(p);
  EXPECT_TRUE(has_flag(post, "no_arrest_region"));
  EXPECT_TRUE(std::isinf(post.reachable_depth_hi_m));
  EXPECT_NEAR(post.median, 50.0, 2.0);   // 2 deg: a 5 % depth sigma, about 1 deg wide here
}

TEST(GridPosteriorFlags, WholePriorNoArrestIsNoPosterior) {
  Problem p;
  p.target = Target::friction_angle;
  p.known = sphere(1.62, 2.0, 50.0);
  p.known.projectile.mass_kg = 1000.0;
  p.prior = {10.0, 20.0};
  p.obs.depth_m = 0.1;
  p.obs.depth_sigma_m = 0.01;
  EXPECT_THROW(grid_posterior(p), NoPosterior);
}

TEST(GridPosteriorFlags, AtPriorBound) {
  Problem p = noise_free(Target::friction_angle, 9.81, 3.0, 59.5, 1400.0, 0.02);
  const Posterior post = grid_posterior(p);
  EXPECT_TRUE(has_flag(post, "at_prior_bound"));
  EXPECT_FALSE(has_flag(post, "observation_outside_model_range"));
}

TEST(GridPosteriorFlags, ObservationsInconsistent) {
  Problem p = noise_free(Target::friction_angle, 9.81, 3.0, 30.0, 1400.0, 0.01);
  p.obs.duration_s = forward_duration(p, 30.0);
  p.obs.duration_sigma_s = 0.01 * *p.obs.duration_s;
  const Posterior ok = grid_posterior(p);
  EXPECT_FALSE(has_flag(ok, "observations_inconsistent"));
  ASSERT_TRUE(ok.min_chi2.has_value());
  EXPECT_LT(*ok.min_chi2, 1e-6);   // noise-free: both fit exactly at the truth
  p.obs.duration_s = 2.0 * forward_duration(p, 30.0);   // no angle gives this pair
  const Posterior bad = grid_posterior(p);
  EXPECT_TRUE(has_flag(bad, "observations_inconsistent"));
}

TEST(GridPosteriorFlags, ConsistencyCheckCountsNuisancesFairly) {
  // Depth to 1e-4 relative, speed to 5 %: the speed absorbs the difference, no flag. Marginal
  // likelihoods carry an Occam factor ~ sigma_z / (speed effect) that must not read as misfit.
  Problem p = noise_free(Target::friction_angle, 0.006, 4.0, 22.0, 1400.0, 1e-4);
  p.known.froude_sigma = 0.2;
  p.known.froude = 4.0 * 1.01;   // the nominal speed is 1 % off the truth: 0.2 sigma
  p.obs.duration_s = forward_duration(noise_free(Target::friction_angle, 0.006, 4.0, 22.0, 1400.0, 1e-4), 22.0);
  p.obs.duration_sigma_s = 0.02 * *p.obs.duration_s;
  const Posterior ok = grid_posterior(p);
  EXPECT_FALSE(has_flag(ok, "observations_inconsistent")) << *ok.min_chi2;
  EXPECT_LT(*ok.min_chi2, 1.0);   // 1: the 0.2-sigma speed offset costs about 0.04
  p.obs.duration_s = 1.5 * *p.obs.duration_s;
  const Posterior bad = grid_posterior(p);
  EXPECT_TRUE(has_flag(bad, "observations_inconsistent")) << *bad.min_chi2;
}

TEST(GridPosterior, PosteriorCurveIsNormalized) {
  Problem p = noise_free(Target::bulk_density, 0.006, 3.0, 1500.0, 30.0, 0.05);
  const Posterior post = grid_posterior(p);
  const auto curve = posterior_curve(p, post, 201);
  ASSERT_EQ(curve.size(), 201u);
  EXPECT_DOUBLE_EQ(curve.back().cdf, 1.0);
  // The CDF on the curve crosses 1/2 at the median (1e-4 relative: linear interpolation between
  // points 1/200 of the support apart errs by ~(step)^2 f' / f, about 1e-5 relative here).
  int crossings = 0;
  for (std::size_t i = 1; i < curve.size(); ++i)
    if (curve[i - 1].cdf < 0.5 && curve[i].cdf >= 0.5) {
      const double x = curve[i - 1].x + (0.5 - curve[i - 1].cdf) / (curve[i].cdf - curve[i - 1].cdf) *
                                            (curve[i].x - curve[i - 1].x);
      EXPECT_NEAR(x / post.median, 1.0, 1e-4);
      ++crossings;
    }
  EXPECT_EQ(crossings, 1);
}

TEST(GridPosterior, SpikeAgainstABoundIsAPointMassNotNaN) {
  // Depth to 1e-12 m, far outside the reachable range: all mass within an ulp of the bound.
  Problem p = noise_free(Target::bulk_density, 1e-5, 15.0, 1500.0, 30.0, 1e-3);
  p.obs.depth_m = 10.0 * p.obs.depth_m;
  p.obs.depth_sigma_m = 1e-12;
  const Posterior post = grid_posterior(p);
  EXPECT_EQ(post.median, 300.0);
  EXPECT_EQ(post.ci95_hi, 300.0);
  EXPECT_TRUE(has_flag(post, "observation_outside_model_range"));
  const auto curve = posterior_curve(p, post, 11);
  for (const auto& c : curve) {
    EXPECT_FALSE(std::isnan(c.density));
    EXPECT_FALSE(std::isnan(c.cdf));
  }
  EXPECT_EQ(curve.back().cdf, 1.0);
}

TEST(GridPosterior, DepthOnlyPosteriorIsFast) {
  const Problem p = noise_free(Target::friction_angle, 1.62, 3.0, 30.0, 1400.0, 0.05);
  const Posterior post = grid_posterior(p);
  // A 1-D depth-only posterior costs about 300 likelihood calls (66 coarse, ~15 for the MAP,
  // ~20 for the support, ~20 panels of 10; docs/performance.md): 400 leaves room, 800 was the
  // count before the panels refined only where needed.
  EXPECT_LT(post.evaluations, 400);
}

}  // namespace
}  // namespace regolith::inversion
