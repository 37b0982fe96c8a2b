// Closed forms against the independent 50-digit reference over the whole tested box
// (DESIGN.md "Numbers this project is held to").
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "model/reference_eq12.h"
#include "regolith/model/eq12_closed_form.h"
#include "regolith/model/eq12_duration.h"

namespace regolith::model {
namespace {

constexpr double kPi = 3.14159265358979323846;

double log_uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::exp(std::uniform_real_distribution<double>(std::log(lo), std::log(hi))(rng));
}

struct Case {
  ScaledDrag d;
  double fr;
};

// Physical path: m 0.1-100 kg, D 0.02-1 m, g 1e-5-10 m/s^2, Fr 0-15, phi 15-50 deg,
// rho_g 500-2500 kg/m^3, with whatever projectile density that implies.
Case physical_case(std::mt19937_64& rng) {
  Projectile p{log_uniform(rng, 0.1, 100.0), log_uniform(rng, 0.02, 1.0), std::nullopt, std::nullopt};
  Material m{std::uniform_real_distribution<double>(15.0, 50.0)(rng) * kPi / 180.0,
             std::uniform_real_distribution<double>(500.0, 2500.0)(rng)};
  const double g = log_uniform(rng, 1e-5, 10.0);
  const double fr = std::uniform_real_distribution<double>(0.0, 15.0)(rng);
  return {scaled(physical_drag(p, m, g)), fr};
}

// Fit path with h' from 1e-8 of the mass (where the printed forms cancel) to 10 times it.
Case fit_case(std::mt19937_64& rng) {
  const double m = log_uniform(rng, 0.1, 100.0);
  FitConstants c{m * log_uniform(rng, 1.05, 50.0), m * log_uniform(rng, 1e-8, 10.0),
                 std::uniform_real_distribution<double>(0.05, 1.0)(rng)};
  Projectile p{m, log_uniform(rng, 0.02, 1.0), std::nullopt, std::nullopt};
  const double fr = std::uniform_real_distribution<double>(0.0, 15.0)(rng);
  return {scaled(fit_drag(p, log_uniform(rng, 1e-5, 10.0), c)), fr};
}

void expect_accurate(const Case& c, int i) {
  const double z = depth_scaled(c.d, c.fr), z_ref = test::reference_depth(c.d, c.fr);
  if (std::isinf(z_ref)) {
    EXPECT_TRUE(std::isinf(z)) << i;
    return;
  }
  EXPECT_NEAR(z / z_ref, 1.0, 1e-12)   // the design target for depth against an independent reference
      << "case " << i << " F " << c.d.F << " H " << c.d.H << " Z1 " << c.d.Z1 << " Fr " << c.fr;
  const double t = duration_scaled(c.d, c.fr), t_ref = test::reference_duration(c.d, c.fr);
  EXPECT_NEAR(t / t_ref, 1.0, 1e-10)   // the design target for duration
      << "case " << i << " F " << c.d.F << " H " << c.d.H << " Z1 " << c.d.Z1 << " Fr " << c.fr;
  // The end of collision at v* (what the inversion's duration likelihood uses), held to the same
  // target: the paper's 1e-2, and 0.3, which moves the crossing from the end of the linear branch
  // into its middle or past Z1.
  for (const double vstar : {1e-2, 0.3}) {
    const double tv = duration_vstar_scaled(c.d, c.fr, vstar);
    const double tv_ref = test::reference_duration_vstar(c.d, c.fr, vstar);
    EXPECT_NEAR(tv / tv_ref, 1.0, 1e-10)   // the duration target
        << "case " << i << " v* " << vstar << " F " << c.d.F << " H " << c.d.H << " Fr " << c.fr;
  }
}

TEST(Eq12AccuracySweep, PhysicalPathOverTestedBox) {
  std::mt19937_64 rng(20221);
  for (int i = 0; i < 300; ++i) expect_accurate(physical_case(rng), i);
}

TEST(Eq12AccuracySweep, FitPathDownToTinyInertialDrag) {
  std::mt19937_64 rng(20222);
  for (int i = 0; i < 300; ++i) expect_accurate(fit_case(rng), i);
}

TEST(Eq12AccuracySweep, ExactlyAtRestAndAtTheEdgesOfTheBox) {
  std::mt19937_64 rng(20223);
  for (int i = 0; i < 100; ++i) {
    Case c = physical_case(rng);
    c.fr = (i % 2 == 0) ? 0.0 : 15.0;
    expect_accurate(c, i);
  }
}

// Slow contacts, Fr 1e-6 to 1e-2: u ~ Fr^2 + 2 z puts a near-singular point within Fr^2 / 2 of
// the surface, which a quadrature without the right substitution steps over (a 1e-4 error here).
TEST(Eq12AccuracySweep, SlowContactsDownToFroude1e6) {
  std::mt19937_64 rng(20224);
  for (int i = 0; i < 100; ++i) {
    Case c = (i % 2 == 0) ? physical_case(rng) : fit_case(rng);
    c.fr = log_uniform(rng, 1e-6, 1e-2);
    expect_accurate(c, i);
  }
}

}  // namespace
}  // namespace regolith::model
