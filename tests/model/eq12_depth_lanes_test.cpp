// The depth by lane arithmetic (src/model/depth_lanes.h): its functions against long-double
// references, the depth against the guarded closed form, and a column of cases giving every case
// the same bits as the case alone, in every instruction set the processor has.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "depth_block.h"
#include "depth_lanes.h"
#include "regolith/model/eq12_closed_form.h"

namespace regolith::model {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kInf = std::numeric_limits<double>::infinity();

double rel(long double got, long double want) {
  return static_cast<double>(std::fabs((got - want) / want));
}

std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

// W0 to long-double precision by Halley's method from a start within the basin.
long double w0_reference(long double x) {
  long double w = x < 1 ? x : std::log(x);
  for (int i = 0; i < 60; ++i) {   // from x or ln x, 60 steps converge anywhere on the domain
    const long double e = std::exp(w), f = w * e - x;
    w -= f / (e * (w + 1) - (w + 2) * f / (2 * w + 2));
  }
  return w;
}

TEST(DepthLanes, ExpAndLogAreWithinAnUlp) {
  // Bound: each is a polynomial of about 1 ulp whose truncation is below 5e-18 (depth_lanes.h).
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double exp_worst = 0.0, log_worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double x = -708.0 + 1417.0 * u(rng);
    exp_worst = std::max(exp_worst, rel(lanes::exp_lane(x), std::exp(static_cast<long double>(x))));
    const double y = std::pow(10.0, -300.0 + 600.0 * u(rng));
    if (y != 1.0)
      log_worst = std::max(log_worst, rel(lanes::log_lane(y), std::log(static_cast<long double>(y))));
  }
  EXPECT_LE(exp_worst, kEps);
  EXPECT_LE(log_worst, kEps);
}

TEST(DepthLanes, Log1pKeepsItsPrecisionNearZero) {
  // Bound: 2 ulp, the log's ulp plus the first-order correction of 1 + y's rounding.
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double y = std::pow(10.0, -20.0 + 25.0 * u(rng)) * (i % 2 ? 1.0 : -0.5);
    if (y <= -1.0) continue;
    worst = std::max(worst, rel(lanes::log1p_lane(y), std::log1p(static_cast<long double>(y))));
  }
  EXPECT_LE(worst, 2.0 * kEps);
}

TEST(DepthLanes, LambertW0OnItsDomain) {
  // Bound: 3 ulp; three Halley steps from Winitzki's start leave rounding only (near -0.276,
  // W's slope 1 / (e^W (1 + W)) is 2.2, which scales the argument's rounding).
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0.0;
  for (int i = 0; i < 30000; ++i) {
    const double x = i % 3 == 0 ? -0.2759 * u(rng) : i % 3 == 1 ? 3.0 * u(rng)
                                                                : std::pow(10.0, -300.0 + 600.0 * u(rng));
    worst = std::max(worst, rel(lanes::w0_lane(x), w0_reference(x)));
  }
  EXPECT_LE(worst, 3.0 * kEps);
  EXPECT_EQ(lanes::w0_lane(0.0), 0.0);
}

TEST(DepthLanes, OnePlusWNearTheBranchPointFromDelta) {
  // 1 + W0((delta - 1) / e) with delta given exactly: the reference solves (1 - w) e^w = 1 - delta
  // in long double, by the same series (the closed form cancels below delta ~ 1e-19). Bound: 4 ulp of w1 (four Newton steps on a residual of a few ulp).
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0.0;
  for (int i = 0; i < 30000; ++i) {
    const double delta = i % 2 ? 0.25 * u(rng) : std::pow(10.0, -30.0 + 29.4 * u(rng));
    long double w = std::sqrt(2.0L * delta);
    for (int k = 0; k < 12; ++k) {   // Newton from sqrt(2 delta): quadratic, 12 steps to long double
      long double S = 0, term = w;   // (1 - w) e^w - 1 = -sum_{n>=2} (n - 1) w^n / n!, no cancellation
      for (int n = 2; n < 40; ++n) S -= (n - 1) * (term *= w / n);
      w -= (S + delta) / (-w * std::exp(w));
    }
    worst = std::max(worst, rel(lanes::one_plus_w0_near_lane(delta), w));
  }
  EXPECT_LE(worst, 4.0 * kEps);
  EXPECT_EQ(lanes::one_plus_w0_near_lane(0.0), 0.0);   // the branch point itself
}

struct Cases {
  std::vector<double> F, H, Z1, fr;
  void add(double f, double h, double z1, double r) {
    F.push_back(f), H.push_back(h), Z1.push_back(z1), fr.push_back(r);
  }
  std::size_t size() const { return F.size(); }
};

// Both regimes, near and far from W's branch point, no arrest, and the places left to the
// scalar form (huge exponents, the regime boundary); log-uniform over wide ranges.
Cases wide_cases(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto lu = [&](double lo, double hi) { return std::pow(10.0, lo + (hi - lo) * u(rng)); };
  Cases c;
  for (std::size_t i = 0; i < n; ++i) {
    const double F = i % 50 == 0 ? 0.5 + 0.5 * u(rng) : lu(-0.3, 4.5);   // some F <= 1: no arrest
    const double fr = i % 20 == 0 ? 0.0 : lu(-3.0, 3.0);
    c.add(F, lu(-6.0, 3.0), lu(-3.0, 2.0), fr);
  }
  for (double fr = 0.0; fr < 3.0; fr += 0.125) c.add(3.0, 1.0, 0.4, fr);   // across the boundary
  const ScaledDrag d{3.0, 1.0, 0.4};
  const double ft = fr_transition(d);
  for (double f : {ft, std::nextafter(ft, 0.0), std::nextafter(ft, kInf)}) c.add(3.0, 1.0, 0.4, f);
  c.add(2.0, 400.0, 1.0, 1.0);        // 2 H Z1 = 800: e^{-x} below the lanes' exponent range
  c.add(1e4, 1e-6, 1e-3, 1e3);        // tiny H
  c.add(1.0 + 1e-9, 1e-3, 1.0, 10.0);  // F just above 1: H u1 / (F - 1) is huge
  return c;
}

