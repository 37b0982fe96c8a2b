// The whole forward model over a box far wider than the tested one: no NaN anywhere, a finite
// positive depth or no_arrest, and depth nondecreasing in Fr along lines of fixed parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "regolith/model/prediction.h"

namespace regolith::model {
namespace {

constexpr double kPi = 3.14159265358979323846;

double log_uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::exp(std::uniform_real_distribution<double>(std::log(lo), std::log(hi))(rng));
}

void expect_no_nan(const Prediction& p, int i) {
  for (double v : {p.froude, p.z_stop_m, p.t_stop_s, p.t_stop_vstar_s, p.z_stop_over_d,
                   p.t_stop_scaled, p.a_peak_mps2, p.z_h_m, *p.f_o_N, *p.h_kgpm, *p.z_1_m})
    ASSERT_FALSE(std::isnan(v)) << "case " << i;
  // A transition exists exactly when the impact can arrest.
  ASSERT_EQ(p.fr_transition.has_value(), p.regime != PredictedRegime::no_arrest) << "case " << i;
  if (p.fr_transition) {
    ASSERT_FALSE(std::isnan(*p.fr_transition)) << "case " << i;
  }
  if (p.regime == PredictedRegime::no_arrest) {
    EXPECT_TRUE(std::isinf(p.z_stop_m) && std::isinf(p.t_stop_s)) << i;
  } else {
    EXPECT_TRUE(std::isfinite(p.z_stop_m) && p.z_stop_m > 0.0) << "case " << i;
    EXPECT_TRUE(std::isfinite(p.t_stop_s) && p.t_stop_s > 0.0) << "case " << i;
    EXPECT_LE(p.t_stop_vstar_s, p.t_stop_s) << "case " << i;
    EXPECT_TRUE(std::isfinite(p.a_peak_mps2) && p.a_peak_mps2 >= 0.0) << "case " << i;
    EXPECT_TRUE(p.z_h_m >= 0.0 && p.z_h_m <= p.z_stop_m) << "case " << i;
  }
}

TEST(Eq12Robustness, WideBoxHasNoNaNAndDepthGrowsWithFroude) {
  // m 1e-3-1e4 kg, D 1e-3-10 m, g 1e-7-100 m/s^2, Fr 0-100, phi 1-89 deg, rho_g 10-1e4 kg/m^3.
  std::mt19937_64 rng(7);
  const int lines = 10000, points = 10;   // 1e5 cases
  int arrests = 0, no_arrests = 0;
  for (int i = 0; i < lines; ++i) {
    Projectile p{log_uniform(rng, 1e-3, 1e4), log_uniform(rng, 1e-3, 10.0), std::nullopt,
                 std::nullopt};
    Material m{std::uniform_real_distribution<double>(1.0, 89.0)(rng) * kPi / 180.0,
               log_uniform(rng, 10.0, 1e4)};
    const Eq12Drag d = physical_drag(p, m, log_uniform(rng, 1e-7, 100.0));
    double previous_depth = 0.0;
    for (int j = 0; j < points; ++j) {
      const double fr = 100.0 * j / (points - 1) * std::uniform_real_distribution<double>(0.9, 1.0)(rng);
      const Prediction pr = predict_eq12(d, fr);
      expect_no_nan(pr, i * points + j);
      if (pr.regime == PredictedRegime::no_arrest) {
        ++no_arrests;
        continue;
      }
      ++arrests;
      EXPECT_GE(pr.z_stop_m, previous_depth * (1.0 - 1e-14)) << "line " << i << " Fr " << fr;
      previous_depth = pr.z_stop_m;
    }
  }
  EXPECT_GT(arrests, 1000);     // the box must exercise both outcomes
  EXPECT_GT(no_arrests, 1000);
}

}  // namespace
}  // namespace regolith::model
