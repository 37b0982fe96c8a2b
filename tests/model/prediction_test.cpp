#include "regolith/model/prediction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace regolith::model {
namespace {

constexpr double kPi = 3.14159265358979323846;
const Projectile kSphere{1.0, 0.1, std::nullopt, std::nullopt};
const Material kGlassBeads{22.0 * kPi / 180.0, 1400.0};

double log_uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::exp(std::uniform_real_distribution<double>(std::log(lo), std::log(hi))(rng));
}

void expect_rel(double a, double b, double tol, const std::string& what) {
  if (std::isinf(b)) {
    EXPECT_TRUE(std::isinf(a)) << what;
    return;
  }
  EXPECT_LE(std::fabs(a - b), tol * std::fabs(b)) << what << ": " << a << " vs " << b;
}

TEST(Prediction, OdeAgreesWithClosedFormsAtDefaultTolerance) {
  // The target: the integrator agrees with the closed forms to 1e-9 at its default.
  std::mt19937_64 rng(99);
  PredictOptions ode;
  ode.method = Method::ode;
  for (int i = 0; i < 200; ++i) {
    Projectile p{log_uniform(rng, 0.1, 100.0), log_uniform(rng, 0.02, 1.0), std::nullopt, std::nullopt};
    Material m{std::uniform_real_distribution<double>(15.0, 50.0)(rng) * kPi / 180.0,
               std::uniform_real_distribution<double>(500.0, 2500.0)(rng)};
    const Eq12Drag d = physical_drag(p, m, log_uniform(rng, 1e-5, 10.0));
    const double fr = std::uniform_real_distribution<double>(0.0, 15.0)(rng);
    const Prediction c = predict_eq12(d, fr);
    if (c.regime == PredictedRegime::no_arrest) continue;
    const Prediction o = predict_eq12(d, fr, ode);
    const std::string tag = "case " + std::to_string(i) + " Fr " + std::to_string(fr);
    EXPECT_EQ(c.method, "closed");
    EXPECT_EQ(o.method, "ode");
    expect_rel(o.z_stop_m, c.z_stop_m, 1e-9, "z_stop " + tag);
    expect_rel(o.t_stop_s, c.t_stop_s, 1e-9, "t_stop " + tag);
    expect_rel(o.t_stop_vstar_s, c.t_stop_vstar_s, 1e-9, "t_stop_vstar " + tag);
    expect_rel(o.a_peak_mps2, c.a_peak_mps2, 1e-9, "a_peak " + tag);
    if (c.z_h_m > 0.0) expect_rel(o.z_h_m, c.z_h_m, 1e-9, "z_h " + tag);
  }
}

TEST(Prediction, FroudeScalingGivesSameScaledResultsAtEveryGravity) {
  const double fr = 3.0;
  const Prediction a = predict_eq12(physical_drag(kSphere, kGlassBeads, 9.81), fr);
  for (double g : {0.1, 0.001}) {
    const Prediction b = predict_eq12(physical_drag(kSphere, kGlassBeads, g), fr);
    EXPECT_NEAR(b.z_stop_over_d, a.z_stop_over_d, 1e-14 * a.z_stop_over_d);   // g cancels up to rounding
    EXPECT_NEAR(b.t_stop_scaled, a.t_stop_scaled, 1e-13 * a.t_stop_scaled);
    EXPECT_NEAR(b.a_peak_mps2 / g, a.a_peak_mps2 / 9.81, 1e-12 * a.a_peak_mps2 / 9.81);
  }
}

