#include "regolith/inversion/joint_model.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "regolith/inversion/adaptive_grid.h"
#include "regolith/inversion/site_grid.h"
#include "regolith/model/eq12_closed_form.h"
#include "regolith/model/eq12_duration.h"

namespace regolith::inversion {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The paper's 1 kg, 10 cm sphere at Phobos gravity (Table 2), on a 1400 kg/m^3 bed.
SiteProblem phobos_site(double depth_m, double depth_sigma_m) {
  SiteProblem p;
  p.solve_for = FreeSet::friction_angle;
  p.bulk_density_kgpm3 = {1400.0, 0.0};
  p.gravity_mps2 = {0.0057, 0.0};
  Impact im;
  im.mass_kg = {1.0, 0.0};
  im.diameter_m = {0.1, 0.0};
  im.velocity_mps = {0.1, 0.0};
  im.obs.depth_m = depth_m;
  im.obs.depth_sigma_m = depth_sigma_m;
  p.impacts.push_back(im);
  return p;
}

Problem grid_problem(const SiteProblem& s) {
  Problem p;
  p.target = Target::friction_angle;
  p.known.projectile.mass_kg = s.impacts[0].mass_kg.value;
  p.known.projectile.diameter_m = s.impacts[0].diameter_m.value;
  p.known.gravity_mps2 = s.gravity_mps2.value;
  p.known.froude = model::froude_number(s.impacts[0].velocity_mps.value, s.gravity_mps2.value,
                                        s.impacts[0].diameter_m.value);
  p.known.property = s.bulk_density_kgpm3.value;
  p.obs = s.impacts[0].obs;
  p.prior = s.friction_angle_prior;
  return p;
}

TEST(JointModel, CoordinatesNameEveryNuisance) {
  SiteProblem s = phobos_site(0.07, 0.005);
  s.bulk_density_kgpm3.sigma = 100.0;
  s.gravity_mps2.sigma = 1e-4;
  s.constants.covariance[0][0] = 1.0;
  s.constants.covariance[1][1] = 0.04;
  s.constants.covariance[0][1] = s.constants.covariance[1][0] = 0.1;
  s.impacts[0].velocity_mps.sigma = 0.005;
  s.impacts.push_back(s.impacts[0]);
  s.impacts[1].mass_kg.sigma = 0.01;
  const JointModel m(s);
  std::vector<std::string> names;
  for (const auto& c : m.coordinates()) names.push_back(c.name);
  const std::vector<std::string> expected = {"friction_angle_deg", "u_bulk_density", "u_gravity",
                                             "u_alpha",           "u_eta",          "u_velocity[0]",
                                             "u_velocity[1]",     "u_mass[1]"};
  EXPECT_EQ(names, expected);
  EXPECT_EQ(m.free_dimension(), 1);
  // One residual per nuisance plus one depth per impact.
  EXPECT_EQ(m.residual_count(), 7 + 2);
}

TEST(JointModel, ExactInputsMatchTheGridLikelihood) {
  // With every nuisance exact, the joint log likelihood is the grid's, up to the Gaussian
  // normalization the grid includes: two independent code paths over the same closed forms.
  const SiteProblem s = phobos_site(0.07, 0.005);
  const JointModel m(s);
  const Problem g = grid_problem(s);
  const Likelihood like(g, 1, 1);
  for (double phi : {12.0, 20.0, 25.0, 33.0, 55.0}) {
    const double lj = m.log_likelihood(&phi);
    const double lg = like.log_likelihood(phi) - like.log_normalization();
    // Same arithmetic in a different order: agreement to a few ulps of the chi^2 term.
    EXPECT_NEAR(lj, lg, 1e-12 * (1.0 + std::abs(lg))) << phi;
  }
}

TEST(JointModel, NuisanceShiftsTheForwardModelByItsSigma) {
  SiteProblem s = phobos_site(0.07, 0.005);
  s.impacts[0].velocity_mps.sigma = 0.01;
  const JointModel m(s);
  const double at_mean[2] = {22.0, 0.0};
  const double faster[2] = {22.0, 1.0};
  SiteProblem fast = phobos_site(0.07, 0.005);
  fast.impacts[0].velocity_mps.value = 0.11;
  const JointModel exact_fast(fast);
  const double phi = 22.0;
  EXPECT_DOUBLE_EQ(m.forward(faster, 0).depth_m, exact_fast.forward(&phi, 0).depth_m);
  EXPECT_LT(m.forward(at_mean, 0).depth_m, m.forward(faster, 0).depth_m);
  // The nuisance's prior term is in the density and not in the likelihood.
  EXPECT_NEAR(m.log_density(faster) - m.log_likelihood(faster), -0.5, 1e-15);
}

TEST(JointModel, CorrelatedConstantsFollowTheirCholeskyFactor) {
  SiteProblem s = phobos_site(0.07, 0.005);
  s.constants.covariance[0][0] = 4.0;    // sigma_alpha = 2
  s.constants.covariance[1][1] = 0.25;   // sigma_eta = 0.5
  s.constants.covariance[0][1] = s.constants.covariance[1][0] = 0.6;   // rho = 0.6
  const JointModel m(s);
  // u = (1, 0): alpha moves by L00 = 2, eta by L10 = 0.6 / 2 = 0.3.
  const double th[3] = {22.0, 1.0, 0.0};
  SiteProblem shifted = phobos_site(0.07, 0.005);
  shifted.constants.value.alpha += 2.0;
  shifted.constants.value.eta += 0.3;
  const JointModel ref(shifted);
  const double phi = 22.0;
  EXPECT_NEAR(m.forward(th, 0).depth_m, ref.forward(&phi, 0).depth_m, 1e-15);
}

TEST(JointModel, ZeroDensityOutsidePriorAndWithoutArrest) {
  const JointModel m(phobos_site(0.07, 0.005));
  const double below = 9.0, above = 61.0;
  EXPECT_EQ(m.log_density(&below), -kInf);
  EXPECT_EQ(m.log_density(&above), -kInf);
  // A 1 kg, 10 cm sphere on a 100 kg/m^3 bed at 10 deg: f_o < m g, no arrest.
  SiteProblem light = phobos_site(0.07, 0.005);
  light.bulk_density_kgpm3.value = 100.0;
  light.friction_angle_prior = {1.0, 60.0};
  const JointModel ml(light);
  const double shallow = 1.5;
  EXPECT_EQ(ml.forward(&shallow, 0).depth_m, kInf);
  EXPECT_EQ(ml.log_density(&shallow), -kInf);
}

TEST(JointModel, RejectsANonPositiveDefiniteCovariance) {
  SiteProblem s = phobos_site(0.07, 0.005);
  s.constants.covariance[0][0] = 1.0;
  s.constants.covariance[1][1] = 1.0;
  s.constants.covariance[0][1] = s.constants.covariance[1][0] = 2.0;
  EXPECT_THROW(JointModel{s}, std::invalid_argument);
  s.impacts.clear();
  EXPECT_THROW(JointModel{s}, std::invalid_argument);
}


// Correlated observation errors (a trace's depth, duration and speed): the joint model's
// -|r|^2 / 2 is the log of the trivariate Gaussian of (depth, duration, speed) errors, e^T S^-1 e,
// with S built from the sigmas and correlations; the speed nuisance is the third axis, so the
// speed's variance is counted once. Checked at several points against a direct solve.
TEST(JointModel, CorrelatedObservationsAreOneTrivariateGaussian) {
  SiteProblem s = phobos_site(0.07, 0.002);
  Impact& im = s.impacts[0];
  im.velocity_mps = {0.1, 0.002};
  im.obs.duration_s = 2.3;
  im.obs.duration_sigma_s = 0.02;
  im.correlation = {0.5, 0.9, 0.6};
  const JointModel m(s);
  ASSERT_EQ(m.dimension(), 2);
  const double sd[3] = {0.002, 0.02, 0.002};
  const double rho[3][3] = {{1.0, 0.5, 0.9}, {0.5, 1.0, 0.6}, {0.9, 0.6, 1.0}};
  Eigen::Matrix3d S;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) S(a, b) = rho[a][b] * sd[a] * sd[b];
  for (double phi : {20.0, 25.0, 31.0})
    for (double u : {-1.5, 0.0, 0.7}) {
      const double th[2] = {phi, u};
      const auto f = m.forward(th, 0);
      // The observation errors: observed less the model at the true speed (v = 0.1 + 0.002 u).
      const Eigen::Vector3d e(0.07 - f.depth_m, 2.3 - f.duration_s, 0.1 - (0.1 + 0.002 * u));
      const double expected = -0.5 * e.dot(S.ldlt().solve(e));
      // 1e-9 relative: two exact algebraic routes to the same quadratic form.
      EXPECT_NEAR(m.log_density(th), expected, 1e-9 * std::abs(expected) + 1e-12) << phi << " " << u;
    }
}

