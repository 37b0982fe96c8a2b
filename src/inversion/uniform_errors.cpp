#include "regolith/inversion/uniform_errors.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <boost/math/quadrature/gauss.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace regolith::inversion {

namespace {

constexpr double kLogSqrt2Pi = 0.91893853320467274178;   // log sqrt(2 pi)

// log Q(x), Q the standard normal's upper tail, without underflow far out (where erfc would
// reach 0 the asymptotic series' first terms are exact to rounding).
double log_upper_tail(double x) {
  if (x < 25.0) return std::log(0.5 * std::erfc(x / std::sqrt(2.0)));
  const double r = 1.0 / (x * x);
  return -0.5 * x * x - std::log(x) - kLogSqrt2Pi + std::log1p(-r + 3.0 * r * r);
}

// log(Phi(x2) - Phi(x1)) for x1 < x2, through the tail on the side where both lie (the difference
// of two values near 1 would cancel).
double log_normal_mass(double x1, double x2) {
  if (x1 >= 0.0) {
    const double l1 = log_upper_tail(x1), l2 = log_upper_tail(x2);
    return l1 + std::log1p(-std::exp(l2 - l1));
  }
  if (x2 <= 0.0) return log_normal_mass(-x2, -x1);
  return std::log1p(-std::exp(log_upper_tail(x2)) - std::exp(log_upper_tail(-x1)));
}

// log of the mean of exp(b d - m d^2 / 2) over d uniform on [-h, h].
double log_interval_mean(double b, double m, double h) {
  if (!(m * h * h > 1e-12)) {
    // The curvature is negligible over the interval: the mean of exp(b d), sinh(bh) / (bh).
    const double x = std::abs(b * h);
    if (x < 1e-8) return 0.0;
    return x + std::log1p(-std::exp(-2.0 * x)) - std::log(2.0 * x);
  }
  const double s = 1.0 / std::sqrt(m), mu = b / m;
  return 0.5 * b * mu + kLogSqrt2Pi + std::log(s / (2.0 * h)) +
         log_normal_mass((-h - mu) / s, (h - mu) / s);
}

}  // namespace

UniformErrorCorrection::UniformErrorCorrection(const std::vector<double>& full_covariance, int k,
                                               std::vector<UniformError> terms) {
  if (k < 1 || full_covariance.size() != static_cast<std::size_t>(k * k))
    throw std::invalid_argument("uniform errors: the covariance must be k x k");
  terms.erase(std::remove_if(terms.begin(), terms.end(),
                             [](const UniformError& t) {
                               return !(t.half_width > 0.0) ||
                                      std::all_of(t.coefficients.begin(), t.coefficients.end(),
                                                  [](double c) { return c == 0.0; });
                             }),
              terms.end());
  if (terms.size() > 2) throw std::invalid_argument("uniform errors: at most two terms");
  for (const UniformError& t : terms)
    if (t.coefficients.size() != static_cast<std::size_t>(k))
      throw std::invalid_argument("uniform errors: a term needs one coefficient per observation");
  if (terms.empty()) return;
  const int m = static_cast<int>(terms.size());
  Eigen::MatrixXd S(k, k), A(k, m);
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) S(i, j) = full_covariance[i * k + j];
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < k; ++i) A(i, j) = terms[j].coefficients[i];
  Eigen::MatrixXd Sg = S;
  for (int j = 0; j < m; ++j) {
    const double var = terms[j].half_width * terms[j].half_width / 3.0;
    Sg -= var * A.col(j) * A.col(j).transpose();
  }
  const Eigen::LLT<Eigen::MatrixXd> full(S), rest(Sg);
  if (full.info() != Eigen::Success || rest.info() != Eigen::Success) return;
  const Eigen::MatrixXd Lg = rest.matrixL(), L = full.matrixL();
  // A Gaussian rest with a direction a thousandth of its full sigma is as good as none: the
  // uniform terms would then carry all of it, which the caller's sigmas do not say.
  for (int i = 0; i < k; ++i)
    if (!(Lg(i, i) > 1e-3 * L(i, i))) return;
  const Eigen::MatrixXd Sg_inv = rest.solve(Eigen::MatrixXd::Identity(k, k));
  const Eigen::MatrixXd S_inv = full.solve(Eigen::MatrixXd::Identity(k, k));
  const Eigen::MatrixXd P = Sg_inv - S_inv;
  const Eigen::MatrixXd B = A.transpose() * Sg_inv;
  const Eigen::MatrixXd M = B * A;
  k_ = k;
  m_ = m;
  p_.assign(P.data(), P.data() + k * k);   // symmetric: the storage order does not matter
  bmat_.resize(static_cast<std::size_t>(m * k));
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < k; ++i) bmat_[j * k + i] = B(j, i);
  for (int a = 0; a < m; ++a)
    for (int c = 0; c < m; ++c) mm_[a][c] = M(a, c);
  for (int j = 0; j < m; ++j) h_[j] = terms[j].half_width;
  double log_det = 0.0;
  for (int i = 0; i < k; ++i) log_det += std::log(L(i, i)) - std::log(Lg(i, i));
  log_det_ratio_ = log_det;   // half the log-determinant difference: L's diagonals are square roots
}

