// model::depth_fit_columns: the fit path's depth alone on columns gives the doubles that
// prepare_case and depth_prepared give case by case, and stops at an input out of range.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "regolith/model/predict_inputs.h"

namespace regolith::model {
namespace {

std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

struct FitCases {
  std::vector<double> m, D, g, v, fr, f0, h, z1;
  explicit FitCases(std::size_t n) {
    std::mt19937_64 rng(31);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (std::size_t i = 0; i < n; ++i) {
      m.push_back(std::pow(10.0, -1.0 + 3.0 * u(rng)));
      D.push_back(std::pow(10.0, -1.7 + 1.7 * u(rng)));
      g.push_back(std::pow(10.0, -5.0 + 6.0 * u(rng)));
      v.push_back(2.0 * u(rng));
      fr.push_back(i % 9 == 0 ? 0.0 : 15.0 * u(rng));
      f0.push_back(m.back() * (0.8 + 9.0 * u(rng)));   // below m: no arrest
      h.push_back(m.back() * (0.3 + 4.7 * u(rng)));
      z1.push_back(0.2 + 0.8 * u(rng));
    }
  }
  FitColumns columns(bool by_velocity) const {
    FitColumns c;
    c.mass = m.data(), c.diameter = D.data(), c.gravity = g.data();
    (by_velocity ? c.velocity : c.froude) = by_velocity ? v.data() : fr.data();
    c.f0_prime = f0.data(), c.h_prime = h.data(), c.z1_ratio = z1.data();
    return c;
  }
  // The same case through prepare_case and depth_prepared, as `regolith predict` runs it.
  std::pair<double, double> one(std::size_t i, bool by_velocity) const {
    PredictInput in;
    in.mass = m[i], in.diameter = D[i], in.gravity = g[i];
    (by_velocity ? in.velocity : in.froude) = by_velocity ? v[i] : fr[i];
    in.f0_prime = f0[i], in.h_prime = h[i], in.z1_ratio = z1[i];
    const PredictSetup setup;
    const PreparedCase pc = prepare_case(in, setup, FieldNamer{});
    return {depth_prepared(pc, setup), pc.froude};
  }
};

TEST(DepthFitColumns, TheSameDoublesAsCaseByCase) {
  const FitCases c(5000);
  for (bool by_velocity : {false, true}) {
    std::vector<double> z(5000), fr(5000);
    std::vector<unsigned char> beyond(5000);
    ASSERT_TRUE(depth_fit_columns(c.columns(by_velocity), 5000, z.data(), fr.data(), beyond.data()));
    std::size_t no_arrest = 0, warned = 0;
    for (std::size_t i = 0; i < 5000; ++i) {
      const auto [z1, fr1] = c.one(i, by_velocity);
      ASSERT_EQ(bits(z[i]), bits(z1)) << i;
      ASSERT_EQ(bits(fr[i]), bits(fr1)) << i;
      no_arrest += std::isinf(z[i]);
      const Projectile p{c.m[i], c.D[i], {}, {}};
      ASSERT_EQ(beyond[i] != 0, !calibration_warnings(p, std::nullopt, fr1).empty()) << i;
      warned += beyond[i];
    }
    EXPECT_GT(no_arrest, 0u);   // the cases reach no arrest too
    EXPECT_GT(warned, 0u);      // and the calibration's warnings (Fr > 10, the density)
    EXPECT_LT(warned, 5000u);
  }
}

TEST(DepthFitColumns, AnInputOutOfRangeStopsIt) {
  FitCases c(3000);
  c.D[2500] = -0.1;   // in the second chunk
  std::vector<double> z(3000);
  EXPECT_FALSE(depth_fit_columns(c.columns(false), 3000, z.data(), nullptr));
  FitCases d(10);
  d.fr[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(depth_fit_columns(d.columns(false), 10, z.data(), nullptr));
  EXPECT_THROW(d.one(3, false), util::InputError);   // where prepare_case names it
}

}  // namespace
}  // namespace regolith::model
