// The exact likelihood of observation errors that are a Gaussian plus uniform terms (a trace's
// onset and arrest), against brute-force quadrature of the convolution, and its use by the joint
// model.
#include "regolith/inversion/uniform_errors.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "regolith/inversion/adaptive_grid.h"
#include "regolith/inversion/joint_model.h"
#include "regolith/model/eq12_closed_form.h"
#include "regolith/model/eq12_duration.h"
#include "regolith/model/parameters.h"

namespace regolith::inversion {
namespace {

constexpr double kPi = 3.14159265358979323846;

double log_gauss(const Eigen::VectorXd& e, const Eigen::MatrixXd& S) {
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  const Eigen::MatrixXd L = llt.matrixL();
  double log_det = 0.0;
  for (int i = 0; i < S.rows(); ++i) log_det += 2.0 * std::log(L(i, i));
  return -0.5 * e.dot(llt.solve(e)) - 0.5 * log_det - 0.5 * S.rows() * std::log(2.0 * kPi);
}

// log of the mean of N(e - A d; S_g) over the uniform box, by the midpoint rule on n points a
// side (summed in the log: far out the terms underflow), less log N(e; S).
double midpoint(const Eigen::VectorXd& e, const Eigen::MatrixXd& S, const Eigen::MatrixXd& A,
                const std::vector<double>& h, int n) {
  Eigen::MatrixXd Sg = S;
  for (int j = 0; j < A.cols(); ++j) Sg -= h[j] * h[j] / 3.0 * A.col(j) * A.col(j).transpose();
  const Eigen::LLT<Eigen::MatrixXd> llt(Sg);
  const Eigen::MatrixXd L = llt.matrixL();
  double log_det = 0.0;
  for (int i = 0; i < S.rows(); ++i) log_det += 2.0 * std::log(L(i, i));
  const double norm = -0.5 * log_det - 0.5 * S.rows() * std::log(2.0 * kPi);
  const int n2 = A.cols() == 2 ? n : 1, k = static_cast<int>(S.rows());
  const Eigen::MatrixXd P = llt.solve(Eigen::MatrixXd::Identity(k, k));
  const Eigen::VectorXd a0 = A.col(0), a1 = A.cols() == 2 ? Eigen::VectorXd(A.col(1)) : Eigen::VectorXd::Zero(k);
  std::vector<double> logs;
  double top = -std::numeric_limits<double>::infinity();
  double r[3];
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n2; ++j) {
      const double d0 = -h[0] + (i + 0.5) * 2.0 * h[0] / n;
      const double d1 = n2 > 1 ? -h[1] + (j + 0.5) * 2.0 * h[1] / n : 0.0;
      for (int c = 0; c < k; ++c) r[c] = e[c] - a0[c] * d0 - a1[c] * d1;
      double q = 0.0;
      for (int a = 0; a < k; ++a)
        for (int b = 0; b < k; ++b) q += r[a] * P(a, b) * r[b];
      logs.push_back(-0.5 * q + norm);
      top = std::max(top, logs.back());
    }
  double sum = 0.0;
  for (double l : logs) sum += std::exp(l - top);
  return top + std::log(sum / (double(n) * n2)) - log_gauss(e, S);
}

// The midpoint rule at n and 2n points, extrapolated (Richardson: its error is second order, so
// (4 F(2n) - F(n)) / 3 cancels the leading term).
double brute_force(const Eigen::VectorXd& e, const Eigen::MatrixXd& S, const Eigen::MatrixXd& A,
                   const std::vector<double>& h, int n) {
  const double f1 = midpoint(e, S, A, h, n), f2 = midpoint(e, S, A, h, 2 * n);
  return std::log((4.0 * std::exp(f2 - f1) - 1.0) / 3.0) + f1;
}

std::vector<double> flat(const Eigen::MatrixXd& S) {
  std::vector<double> v;
  for (int i = 0; i < S.rows(); ++i)
    for (int j = 0; j < S.cols(); ++j) v.push_back(S(i, j));
  return v;
}

// A depth-duration-speed error with two uniform timing terms, shaped like a trace's: Gaussian
// sigmas, correlations, the onset's and the arrest's coefficients, `share` of the variance in
// the uniform terms along their directions.
struct Case {
  Eigen::MatrixXd S = Eigen::MatrixXd(3, 3), A = Eigen::MatrixXd(3, 2);
  std::vector<double> h{1e-4, 1e-4};
};

Case trace_like(double rest_scale) {
  Case c;
  c.A << -0.30, 0.05, -1.0, 0.4, 0.02, -3.0;   // per second of timing error
  const double sd[3] = {3e-5 * rest_scale, 6e-5 * rest_scale, 3e-4 * rest_scale};
  const double rho[3][3] = {{1.0, 0.3, 0.7}, {0.3, 1.0, 0.2}, {0.7, 0.2, 1.0}};
  Eigen::MatrixXd Sg(3, 3);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) Sg(a, b) = rho[a][b] * sd[a] * sd[b];
  c.S = Sg;
  for (int j = 0; j < 2; ++j) c.S += c.h[j] * c.h[j] / 3.0 * c.A.col(j) * c.A.col(j).transpose();
  return c;
}