TEST(JointModel, CorrelationsMustFormACorrelationMatrix) {
  SiteProblem s = phobos_site(0.07, 0.002);
  s.impacts[0].velocity_mps = {0.1, 0.002};
  s.impacts[0].obs.duration_s = 2.3;
  s.impacts[0].obs.duration_sigma_s = 0.02;
  s.impacts[0].correlation = {0.9, 0.9, -0.9};   // each inside (-1, 1), together impossible
  EXPECT_THROW(JointModel{s}, std::invalid_argument);
  s.impacts[0].correlation = {0.0, 1.0, 0.0};
  EXPECT_THROW(JointModel{s}, std::invalid_argument);
}

// The adaptive grid against the site grid where both apply (a speed nuisance that moves the depth
// by about one sigma, where the site grid's plain rule is accurate): quantiles to 2e-3 deg.
TEST(AdaptiveGrid, AgreesWithTheSiteGridWhereBothAreAccurate) {
  SiteProblem s = phobos_site(0.0649, 0.003);
  s.impacts[0].velocity_mps = {0.1, 0.002};
  s.impacts[0].correlation.depth_velocity = 0.5;
  const JointModel m(s);
  const SitePosterior a = adaptive_grid_posterior(m);
  SiteGridOptions o;
  o.nuisance_points = 40;   // plain Gauss-Hermite, well resolved
  const SitePosterior g = site_grid_posterior(m, o);
  const auto& pa = a.parameters[0];
  const auto& pg = g.parameters[0];
  // 2e-3 deg: two quadratures of one smooth integrand (both converge far below this).
  for (auto [x, y] : {std::pair{pa.median, pg.median}, {pa.ci68_lo, pg.ci68_lo}, {pa.ci68_hi, pg.ci68_hi},
                      {pa.ci95_lo, pg.ci95_lo}, {pa.ci95_hi, pg.ci95_hi}})
    EXPECT_NEAR(x, y, 2e-3);
}

