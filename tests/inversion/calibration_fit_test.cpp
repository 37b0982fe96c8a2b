// Calibration fits: synthetic data from the paper's constants give them back, within intervals
// that cover the truth as often as they claim; alpha and eta follow (paper Sect. 4.1); the Table 1
// laws are fitted and ranked.
#include "regolith/inversion/calibration_fit.h"

#include <boost/math/distributions/students_t.hpp>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>

#include "regolith/model/eq12_closed_form.h"

namespace regolith::inversion {
namespace {

const model::FitConstants kPaper{4.07, 1.66, 0.4};   // Sunday et al. 2022, Sect. 3.1

std::vector<DepthPoint> synthetic(const model::FitConstants& c, int n, double sigma,
                                  std::mt19937_64& rng, double fr_lo = 3.0, double fr_hi = 10.0) {
  const model::ScaledDrag s{c.f0_prime_kg, c.h_prime_kg, c.z1_ratio};   // m = 1 kg
  std::uniform_real_distribution<double> fr(fr_lo, fr_hi);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<DepthPoint> d;
  for (int i = 0; i < n; ++i) {
    const double f = fr(rng);
    d.push_back({f, model::depth_scaled(s, f) + noise(rng)});
  }
  return d;
}

TEST(CalibrationFit, NoiseFreeDataGiveTheConstantsBack) {
  std::mt19937_64 rng(1);
  const auto d = synthetic(kPaper, 30, 0.0, rng);
  const LawFitResult f = fit_eq12(d, {});
  ASSERT_TRUE(f.converged) << f.note;
  // Noise free: the only error is the optimizer's stop and the numerical-difference Jacobian;
  // 1e-6 relative is far below any noise a user's data will carry.
  EXPECT_NEAR(f.values[0], 4.07, 4.07 * 1e-6);
  EXPECT_NEAR(f.values[1], 1.66, 1.66 * 1e-6);
  EXPECT_NEAR(f.values[2], 0.4, 0.4 * 1e-6);
  EXPECT_LT(f.residual_sigma, 1e-8);
}

// 95 % intervals (Student t with n - 3 degrees of freedom on the linearized covariance) over 400
// seeds. Acceptance: 3.5 binomial standard errors, sqrt(0.95 0.05 / 400) = 0.0109, so
// |coverage - 0.95| < 0.038; the seed is fixed, so the outcome is reproducible.
TEST(CalibrationFit, IntervalsCoverTheTruth) {
  constexpr int kSeeds = 400, kPoints = 40;
  constexpr double kSigma = 0.01;   // [D]: about 2 % of the regime II depths
  const boost::math::students_t t(kPoints - 3);
  const double q = boost::math::quantile(boost::math::complement(t, 0.025));
  const double truth[3] = {kPaper.f0_prime_kg, kPaper.h_prime_kg, kPaper.z1_ratio};
  int covered[3] = {0, 0, 0};
  std::mt19937_64 rng(20221);
  CalibrationOptions opt;
  opt.starts_per_axis = 1;   // one start (the centre of the bounds): the bounded data have one minimum
  double sigma_sum = 0.0;
  for (int s = 0; s < kSeeds; ++s) {
    const LawFitResult f = fit_eq12(synthetic(kPaper, kPoints, kSigma, rng), opt);
    ASSERT_TRUE(f.converged && f.covariance_ok) << "seed " << s;
    for (int i = 0; i < 3; ++i)
      covered[i] += std::fabs(f.values[i] - truth[i]) <= q * std::sqrt(f.covariance[i][i]);
    sigma_sum += f.residual_sigma;
  }
  for (int i = 0; i < 3; ++i) {
    const double c = double(covered[i]) / kSeeds;
    RecordProperty("coverage_" + std::to_string(i), std::to_string(c));
    EXPECT_NEAR(c, 0.95, 3.5 * std::sqrt(0.95 * 0.05 / kSeeds)) << "parameter " << i;
  }
  // The residual sigma estimates the noise: its mean over seeds within 5 % (its spread per seed
  // is about 1 / sqrt(2 (n - 3)) = 12 %, so 0.6 % over 400 seeds; 5 % also allows the small
  // downward bias of s for a nonlinear fit).
  EXPECT_NEAR(sigma_sum / kSeeds, kSigma, 0.05 * kSigma);
}

TEST(CalibrationFit, AlphaEtaOfThePaperFit) {
  LawFitResult f;
  f.values = {4.07, 1.66, 0.4};
  f.covariance = {{0.01, 0, 0}, {0, 0.0004, 0}, {0, 0, 0}};
  model::Projectile p{1.0, 0.1, std::nullopt, std::nullopt};
  const model::Material glass{22.0 * M_PI / 180.0, 1400.0};
  const auto s = derive_scaling(f, p, glass);
  // MODEL-NOTES: the fit gives alpha = 19.61 and eta = 3.737 (rounded to the digits printed).
  EXPECT_NEAR(s.value.alpha, 19.61, 0.005);
  EXPECT_NEAR(s.value.eta, 3.737, 0.0005);
  EXPECT_EQ(s.value.z1_ratio, 0.4);
  // Linear map: sigma_alpha / alpha = sigma_f / f'_o, sigma_eta / eta = sigma_h / h'.
  EXPECT_NEAR(std::sqrt(s.covariance[0][0]) / s.value.alpha, 0.1 / 4.07, 1e-12);
  EXPECT_NEAR(std::sqrt(s.covariance[1][1]) / s.value.eta, 0.02 / 1.66, 1e-12);
  EXPECT_EQ(s.covariance[0][1], 0.0);
}

TEST(CalibrationFit, RangeSelectionAndBadData) {
  std::mt19937_64 rng(3);
  auto d = synthetic(kPaper, 20, 0.0, rng, 0.0, 2.0);   // regime I and the transition only
  EXPECT_THROW(fit_eq12(d, {}), std::invalid_argument);   // none in 3:10
  CalibrationOptions wide;
  wide.fr_min = 0.0;
  wide.regime2_bound = false;
  const LawFitResult f = fit_eq12(d, wide);   // the full model fits regime I data too
  EXPECT_TRUE(f.converged);
  EXPECT_LT(f.residual_sigma, 1e-6);
  d.push_back({5.0, std::nan("")});
  EXPECT_THROW(select_points(d, wide), std::invalid_argument);
}

TEST(CalibrationFit, TableOneLawsRankedEq12DataPreferEq12OverFrictionOnlyLaws) {
  std::mt19937_64 rng(7);
  const auto d = synthetic(kPaper, 40, 0.005, rng);
  model::LawContext ctx{model::Projectile{1.0, 0.1, std::nullopt, std::nullopt},
                        model::Material{22.0 * M_PI / 180.0, 1400.0}, 9.81};
  std::vector<LawFitResult> fits = fit_table1_laws(d, {}, ctx);
  EXPECT_EQ(fits.size(), model::law_catalogue().size() - 1);   // all but sunday2022 itself
  fits.push_back(fit_eq12(d, {}));
  rank_by_aic(fits);
  std::vector<std::string> order;
  for (const auto& f : fits) order.push_back(f.law);
  const auto pos = [&](const std::string& n) { return std::find(order.begin(), order.end(), n) - order.begin(); };
  // The generating law beats the laws without inertial drag (their depth grows like Fr, not
  // ln Fr^2) by far; it may tie with laws of the same f + h v^2 family.
  EXPECT_LT(pos("sunday2022"), pos("lohse2004"));
  EXPECT_LT(pos("sunday2022"), pos("kang2018"));
  EXPECT_LT(pos("sunday2022"), pos("de_bruyn_walsh2004"));
  for (const auto& f : fits) {
    if (!f.converged) continue;
    EXPECT_TRUE(std::isfinite(f.aic) && std::isfinite(f.bic)) << f.law;
    EXPECT_EQ(f.values.size(), f.names.size()) << f.law;
  }
}

TEST(CalibrationFit, ClarkBehringerDataRecoverTheirConstants) {
  // Constant friction and constant inertial drag (Table 1 row 5) at its default constants.
  model::LawContext ctx{model::Projectile{1.0, 0.1, std::nullopt, std::nullopt}, std::nullopt, 9.81};
  const auto law = model::make_law("clark_behringer2013", {{"f0_prime", 3.0}, {"h", 12.0}}, ctx);
  std::vector<DepthPoint> d;
  for (int i = 0; i < 15; ++i) {
    const double fr = 3.0 + 0.5 * i;
    d.push_back({fr, *law->closed_form_depth_m(fr * std::sqrt(9.81 * 0.1)) / 0.1});
  }
  const auto fits = fit_table1_laws(d, {}, ctx);
  for (const auto& f : fits) {
    if (f.law != "clark_behringer2013") continue;
    ASSERT_TRUE(f.converged);
    // Noise free: optimizer stop only.
    EXPECT_NEAR(f.values[0], 3.0, 3e-6);
    EXPECT_NEAR(f.values[1], 12.0, 12e-6);
  }
}

}  // namespace
}  // namespace regolith::inversion
