#include "regolith/inversion/adaptive_grid.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <boost/math/distributions/chi_squared.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "regolith/inversion/log_sum_exp.h"
#include "regolith/inversion/posterior_1d.h"
#include "regolith/inversion/posterior_flags.h"
#include "regolith/model/parameters.h"

namespace regolith::inversion {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

// log of int phi(u) L(x | u) du over every nuisance u, at free parameter x, by a tensor
// Gauss-Hermite rule centred on the mode of exp(-|r|^2 / 2) in u and shaped by its Gauss-Newton
// Hessian. Also keeps the least |r|^2 met (the posterior predictive check).
class AdaptiveMarginal {
 public:
  AdaptiveMarginal(const JointModel& m, int points)
      : m_(m), d_(m.nuisance_dimension()), theta_(m.dimension(), 0.0), r_(m.residual_count()),
        rp_(m.residual_count()), rm_(m.residual_count()) {
    std::vector<double> x, w;
    gauss_hermite(points, x, w);
    nodes_.assign(1, std::vector<double>());
    logw_.assign(1, 0.0);
    for (int a = 0; a < d_; ++a) {
      std::vector<std::vector<double>> nn;
      std::vector<double> lw;
      for (std::size_t n = 0; n < nodes_.size(); ++n)
        for (int j = 0; j < points; ++j) {
          auto v = nodes_[n];
          v.push_back(x[j]);
          nn.push_back(std::move(v));
          lw.push_back(logw_[n] + std::log(w[j]) + x[j] * x[j]);   // exp(x^2) undoes the weight
        }
      nodes_ = std::move(nn);
      logw_ = std::move(lw);
    }
  }

  double least_chi2() const { return least_chi2_; }

  double operator()(double x) const {
    theta_[0] = x;
    // From the means, every time: the value is then a function of x alone, whatever the order
    // the quadrature asks in (a warm start would make it depend on the path).
    Eigen::VectorXd u = Eigen::VectorXd::Zero(d_);
    double c = chi2(u);
    if (c == kInf) {   // the centre is outside the physical range: try along each axis
      for (double s : {1.0, -1.0, 2.0, -2.0, 4.0, -4.0})
        for (int a = 0; a < d_ && c == kInf; ++a) {
          u.setZero();
          u[a] = s;
          c = chi2(u);
        }
      if (c == kInf) return -kInf;
    }
    // Levenberg-Marquardt on |r(u)|^2 (Gauss-Newton with damping).
    Eigen::MatrixXd J(r_.size(), d_);
    double lambda = 1e-6;
    bool have_j = false;   // J is the Jacobian at u
    for (int it = 0; it < 100; ++it) {
      if (!(have_j = jacobian(u, J))) break;
      const Eigen::Map<const Eigen::VectorXd> r(r_.data(), static_cast<Eigen::Index>(r_.size()));
      chi2(u);   // r_ at u again (the Jacobian overwrote it)
      const Eigen::VectorXd g = J.transpose() * r;
      const Eigen::MatrixXd H = J.transpose() * J;
      // At the mode already: the Gauss-Newton step would gain under 1e-6 in |r|^2 (the rule is
      // laid around the mode, so a mode off by 1e-3 sigma costs nothing).
      if (std::abs(g.dot(H.ldlt().solve(g))) < 1e-6) break;
      bool accepted = false;
      Eigen::VectorXd step;
      for (int k = 0; k < 40 && !accepted; ++k) {
        Eigen::MatrixXd A = H;
        A.diagonal().array() += lambda * (1.0 + H.diagonal().array());
        step = -A.ldlt().solve(g);
        const double cn = chi2(u + step);
        if (cn <= c) {
          u += step;
          have_j = false;
          c = cn;
          lambda = std::max(1e-12, lambda / 10.0);
          accepted = true;
        } else {
          lambda *= 10.0;
        }
      }
      // A mode to 1e-7 sigma: the rule below is laid around it, so this is ample.
      if (!accepted || step.norm() <= 1e-7 * (1.0 + u.norm())) break;
    }
    chi2(u);
    least_chi2_ = std::min(least_chi2_, c);
    // Scale: H^-1 = C C^T with C = L^-T, H = L L^T (Gauss-Newton Hessian at the mode).
    if (!have_j && !jacobian(u, J)) return log_integrand(u);   // no neighbourhood: the mode alone
    const Eigen::MatrixXd H = J.transpose() * J;
    const Eigen::LLT<Eigen::MatrixXd> llt(H);
    if (llt.info() != Eigen::Success) return log_integrand(u);
    const Eigen::MatrixXd L = llt.matrixL();
    const Eigen::MatrixXd C = L.transpose().triangularView<Eigen::Upper>().solve(
        Eigen::MatrixXd::Identity(d_, d_));
    double log_det_c = 0.0;
    for (int a = 0; a < d_; ++a) log_det_c -= std::log(L(a, a));
    LogSumExp sum;
    Eigen::VectorXd xj(d_);
    for (std::size_t n = 0; n < nodes_.size(); ++n) {
      for (int a = 0; a < d_; ++a) xj[a] = nodes_[n][a];
      const double lj = log_integrand(u + std::sqrt(2.0) * C * xj);
      if (lj == -kInf) continue;
      sum.add(logw_[n] + lj);
    }
    if (sum.empty()) return -kInf;
    // int (2 pi)^(-d/2) exp(-|r|^2 / 2) du, with du = 2^(d/2) |det C| dx.
    return sum.value() + 0.5 * d_ * std::log(2.0) + log_det_c - 0.5 * d_ * std::log(2.0 * kPi);
  }

