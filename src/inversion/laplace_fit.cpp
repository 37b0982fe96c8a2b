#include "regolith/inversion/laplace_fit.h"

#include <ceres/ceres.h>
#include <nlopt.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "regolith/inversion/site_grid.h"

namespace regolith::inversion {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kZ95 = 1.959963984540054;   // Phi^-1(0.975)

// JointModel::residuals as a Ceres cost with a central-difference Jacobian. Written here rather
// than with ceres::NumericDiffCostFunction so that a step that would leave the prior becomes a
// one-sided difference: the model is zero outside the prior, and a MAP on a bound is common.
class JointCost : public ceres::CostFunction {
 public:
  explicit JointCost(const JointModel& m) : m_(m) {
    set_num_residuals(m.residual_count());
    mutable_parameter_block_sizes()->push_back(m.dimension());
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* x = parameters[0];
    if (!m_.residuals(x, residuals)) return false;
    if (jacobians && jacobians[0]) return jacobian(x, residuals, jacobians[0]);
    return true;
  }
  // Row-major residual_count x dimension.
  bool jacobian(const double* x, const double* r0, double* jac) const {
    const int n = m_.dimension(), nr = m_.residual_count();
    std::vector<double> y(x, x + n), rp(nr), rm(nr);
    const auto& co = m_.coordinates();
    for (int k = 0; k < n; ++k) {
      const double width = std::isfinite(co[k].hi - co[k].lo) ? co[k].hi - co[k].lo : 1.0;
      // cbrt(eps) relative step balances truncation against rounding for a central difference.
      const double h = 6e-6 * std::max(std::abs(x[k]), 1e-3 * width);
      const bool up_ok = x[k] + h <= co[k].hi, down_ok = x[k] - h >= co[k].lo;
      bool okp = false, okm = false;
      if (up_ok) {
        y[k] = x[k] + h;
        okp = m_.residuals(y.data(), rp.data());
      }
      if (down_ok) {
        y[k] = x[k] - h;
        okm = m_.residuals(y.data(), rm.data());
      }
      y[k] = x[k];
      for (int i = 0; i < nr; ++i) {
        double d;
        if (okp && okm) d = (rp[i] - rm[i]) / (2.0 * h);
        else if (okp) d = (rp[i] - r0[i]) / h;
        else if (okm) d = (r0[i] - rm[i]) / h;
        else return false;
        jac[i * n + k] = d;
      }
    }
    return true;
  }

 private:
  const JointModel& m_;
};

double chi2_at(const JointModel& m, const double* x) {
  std::vector<double> r(m.residual_count());
  if (!m.residuals(x, r.data())) return kInf;
  double s = 0.0;
  for (double v : r) s += v * v;
  return s;
}

// The global start: DIRECT-L then BOBYQA on log(1 + chi^2) over the free parameters (nuisances at
// 0). The logarithm keeps the objective's range small when the posterior is a spike (chi^2 up to
// 1e18 a prior width away), which DIRECT's Lipschitz estimates need; a zero-density point gets a
// finite ceiling above any real value.
struct StartData {
  const JointModel* m;
  std::vector<double> x;
};
double start_objective(unsigned n, const double* v, double*, void* data) {
  auto* d = static_cast<StartData*>(data);
  for (unsigned k = 0; k < n; ++k) d->x[k] = v[k];
  const double c = chi2_at(*d->m, d->x.data());
  return std::isfinite(c) ? std::log1p(c) : 1e3;
}

std::vector<double> global_start(const JointModel& m, const LaplaceOptions& opt) {
  const int nf = m.free_dimension();
  const auto& co = m.coordinates();
  StartData data{&m, std::vector<double>(m.dimension(), 0.0)};
  std::vector<double> lo(nf), hi(nf), x(nf);
  for (int k = 0; k < nf; ++k) {
    lo[k] = co[k].lo;
    hi[k] = co[k].hi;
    x[k] = 0.5 * (lo[k] + hi[k]);
  }
  double best = 0.0;
  auto run = [&](nlopt::algorithm a, int evaluations) {
    nlopt::opt o(a, nf);
    o.set_lower_bounds(lo);
    o.set_upper_bounds(hi);
    o.set_min_objective(start_objective, &data);
    o.set_maxeval(evaluations);
    o.set_xtol_rel(1e-12);
    if (a == nlopt::LN_BOBYQA) {
      std::vector<double> step(nf);
      for (int k = 0; k < nf; ++k) step[k] = 1e-3 * (hi[k] - lo[k]);
      o.set_initial_step(step);
    }
    try {
      o.optimize(x, best);
    } catch (const nlopt::roundoff_limited&) {   // x holds the best point found: keep it
    } catch (const std::runtime_error&) {
    }
  };
  run(nlopt::GN_DIRECT_L, opt.global_evaluations * nf);
  run(nlopt::LN_BOBYQA, 400 * nf);
  std::vector<double> start(m.dimension(), 0.0);
  for (int k = 0; k < nf; ++k) start[k] = x[k];
  if (!std::isfinite(chi2_at(m, start.data())))
    throw NoPosterior("no point of the prior range has a positive posterior density");
  return start;
}

ceres::Solver::Options solver_options(const LaplaceOptions& opt) {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = opt.max_iterations;
  o.function_tolerance = 1e-15;
  o.gradient_tolerance = 1e-15;
  o.parameter_tolerance = 1e-14;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  return o;
}

// Minimizes chi^2 from x with the prior bounds on the free parameters and coordinates `fixed`
// held constant; returns the least chi^2 reached.
double fit(const JointModel& m, std::vector<double>& x, const LaplaceOptions& opt, int fixed,
           std::string* report) {
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  problem.AddResidualBlock(new JointCost(m), nullptr, x.data());
  for (int k = 0; k < m.free_dimension(); ++k) {
    problem.SetParameterLowerBound(x.data(), k, m.coordinates()[k].lo);
    problem.SetParameterUpperBound(x.data(), k, m.coordinates()[k].hi);
  }
  if (fixed >= 0) {
    if (m.dimension() == 1) return chi2_at(m, x.data());
    problem.SetManifold(x.data(), new ceres::SubsetManifold(m.dimension(), {fixed}));
  }
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(opt), &problem, &summary);
  if (report) *report = summary.BriefReport();
  return chi2_at(m, x.data());
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

}  // namespace