// One uniform term on a two-component error: the closed form (erf) against 10,000 and 20,000
// midpoints extrapolated, at
// errors from the centre to 6 full sigmas out along and across the term. 1e-6 absolute in the
// log: the midpoint rule's error at this resolution is far below it.
TEST(UniformErrors, OneTermIsTheExactConvolution) {
  Eigen::MatrixXd S(2, 2);
  Eigen::MatrixXd A(2, 1);
  A << 1.0, 0.5;
  const std::vector<double> h{2.0};
  Eigen::MatrixXd Sg(2, 2);
  Sg << 0.5, 0.1, 0.1, 0.3;
  S = Sg + h[0] * h[0] / 3.0 * A * A.transpose();
  const UniformErrorCorrection c(flat(S), 2, {{h[0], {1.0, 0.5}}});
  ASSERT_TRUE(c.active());
  for (double s : {0.0, 0.5, 1.0, 2.0, 4.0, 6.0})
    for (const Eigen::Vector2d& dir : {Eigen::Vector2d(1.0, 0.5), Eigen::Vector2d(-0.5, 1.0), Eigen::Vector2d(1.0, -1.0)}) {
      const Eigen::VectorXd e = s * dir.normalized() * std::sqrt(S.trace() / 2.0);
      const double want = brute_force(e, S, A, h, 10000);
      EXPECT_NEAR(c(e.data()), want, 1e-6) << s << " " << dir.transpose();
    }
}

// Two terms on a three-component error: the panel rule against 500^2 and 1,000^2 midpoints
// extrapolated, with the uniform terms a small, an equal and a dominant share of the variance (a
// Gaussian rest a tenth of the uniform's scale, where the integrand is narrow inside the box), out
// to 4 full sigmas (a likelihood ratio of e^-130). 1e-5 absolute in the log: what is left of the
// extrapolated midpoint rule's error at this resolution (the rule's own is far below), and 1e-6
// of the log far out, where the brute force's grid resolves the narrow peak less well.
TEST(UniformErrors, TwoTermsAreTheExactConvolution) {
  for (double rest : {3.0, 1.0, 0.1}) {
    const Case k = trace_like(rest);
    const UniformErrorCorrection c(flat(k.S), 3,
                                   {{k.h[0], {k.A(0, 0), k.A(1, 0), k.A(2, 0)}},
                                    {k.h[1], {k.A(0, 1), k.A(1, 1), k.A(2, 1)}}});
    ASSERT_TRUE(c.active()) << rest;
    const Eigen::Vector3d sd(std::sqrt(k.S(0, 0)), std::sqrt(k.S(1, 1)), std::sqrt(k.S(2, 2)));
    for (double s : {0.0, 1.0, 2.5, 4.0})
      for (const Eigen::Vector3d& dir : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0.3, -1, 0.5),
                                        Eigen::Vector3d(-1, 1, 1)}) {
        const Eigen::VectorXd e = s * sd.cwiseProduct(dir.normalized());
        const double want = brute_force(e, k.S, k.A, k.h, 500);
        EXPECT_NEAR(c(e.data()), want, 1e-5 + 1e-6 * std::abs(want)) << "rest " << rest << " s " << s << " " << dir.transpose();
      }
  }
}

// The Gaussian of the full covariance is the limit of a vanishing interval: the correction tends
// to 0 (the uniform terms are then a thousandth of the sigma, their fourth cumulant 1e-12 of it).
TEST(UniformErrors, VanishesWithTheInterval) {
  Case k = trace_like(1.0);
  k.h = {1e-7, 1e-7};
  Eigen::MatrixXd S = k.S;
  const UniformErrorCorrection c(flat(S), 3, {{k.h[0], {k.A(0, 0), k.A(1, 0), k.A(2, 0)}},
                                              {k.h[1], {k.A(0, 1), k.A(1, 1), k.A(2, 1)}}});
  const Eigen::Vector3d e(5e-5, -4e-5, 2e-4);
  EXPECT_NEAR(c(e.data()), 0.0, 1e-9);
}