 private:
  // |r|^2 at nuisances u (theta_[0] the free parameter); infinite where the posterior is zero.
  double chi2(const Eigen::VectorXd& u) const {
    for (int a = 0; a < d_; ++a) theta_[1 + a] = u[a];
    if (!m_.residuals(theta_.data(), r_.data())) return kInf;
    double s = 0.0;
    for (double v : r_) s += v * v;
    return std::isfinite(s) ? s : kInf;
  }
  // The log of the integrand itself: -|r|^2 / 2 and the exact likelihood's departure from the
  // Gaussian of the residuals (uniform errors); the mode and the rule's shape come from |r|^2
  // alone, a smooth approximation the rule then corrects.
  double log_integrand(const Eigen::VectorXd& u) const {
    for (int a = 0; a < d_; ++a) theta_[1 + a] = u[a];
    double correction = 0.0;
    if (!m_.residuals(theta_.data(), r_.data(), &correction)) return -kInf;
    double s = 0.0;
    for (double v : r_) s += v * v;
    return std::isfinite(s) && std::isfinite(correction) ? -0.5 * s + correction : -kInf;
  }
  // dr/du by central differences (one-sided at the edge of the physical range).
  bool jacobian(const Eigen::VectorXd& u, Eigen::MatrixXd& J) const {
    const double h = 1e-5;   // u in prior sigmas; the residuals are smooth on this scale
    for (int a = 0; a < d_; ++a) {
      Eigen::VectorXd up = u, dn = u;
      up[a] += h;
      dn[a] -= h;
      const bool okp = chi2(up) < kInf;
      if (okp) rp_ = r_;
      const bool okm = chi2(dn) < kInf;
      if (okm) rm_ = r_;
      if (!okp && !okm) return false;
      if (!okp || !okm) {
        if (chi2(u) == kInf) return false;
        const std::vector<double>& o = okp ? rp_ : rm_;
        for (std::size_t k = 0; k < r_.size(); ++k) J(k, a) = (okp ? o[k] - r_[k] : r_[k] - o[k]) / h;
      } else {
        for (std::size_t k = 0; k < r_.size(); ++k) J(k, a) = (rp_[k] - rm_[k]) / (2.0 * h);
      }
    }
    return true;
  }

  const JointModel& m_;
  int d_;
  mutable std::vector<double> theta_, r_, rp_, rm_;
  std::vector<std::vector<double>> nodes_;
  std::vector<double> logw_;
  mutable double least_chi2_ = kInf;
};

}  // namespace

std::string AdaptiveGridOptions::check() const {
  if (std::string bad = grid.check(); !bad.empty()) return bad;
  if (!(max_nuisances >= 0 && max_nuisances <= 3)) return "max_nuisances must lie in [0, 3]";
  for (int k = 0; k < 3; ++k)
    if (!(points[k] >= 1 && points[k] <= 64)) return "points must each lie in [1, 64]";
  return "";
}