TEST(DepthLanes, AgreeWithTheGuardedClosedForm) {
  // Bound 5e-15 relative: the lanes' functions are within 3 ulp, and the depth's formulas are the
  // guarded form's in the same order (worst seen over 2e6 such cases: 3.1e-15).
  const Cases c = wide_cases(200000, 21);
  double worst = 0.0;
  std::size_t compared = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const ScaledDrag d{c.F[i], c.H[i], c.Z1[i]};
    const double a = depth_scaled_lanes(d, c.fr[i]), b = depth_scaled(d, c.fr[i]);
    ASSERT_EQ(std::isinf(a), std::isinf(b)) << i;
    ASSERT_FALSE(std::isnan(a)) << i;
    if (std::isinf(b)) continue;
    worst = std::max(worst, std::fabs(a - b) / b);
    ++compared;
  }
  EXPECT_GT(compared, 150000u);   // most arrest (F <= 1 in about 7 %)
  EXPECT_LE(worst, 5e-15);
}

void expect_same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(bits(a[i]), bits(b[i])) << i;
}

std::vector<double> one_by_one(const Cases& c) {
  std::vector<double> z(c.size());
  for (std::size_t i = 0; i < c.size(); ++i)
    z[i] = depth_scaled_lanes(ScaledDrag{c.F[i], c.H[i], c.Z1[i]}, c.fr[i]);
  return z;
}

TEST(DepthLanes, AColumnGivesEachCaseItsOwnBits) {
  const Cases c = wide_cases(20000, 22);
  const std::vector<double> single = one_by_one(c);
  // Lengths that leave partial vectors, a partial block, and one case.
  for (std::size_t n : {std::size_t{1}, std::size_t{7}, std::size_t{33}, std::size_t{513},
                        std::size_t{1537}, c.size()}) {
    std::vector<double> z(n);
    depth_scaled_lanes(c.F.data(), c.H.data(), c.Z1.data(), c.fr.data(), z.data(), n);
    expect_same_bits(z, std::vector<double>(single.begin(), single.begin() + n));
  }
  // Whatever its neighbours: the same cases shuffled.
  std::vector<std::size_t> order(c.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937_64(5));
  Cases s;
  for (std::size_t i : order) s.add(c.F[i], c.H[i], c.Z1[i], c.fr[i]);
  std::vector<double> z(s.size()), want(s.size());
  depth_scaled_lanes(s.F.data(), s.H.data(), s.Z1.data(), s.fr.data(), z.data(), s.size());
  for (std::size_t k = 0; k < order.size(); ++k) want[k] = single[order[k]];
  expect_same_bits(z, want);
}

// The column loop of one instruction set over a block of cases, the scalar form's cases as
// depth_scaled_lanes completes them.
using Block = decltype(&lanes_base::depth_block);
std::vector<double> by_block(Block block, const Cases& c) {
  std::vector<DepthColumns> work(3);
  std::vector<double> z(c.size());
  unsigned short scalar[kDepthBlock + kDepthPad];
  for (std::size_t at = 0; at < c.size(); at += kDepthBlock) {
    const std::size_t m = std::min(kDepthBlock, c.size() - at);
    const std::size_t ns = block(c.F.data() + at, c.H.data() + at, c.Z1.data() + at,
                                 c.fr.data() + at, z.data() + at, m, scalar, work.data());
    for (std::size_t k = 0; k < ns; ++k) {
      const std::size_t i = at + scalar[k];
      z[i] = depth_scaled(ScaledDrag{c.F[i], c.H[i], c.Z1[i]}, c.fr[i]);
    }
  }
  return z;
}

TEST(DepthLanes, EveryInstructionSetGivesTheSameBits) {
  const Cases c = wide_cases(10000, 23);
  const std::vector<double> single = one_by_one(c);
  expect_same_bits(by_block(lanes_base::depth_block, c), single);
#if defined(REGOLITH_DEPTH_X86_LEVELS)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v3")) expect_same_bits(by_block(lanes_v3::depth_block, c), single);
  if (__builtin_cpu_supports("x86-64-v4")) expect_same_bits(by_block(lanes_v4::depth_block, c), single);
  if (!__builtin_cpu_supports("x86-64-v4")) GTEST_SKIP() << "no AVX-512 here: that loop untested";
#endif
}

TEST(DepthLanes, NoArrestIsInfinite) {
  const double F[] = {1.0, 0.5, 1.5}, H[] = {1.0, 1.0, 1.0}, Z1[] = {0.4, 0.4, 0.4}, fr[] = {1.0, 1.0, 1.0};
  double z[3];
  depth_scaled_lanes(F, H, Z1, fr, z, 3);
  EXPECT_EQ(z[0], kInf);
  EXPECT_EQ(z[1], kInf);
  EXPECT_TRUE(std::isfinite(z[2]));
}

}  // namespace
}  // namespace regolith::model