double UniformErrorCorrection::log_box_mean(const double* b) const {
  if (m_ == 1) return log_interval_mean(b[0], mm_[0][0], h_[0]);
  // Two terms: the inner mean over d2 in closed form, the outer over d1 by Gauss-Legendre panels
  // no wider than twice the narrowest width the integrand can have in d1 (1 / sqrt(M11), d2
  // held fixed), over where its mass can lie: the conditional modes (b1 - M12 d2) / M11 for d2 in
  // its interval, widened by 10 of those widths.
  const double m11 = mm_[0][0], m12 = mm_[0][1], m22 = mm_[1][1], h1 = h_[0], h2 = h_[1];
  double lo = -h1, hi = h1;
  if (m11 * h1 * h1 > 1e-12) {
    const double w = 1.0 / std::sqrt(m11);
    const double c1 = (b[0] - m12 * h2) / m11, c2 = (b[0] + m12 * h2) / m11;
    const double clo = std::min(c1, c2) - 10.0 * w, chi = std::max(c1, c2) + 10.0 * w;
    lo = std::max(lo, clo);
    hi = std::min(hi, chi);
    if (!(lo < hi)) {
      // Every mode beyond an end: the mass hugs that end, falling off at the slope there.
      const bool below = chi < -h1;
      const double dist = below ? -h1 - chi + 10.0 * w : clo + 10.0 * w - h1;
      const double len = std::min(2.0 * h1, std::min(10.0 * w, 20.0 / (m11 * std::max(dist, w))));
      lo = below ? -h1 : h1 - len;
      hi = below ? -h1 + len : h1;
    }
  }
  using Rule = boost::math::quadrature::gauss<double, 8>;
  const double width = m11 * h1 * h1 > 1e-12 ? 2.0 / std::sqrt(m11) : hi - lo;
  const int panels = std::clamp(static_cast<int>(std::ceil((hi - lo) / width)), 1, 32);
  const double ph = (hi - lo) / panels;
  // log-sum-exp over every node: the integrand spans many orders of magnitude far out.
  double top = -std::numeric_limits<double>::infinity();
  double vals[32 * 8], logw[32 * 8];
  int n = 0;
  const auto& x = Rule::abscissa();
  const auto& wt = Rule::weights();
  for (int p = 0; p < panels; ++p) {
    const double mid = lo + (p + 0.5) * ph, half = 0.5 * ph;
    for (std::size_t q = 0; q < x.size(); ++q)
      for (int sgn : {1, -1}) {
        if (x[q] == 0.0 && sgn < 0) continue;
        const double d1 = mid + sgn * half * x[q];
        vals[n] = b[0] * d1 - 0.5 * m11 * d1 * d1 + log_interval_mean(b[1] - m12 * d1, m22, h2);
        logw[n] = std::log(wt[q] * half);
        top = std::max(top, vals[n] + logw[n]);
        ++n;
      }
  }
  if (!(top > -std::numeric_limits<double>::infinity())) return top;   // no mass at all: not NaN
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += std::exp(vals[i] + logw[i] - top);
  return top + std::log(sum) - std::log(2.0 * h1);
}

double UniformErrorCorrection::operator()(const double* e) const {
  if (m_ == 0) return 0.0;
  double quad = 0.0;
  for (int i = 0; i < k_; ++i)
    for (int j = 0; j < k_; ++j) quad += e[i] * p_[i * k_ + j] * e[j];
  double b[2] = {0.0, 0.0};
  for (int a = 0; a < m_; ++a)
    for (int i = 0; i < k_; ++i) b[a] += bmat_[a * k_ + i] * e[i];
  return -0.5 * quad + log_det_ratio_ + log_box_mean(b);
}

}  // namespace regolith::inversion