// A covariance smaller than its uniform terms' variance leaves no Gaussian rest: the correction
// is off (the full Gaussian stands), and never NaN far out where it is on.
TEST(UniformErrors, OffWithoutAGaussianRestAndFiniteFarOut) {
  Eigen::MatrixXd S(1, 1);
  S << 1.0;
  const UniformErrorCorrection none(flat(S), 1, {{2.0, {1.0}}});   // h^2 / 3 = 4/3 > 1
  EXPECT_FALSE(none.active());
  const double e0 = 3.0;
  EXPECT_EQ(none(&e0), 0.0);
  const Case k = trace_like(0.1);
  const UniformErrorCorrection c(flat(k.S), 3, {{k.h[0], {k.A(0, 0), k.A(1, 0), k.A(2, 0)}},
                                                {k.h[1], {k.A(0, 1), k.A(1, 1), k.A(2, 1)}}});
  for (double s : {10.0, 40.0, 300.0}) {
    const Eigen::Vector3d e = s * Eigen::Vector3d(std::sqrt(k.S(0, 0)), -std::sqrt(k.S(1, 1)), 0.0);
    EXPECT_TRUE(std::isfinite(c(e.data()))) << s;
  }
}

// The joint model's density with uniform errors on an impact is its Gaussian density plus the
// exact correction at the impact's errors (observed less model, the speed's -sigma u): the sign
// and order conventions checked against the brute-force convolution.
TEST(UniformErrors, TheJointModelsDensityIsTheConvolution) {
  SiteProblem s;
  s.solve_for = FreeSet::friction_angle;
  s.bulk_density_kgpm3 = {1400.0, 0.0};
  s.gravity_mps2 = {9.81, 0.0};
  Impact im;
  im.mass_kg = {1.0, 0.0};
  im.diameter_m = {0.1, 0.0};
  im.velocity_mps = {0.5, 0.005};
  {
    // Observations a sigma or so off the model at 30 deg and the nominal speed (its closed forms).
    const model::Material mat{30.0 * kPi / 180.0, 1400.0};
    const model::ScaledDrag d = model::scaled(model::physical_drag({1.0, 0.1, {}, {}}, mat, 9.81));
    const double fr = model::froude_number(0.5, 9.81, 0.1);
    im.obs.depth_m = model::depth_scaled(d, fr) * 0.1 + 1e-4;
    im.obs.duration_s = model::duration_vstar_scaled(d, fr) * std::sqrt(0.1 / 9.81) - 1.5e-4;
  }
  const Case k = trace_like(2.0);
  // The case's covariance scaled to this impact: depth 1e-4 m, duration 2e-4 s, speed 0.005.
  const double scale[3] = {1e-4 / std::sqrt(k.S(0, 0)), 2e-4 / std::sqrt(k.S(1, 1)), 0.005 / std::sqrt(k.S(2, 2))};
  Eigen::MatrixXd S = k.S, A = k.A;
  for (int a = 0; a < 3; ++a) {
    A.row(a) *= scale[a];
    for (int b = 0; b < 3; ++b) S(a, b) *= scale[a] * scale[b];
  }
  im.obs.depth_sigma_m = std::sqrt(S(0, 0));
  im.obs.duration_sigma_s = std::sqrt(S(1, 1));
  im.velocity_mps.sigma = std::sqrt(S(2, 2));
  im.correlation = {S(0, 1) / std::sqrt(S(0, 0) * S(1, 1)), S(0, 2) / std::sqrt(S(0, 0) * S(2, 2)),
                    S(1, 2) / std::sqrt(S(1, 1) * S(2, 2))};
  s.impacts.push_back(im);
  const JointModel gauss(s);
  s.impacts[0].uniform_errors = {{k.h[0], {A(0, 0), A(1, 0), A(2, 0)}}, {k.h[1], {A(0, 1), A(1, 1), A(2, 1)}}};
  const JointModel exact(s);
  for (double phi : {29.8, 30.0, 30.2})
    for (double u : {-1.0, 0.0, 1.5}) {
      const double th[2] = {phi, u};
      const auto f = exact.forward(th, 0);
      const Eigen::Vector3d e(im.obs.depth_m - f.depth_m, *im.obs.duration_s - f.duration_s, -im.velocity_mps.sigma * u);
      const double want = gauss.log_density(th) + brute_force(e, S, A, k.h, 300);
      // 1e-5 absolute in the log: the extrapolated brute force's error at 300^2 and 600^2 midpoints.
      ASSERT_TRUE(std::isfinite(want)) << phi << " " << u;
      EXPECT_NEAR(exact.log_density(th), want, 1e-5) << phi << " " << u;
      EXPECT_GT(std::abs(exact.log_density(th) - gauss.log_density(th)), 1e-3) << "the terms matter here";
    }
  // Least squares keeps the Gaussian of the sigmas: the residuals are the same.
  std::vector<double> r1(gauss.residual_count()), r2(exact.residual_count());
  const double th[2] = {30.0, 0.3};
  ASSERT_TRUE(gauss.residuals(th, r1.data()));
  ASSERT_TRUE(exact.residuals(th, r2.data()));
  EXPECT_EQ(r1, r2);
}

}  // namespace
}  // namespace regolith::inversion