// A precise depth and duration with a speed nuisance far wider in the likelihood than they allow
// (the trace's case): the plain rule sees a comb, the adaptive one recovers the noise-free truth
// inside its 68 % interval.
TEST(AdaptiveGrid, PreciseCorrelatedObservationsRecoverTheTruth) {
  const double phi = 27.0;
  SiteProblem s = phobos_site(0.07, 1e-5);
  Impact& im = s.impacts[0];
  im.velocity_mps = {0.1, 0.0003};
  const JointModel exact(s);
  const double th[2] = {phi, 0.0};
  const auto f = exact.forward(th, 0);
  im.obs.depth_m = f.depth_m;
  im.obs.depth_sigma_m = 2e-4 * f.depth_m;
  im.obs.duration_s = f.duration_s;
  im.obs.duration_sigma_s = 5e-4 * f.duration_s;
  im.correlation = {0.6, 0.9, 0.55};
  const SitePosterior p = adaptive_grid_posterior(JointModel(s));
  EXPECT_LT(p.parameters[0].ci68_lo, phi);
  EXPECT_GT(p.parameters[0].ci68_hi, phi);
  EXPECT_NEAR(p.parameters[0].median, phi, 0.5 * (p.parameters[0].ci68_hi - p.parameters[0].ci68_lo));
  ASSERT_TRUE(p.min_chi2.has_value());
  EXPECT_LT(*p.min_chi2, 1e-3);   // noise-free observations fit exactly
}

// The density curve is drawn only when asked for: without it the summary is the same to the bit
// and costs a fraction of the calls (each curve point takes about 11).
TEST(AdaptiveGrid, TheCurveIsOptionalAndChangesNothingElse) {
  SiteProblem s = phobos_site(0.0649, 0.003);
  s.impacts[0].velocity_mps = {0.1, 0.002};
  const JointModel m(s);
  const SitePosterior with = adaptive_grid_posterior(m);
  AdaptiveGridOptions none;
  none.grid.curve_points = 0;
  const SitePosterior without = adaptive_grid_posterior(m, none);
  EXPECT_EQ(with.curve.size(), 401u);
  EXPECT_TRUE(without.curve.empty());
  const auto& a = with.parameters[0];
  const auto& b = without.parameters[0];
  for (auto [x, y] : {std::pair{a.median, b.median}, {a.map, b.map}, {a.ci68_lo, b.ci68_lo},
                      {a.ci68_hi, b.ci68_hi}, {a.ci95_lo, b.ci95_lo}, {a.ci95_hi, b.ci95_hi}})
    EXPECT_EQ(x, y);
  EXPECT_EQ(with.caveats.flag_names(), without.caveats.flag_names());
  EXPECT_LT(2 * without.evaluations, with.evaluations);
}

}  // namespace
}  // namespace regolith::inversion