TEST(Prediction, NoArrestIsAResultWithInfiniteDepth) {
  // sqrt(rho_p / rho_g) >= 0.6 alpha tan(phi): a dense projectile on fluffy low-friction regolith.
  Projectile dense{100.0, 0.1, std::nullopt, std::nullopt};
  Material fluffy{2.0 * kPi / 180.0, 50.0};
  const Eq12Drag d = physical_drag(dense, fluffy, 1.0);
  for (Method m : {Method::closed, Method::ode}) {
    PredictOptions o;
    o.method = m;
    const Prediction p = predict_eq12(d, 2.0, o);
    EXPECT_EQ(p.regime, PredictedRegime::no_arrest);
    EXPECT_TRUE(std::isinf(p.z_stop_m));
    EXPECT_TRUE(std::isinf(p.t_stop_s));
    EXPECT_FALSE(p.caveats.warnings.empty());
  }
}

TEST(Prediction, TrajectoryEndsAtTheClosedFormStop) {
  const Eq12Drag d = physical_drag(kSphere, kGlassBeads, 0.006);
  const Prediction c = predict_eq12(d, 3.0);
  const Trajectory tr = trajectory_eq12(d, 3.0, 2000);
  ASSERT_EQ(tr.samples.size(), 2000u);
  EXPECT_EQ(tr.samples.front().t, 0.0);
  EXPECT_NEAR(tr.samples.back().t / c.t_stop_s, 1.0, 1e-9);   // ODE target
  EXPECT_NEAR(tr.samples.back().z / c.z_stop_m, 1.0, 1e-9);
  EXPECT_EQ(tr.samples.back().v, 0.0);
  for (std::size_t i = 1; i < tr.samples.size(); ++i) {
    EXPECT_GT(tr.samples[i].t, tr.samples[i - 1].t);
    EXPECT_GE(tr.samples[i].z, tr.samples[i - 1].z);
  }
  // Evenly spaced: the first step is t_stop / 1999.
  EXPECT_NEAR(tr.samples[1].t, c.t_stop_s / 1999.0, 1e-9 * c.t_stop_s);
}

TEST(Prediction, OdeConvergesAsToleranceTightens) {
  // Error against the closed form falls roughly like rtol (the step controller's promise):
  // each factor 100 on rtol buys at least a factor 20 in depth error.
  const Eq12Drag d = physical_drag(kSphere, kGlassBeads, 9.81);
  const double exact = predict_eq12(d, 5.0).z_stop_m;
  double previous = 1.0;
  for (double rtol : {1e-4, 1e-6, 1e-8}) {
    PredictOptions o;
    o.method = Method::ode;
    o.ode.rtol = rtol;
    o.ode.atol = rtol * 1e-3;
    const double err = std::fabs(predict_eq12(d, 5.0, o).z_stop_m / exact - 1.0);
    EXPECT_LT(err, previous / 20.0) << "rtol " << rtol;
    previous = err;
  }
}

TEST(Prediction, CalibrationWarningsAreWarningsNotErrors) {
  Projectile feather{0.1, 1.0, std::nullopt, std::nullopt};   // 0.19 kg/m^3
  const Prediction p = predict_eq12(physical_drag(feather, kGlassBeads, 9.81), 12.0);
  const auto w = calibration_warnings(feather, kGlassBeads, 12.0);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NE(w[0].find("Fr = 12 > 10"), std::string::npos);
  EXPECT_NE(w[1].find("projectile density"), std::string::npos);
  EXPECT_TRUE(std::isfinite(p.z_stop_m));
}

// Invalid options are refused where they are used, naming the field (the ODE's too).
TEST(Prediction, InvalidOptionsAreRefused) {
  const Eq12Drag d = physical_drag({1.0, 0.1, {}, {}}, {30.0 * kPi / 180.0, 1500.0}, 9.81);
  PredictOptions o;
  o.vstar_threshold = 1.0;
  EXPECT_THROW(predict_eq12(d, 1.0, o), std::invalid_argument);
  o = PredictOptions{};
  o.ode.rtol = 2.0;
  EXPECT_NE(o.check().find("ode: rtol"), std::string::npos);
  EXPECT_THROW(predict_eq12(d, 1.0, o), std::invalid_argument);
  EXPECT_NO_THROW(predict_eq12(d, 1.0, PredictOptions{}));
}

}  // namespace
}  // namespace regolith::model