SitePosterior adaptive_grid_posterior(const JointModel& m, const AdaptiveGridOptions& opt) {
  if (const std::string bad = opt.check(); !bad.empty())
    throw std::invalid_argument("adaptive grid options: " + bad);
  const SiteProblem& p = m.problem();
  if (m.free_dimension() != 1)
    throw std::invalid_argument("the adaptive grid takes one free parameter");
  const int d = m.nuisance_dimension();
  if (d > opt.max_nuisances)
    throw GridTooLarge("the adaptive grid takes at most " + std::to_string(opt.max_nuisances) +
                       " nuisances, the problem has " + std::to_string(d) + ": use --method mcmc");
  const bool phi = p.solve_for == FreeSet::friction_angle;
  const Prior prior = phi ? p.friction_angle_prior : p.bulk_density_prior;
  const std::string name = phi ? "friction_angle" : "bulk_density";
  const std::string unit = phi ? "deg" : "kg/m^3";

  SitePosterior post;
  post.solve_for = p.solve_for;
  const int points = d == 0 ? 1 : opt.points[std::min(d, 3) - 1];
  std::string desc;
  for (int k = m.free_dimension(); k < m.dimension(); ++k) {
    std::string n = m.coordinates()[k].name;
    if (n.rfind("u_", 0) == 0) n = n.substr(2);
    desc += (desc.empty() ? "" : " x ") + std::to_string(points) + " (" + n + ")";
  }
  post.nuisance = d == 0 ? "none" : "adaptive gauss-hermite " + desc + " points";
  const long evals_before = m.evaluations();

  // The mode of the marginal itself (the nominal one, nuisances at their means, can lie far off
  // when the observations are precise and correlated with a nuisance): the best of a 129-point
  // scan, refined by golden section between its neighbours, handed to the 1-D quadrature as its
  // hint, so that its own coarse pass cannot miss a peak narrower than its spacing.
  const AdaptiveMarginal marginal(m, points);
  double hint = 0.5 * (prior.lo + prior.hi), best = -kInf;
  for (int i = 0; i <= 128; ++i) {
    const double x = prior.lo + (prior.hi - prior.lo) * i / 128.0;
    const double l = marginal(x);
    if (l > best) {
      best = l;
      hint = x;
    }
  }
  if (best > -kInf) {
    const double step = (prior.hi - prior.lo) / 128.0;
    const double lo = std::max(prior.lo, hint - step), hi = std::min(prior.hi, hint + step);
    const double x = golden_section_max([&](double v) { return marginal(v); }, lo, hi, 1e-13);
    if (marginal(x) >= best) hint = x;
  }
  // Off the 1-D quadrature's own 65 coarse points (a duplicate there narrows its MAP bracket).
  const double spacing = (prior.hi - prior.lo) / 64.0;
  const double f = (hint - prior.lo) / spacing;
  if (std::abs(f - std::round(f)) < 1e-9) hint = std::min(prior.hi, hint + 1e-7 * spacing);
  auto ll = [&](double x) { return marginal(x); };
  const auto s = summarize_1d(ll, prior.lo, prior.hi, hint, opt.grid);
  if (!s)
    throw NoPosterior("no " + name + " in the prior range gives a finite likelihood (no arrest "
                      "everywhere)");
  post.parameters.push_back(parameter_summary(*s, name, unit, prior));
  flag_1d(*s, prior.lo, prior.hi, name, unit, post.caveats);
  if (opt.grid.curve_points > 0) post.curve = curve_1d(ll, *s, opt.grid.curve_points);

  // Reach at the nominal inputs: the prior's ends bound the depth (it falls as x rises).
  std::vector<double> lo_corner(m.dimension(), 0.0), hi_corner(m.dimension(), 0.0);
  lo_corner[0] = prior.lo;
  hi_corner[0] = prior.hi;
  flag_model_reach(m, p, lo_corner, hi_corner, /*record_reach=*/true, post);
  // Posterior predictive check: the least |r|^2 met over the quadrature (it visits the mode's
  // neighbourhood densely), with observables - 1 degrees of freedom.
  const int dof = observable_count(p) - 1;
  flag_inconsistency(dof >= 1 ? marginal.least_chi2() : 0.0, dof, post);
  post.evaluations = m.evaluations() - evals_before;
  return post;
}

}  // namespace regolith::inversion
