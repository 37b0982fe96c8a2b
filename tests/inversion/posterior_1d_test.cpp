// The one-dimensional posterior quadrature on densities whose quantiles are known in closed
// form: where the panels must refine (a peak far narrower than the support), where the density's
// curvature jumps (a split normal), and what that costs in calls.
#include "regolith/inversion/posterior_1d.h"

#include <gtest/gtest.h>

#include <cmath>

namespace regolith::inversion {
namespace {

double Phi(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

// x with cdf(x) = p by bisection on [lo, hi] (cdf increasing).
template <class F>
double invert_cdf(F&& cdf, double p, double lo, double hi) {
  for (int it = 0; it < 200; ++it) {
    const double m = 0.5 * (lo + hi);
    if (cdf(m) < p) lo = m;
    else hi = m;
  }
  return 0.5 * (lo + hi);
}

struct Counted {
  long calls = 0;
};

TEST(Summarize1d, AGaussianIsExactAndCheap) {
  Counted n;
  const double m = 31.0, s = 2.0;
  LogLikelihood1d ll = [&](double x) {
    ++n.calls;
    return -0.5 * (x - m) * (x - m) / (s * s);
  };
  const auto q = summarize_1d(ll, 10.0, 60.0, 30.0, GridOptions{});
  ASSERT_TRUE(q);
  // 1e-9 deg: the panels are refined until the interpolants miss under 1e-7 of the mass, and
  // that bound is loose by orders of magnitude on a Gaussian.
  EXPECT_NEAR(q->median, m, 1e-9);
  EXPECT_NEAR(q->ci68_lo, m - s, 1e-8);
  EXPECT_NEAR(q->ci68_hi, m + s, 1e-8);
  EXPECT_NEAR(q->ci95_lo, m - 1.959963984540054 * s, 1e-8);
  EXPECT_NEAR(q->ci95_hi, m + 1.959963984540054 * s, 1e-8);
  EXPECT_NEAR(q->map, m, 1e-6);   // a flat top: the position to ~sqrt(eps) of the bracket
  // The work: 66 coarse points, ~15 for the MAP, ~20 for the edges, ~20 panels of 10.
  EXPECT_LT(n.calls, 400);
}

// The entropy the forecast's information gain rests on: a Gaussian's is 0.5 ln(2 pi e s^2), and
// a uniform density's the log of its width.
TEST(Summarize1d, EntropyOfAGaussianAndOfAFlatDensity) {
  const double m = 31.0, s = 0.37;
  LogLikelihood1d gauss = [&](double x) { return -0.5 * (x - m) * (x - m) / (s * s); };
  const auto g = summarize_1d(gauss, 10.0, 60.0, 30.0, GridOptions{});
  ASSERT_TRUE(g);
  // 1e-8: the mass's quadrature is exact to ~1e-9 here; the tail cut at e^-40 leaves ~1e-17.
  EXPECT_NEAR(g->entropy, 0.5 * std::log(2.0 * 3.14159265358979323846 * std::exp(1.0) * s * s), 1e-8);
  LogLikelihood1d flat = [](double) { return 0.0; };
  const auto f = summarize_1d(flat, 10.0, 60.0, 30.0, GridOptions{});
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->entropy, std::log(50.0), 1e-12);   // a constant: exact on every panel
}

TEST(Summarize1d, APeakMuchNarrowerThanTheSupportIsResolved) {
  // 70 % in a spike 0.03 wide, 30 % in a broad hump 10 wide: the support is the broad hump's,
  // 1,000 spike widths across, so uniform panels would step over the spike.
  const double a = 0.7, m1 = 20.0, s1 = 0.03, m2 = 35.0, s2 = 10.0;
  auto pdf = [&](double x) {
    return a / s1 * std::exp(-0.5 * std::pow((x - m1) / s1, 2)) +
           (1 - a) / s2 * std::exp(-0.5 * std::pow((x - m2) / s2, 2));
  };
  const double lo = 10.0, hi = 60.0;
  auto cdf = [&](double x) {
    auto mass = [&](double y) { return a * Phi((y - m1) / s1) + (1 - a) * Phi((y - m2) / s2); };
    return (mass(x) - mass(lo)) / (mass(hi) - mass(lo));
  };
  LogLikelihood1d ll = [&](double x) { return std::log(pdf(x)); };
  const auto q = summarize_1d(ll, lo, hi, m1, GridOptions{});
  ASSERT_TRUE(q);
  // 1e-6 deg against the exact quantiles (bisection on the erfc form): the target is 1e-4.
  for (const auto& [got, p] : {std::pair{q->median, 0.5}, {q->ci68_lo, 0.15865525393145705},
                               {q->ci68_hi, 0.84134474606854295}, {q->ci95_lo, 0.025},
                               {q->ci95_hi, 0.975}})
    EXPECT_NEAR(got, invert_cdf(cdf, p, lo, hi), 1e-6) << p;
}

TEST(Summarize1d, ACurvatureJumpIsResolvedWithOrWithoutTheBreakGiven) {
  // A split normal: sigma 1 below the mode, 3 above. Its density is smooth except at the mode,
  // where the curvature jumps (as a nuisance node's regime change makes the likelihood).
  const double m = 25.3, sl = 1.0, sr = 3.0;
  LogLikelihood1d ll = [&](double x) {
    const double s = x < m ? sl : sr;
    return -0.5 * (x - m) * (x - m) / (s * s);
  };
  auto exact = [&](double p) {
    const double pl = sl / (sl + sr);   // the mass below the mode
    if (p < pl)
      return invert_cdf([&](double x) { return 2.0 * sl / (sl + sr) * Phi((x - m) / sl); }, p,
                        m - 20, m);
    return invert_cdf([&](double x) { return pl + 2.0 * sr / (sl + sr) * (Phi((x - m) / sr) - 0.5); },
                      p, m, m + 40);
  };
  for (const bool given : {false, true}) {
    Counted n;
    LogLikelihood1d counted = [&](double x) {
      ++n.calls;
      return ll(x);
    };
    const std::vector<double> breaks = given ? std::vector<double>{m} : std::vector<double>{};
    const auto q = summarize_1d(counted, 10.0, 60.0, 25.0, GridOptions{}, breaks);
    ASSERT_TRUE(q);
    // 1e-7 deg: the panel holding the kink is refined (or ends there) until its interpolant
    // misses under 1e-7 of the mass.
    for (const auto& [got, p] : {std::pair{q->median, 0.5}, {q->ci68_lo, 0.15865525393145705},
                                 {q->ci68_hi, 0.84134474606854295}, {q->ci95_lo, 0.025},
                                 {q->ci95_hi, 0.975}})
      EXPECT_NEAR(got, exact(p), 1e-7) << p << (given ? " break given" : " no break");
    RecordProperty(given ? "calls_with_break" : "calls_without_break", static_cast<int>(n.calls));
  }
}

}  // namespace
}  // namespace regolith::inversion