std::string LaplaceOptions::check() const {
  const LaplaceOptions& o = *this;
  if (o.global_evaluations < 10) return "global_evaluations must be >= 10";
  if (o.max_iterations < 1) return "max_iterations must be >= 1";
  if (!(o.rank_condition_limit > 1.0)) return "rank_condition_limit must be > 1";
  if (!(o.gaussian_tolerance > 0.0)) return "gaussian_tolerance must be > 0";
  return "";
}

LaplaceFit laplace_fit(const JointModel& m, const LaplaceOptions& opt) {
  const std::string bad = opt.check();
  if (!bad.empty()) throw std::invalid_argument("laplace options: " + bad);
  const long evaluations_before = m.evaluations();
  const int n = m.dimension(), nf = m.free_dimension(), nr = m.residual_count();
  const auto& co = m.coordinates();
  LaplaceFit out;
  out.map = global_start(m, opt);
  out.min_chi2 = fit(m, out.map, opt, -1, &out.solver_report);

  // J at the MAP, free columns scaled by the prior widths; eigenvalues of its normal matrix.
  std::vector<double> r(nr), jac(static_cast<std::size_t>(nr) * n);
  const JointCost cost(m);
  if (!m.residuals(out.map.data(), r.data()) || !cost.jacobian(out.map.data(), r.data(), jac.data()))
    throw NoPosterior("the posterior density is zero at the least-squares optimum");
  Eigen::MatrixXd j(nr, n);
  for (int i = 0; i < nr; ++i)
    for (int k = 0; k < n; ++k)
      j(i, k) = jac[static_cast<std::size_t>(i) * n + k] * (k < nf ? co[k].hi - co[k].lo : 1.0);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(j.transpose() * j);
  const Eigen::VectorXd ev = eig.eigenvalues();
  out.jtj_eigenvalues.assign(ev.data(), ev.data() + n);
  out.condition_number = ev(0) > 0.0 ? ev(n - 1) / ev(0) : kInf;
  out.rank_deficient = !(out.condition_number <= opt.rank_condition_limit);

  // Covariance of all coordinates by Ceres (dense SVD, which tolerates a singular J: the check
  // above is what says whether to believe it).
  out.covariance.assign(static_cast<std::size_t>(n) * n, 0.0);
  {
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    problem.AddResidualBlock(new JointCost(m), nullptr, out.map.data());
    ceres::Covariance::Options copt;
    copt.algorithm_type = ceres::DENSE_SVD;
    copt.null_space_rank = -1;
    ceres::Covariance cov(copt);
    const std::vector<std::pair<const double*, const double*>> blocks = {
        {out.map.data(), out.map.data()}};
    if (!cov.Compute(blocks, &problem) ||
        !cov.GetCovarianceBlock(out.map.data(), out.map.data(), out.covariance.data()))
      out.rank_deficient = true;
  }

  std::string nuisance = "none";
  if (m.nuisance_dimension() > 0) {
    nuisance = "maximized jointly:";
    for (int k = nf; k < n; ++k) nuisance += std::string(k > nf ? ", " : " ") + nuisance_name(m, k);
  }
  const bool angle_free = m.problem().solve_for != FreeSet::bulk_density;
  out.profile_drop.assign(nf, {kInf, kInf, kInf, kInf});
  for (int k = 0; k < nf; ++k) {
    Posterior p;
    p.target = (k == 0 && angle_free) ? Target::friction_angle : Target::bulk_density;
    p.method = "lsq";
    p.nuisance = nuisance;
    const double lo = co[k].lo, hi = co[k].hi, x0 = out.map[k];
    p.median = p.map = x0;
    const double var = out.covariance[static_cast<std::size_t>(k) * n + k];
    const double sd = var > 0.0 ? std::sqrt(var) : 0.0;
    out.sd.push_back(sd);
    const double tiny = 1e-9 * (hi - lo);
    if (x0 - lo <= tiny || hi - x0 <= tiny)
      p.caveats.raise(util::Flag::at_prior_bound,
               "the MAP is on the prior bound " + number(x0 - lo <= tiny ? lo : hi));
    if (out.rank_deficient) {
      p.caveats.raise(util::Flag::rank_deficient,
               "J^T J at the MAP has condition number " + number(out.condition_number) + " > " +
                   number(opt.rank_condition_limit) +
                   ": the data do not fix the free parameters jointly (a flat direction); the band "
                   "is the prior range");
      p.ci68_lo = p.ci95_lo = lo;
      p.ci68_hi = p.ci95_hi = hi;
      p.support_lo = lo;
      p.support_hi = hi;
      out.parameters.push_back(p);
      continue;
    }
    const double b95_lo = x0 - kZ95 * sd, b95_hi = x0 + kZ95 * sd;
    if (b95_lo < lo || b95_hi > hi)
      p.caveats.raise(util::Flag::at_prior_bound,
               "the Gaussian 95 % band [" + number(b95_lo) + ", " + number(b95_hi) +
                   "] crosses the prior bound " + number(b95_lo < lo ? lo : hi) + " (clipped)");
    p.ci68_lo = std::max(lo, x0 - sd);
    p.ci68_hi = std::min(hi, x0 + sd);
    p.ci95_lo = std::max(lo, b95_lo);
    p.ci95_hi = std::min(hi, b95_hi);
    p.support_lo = p.ci95_lo;
    p.support_hi = p.ci95_hi;
    // Judged on the unclipped band, the Gaussian's own 68 % interval.
    flag_interval(x0 - sd, x0 + sd, lo, hi, target_name(p.target), p.caveats);

    // Profile drops at -2, -1, +1, +2 sd, each started at the Gaussian's conditional mode.
    const double steps[4] = {-2.0, -1.0, 1.0, 2.0};
    bool off = false;
    std::string detail;
    for (int s = 0; s < 4; ++s) {
      const double xk = x0 + steps[s] * sd;
      if (xk < lo || xk > hi) continue;   // beyond the prior: at_prior_bound says so
      std::vector<double> y = out.map;
      for (int i = 0; i < n; ++i)
        y[i] += out.covariance[static_cast<std::size_t>(i) * n + k] / var * (xk - x0);
      y[k] = xk;
      for (int i = 0; i < nf; ++i) y[i] = std::clamp(y[i], co[i].lo, co[i].hi);
      if (!std::isfinite(chi2_at(m, y.data()))) {
        y = out.map;
        y[k] = xk;
      }
      const double c2 = fit(m, y, opt, k, nullptr);
      const double drop = 0.5 * (c2 - out.min_chi2);
      out.profile_drop[k][s] = drop;
      const double expected = 0.5 * steps[s] * steps[s];
      if (!(std::abs(drop / expected - 1.0) <= opt.gaussian_tolerance)) off = true;
      detail += (detail.empty() ? "" : ", ") + number(drop) + " at " + (steps[s] > 0 ? "+" : "") +
                number(steps[s]) + " sd";
    }
    if (off) {
      out.gaussian_band_unreliable = true;
      p.caveats.raise(util::Flag::gaussian_band_unreliable,
               "the profile log density drops by " + detail +
                   " where a Gaussian drops by 2, 0.5, 0.5, 2: the posterior is not near-Gaussian "
                   "and the Laplace band is not its credible interval");
    }
    out.parameters.push_back(p);
  }
  out.evaluations = m.evaluations() - evaluations_before;
  for (auto& p : out.parameters) p.evaluations = out.evaluations;
  return out;
}

}  // namespace regolith::inversion
