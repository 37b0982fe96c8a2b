// Least-squares calibration: see calibration_fit.h and docs/calibration.md.
//
// Every fit here runs in log parameters u = ln p (the constants are positive and span decades):
// an NLopt BOBYQA local search from each point of a log-spaced grid inside the bounds finds the
// local minima of the sum of squares (the Eq. 8 family has a long, curved valley in z'_1 and some
// Table 1 laws have several minima), Ceres polishes the best one with Levenberg-Marquardt and
// gives the covariance.
#include "regolith/inversion/calibration_fit.h"

#include <ceres/ceres.h>
#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>

#include "regolith/model/eq12_closed_form.h"

namespace regolith::inversion {

namespace {

constexpr double kHuge = 1e300;   // sum of squares of a parameter set the model cannot evaluate

// Residuals model - data at log parameters u; false when the model cannot be evaluated there.
using Residuals = std::function<bool(const double* u, double* r)>;

struct Problem {
  Residuals residuals;
  int n = 0;                      // residuals
  std::vector<double> lo, hi;     // bounds on u
};

double sum_of_squares(const Problem& p, const double* u, std::vector<double>& r) {
  r.resize(p.n);
  if (!p.residuals(u, r.data())) return kHuge;
  double s = 0.0;
  for (double x : r) s += x * x;
  return std::isfinite(s) ? s : kHuge;
}

struct NloptData {
  const Problem* problem;
  std::vector<double> r;
};

double nlopt_objective(unsigned k, const double* u, double* grad, void* data) {
  (void)k;
  (void)grad;   // BOBYQA is derivative-free
  auto* d = static_cast<NloptData*>(data);
  return sum_of_squares(*d->problem, u, d->r);
}

struct CeresFunctor {
  const Problem* problem;
  bool operator()(double const* const* u, double* r) const { return problem->residuals(u[0], r); }
};

struct CoreResult {
  std::vector<double> u;
  double ssr = kHuge;
  bool converged = false;
  bool covariance_ok = false;
  std::vector<std::vector<double>> covariance_u;   // unscaled (J^T J)^-1 in u
  int local_minima = 0;
  int starts = 0;
  bool polished = false;   // Ceres improved on the BOBYQA optimum
};

CoreResult least_squares(const Problem& pb, int starts_per_axis) {
  // Ceres reports a step it could not evaluate and a rank-deficient covariance through glog on
  // stderr; both are results here (converged, covariance_ok), so messages below FATAL are off.
  static const bool quiet = [] {
    FLAGS_minloglevel = google::GLOG_FATAL;
    return true;
  }();
  (void)quiet;
  const int k = static_cast<int>(pb.lo.size());
  CoreResult out;

  // 1. Multi-start: BOBYQA from each grid point (fractions (i + 1/2) / s of each axis).
  std::vector<std::vector<double>> minima;
  std::vector<double> minima_ssr;
  int total = 1;
  for (int a = 0; a < k; ++a) total *= starts_per_axis;
  out.starts = total;
  NloptData data{&pb, {}};
  for (int s = 0; s < total; ++s) {
    std::vector<double> u(k);
    int idx = s;
    for (int a = 0; a < k; ++a) {
      const double frac = (idx % starts_per_axis + 0.5) / starts_per_axis;
      idx /= starts_per_axis;
      u[a] = pb.lo[a] + frac * (pb.hi[a] - pb.lo[a]);
    }
    nlopt::opt opt(nlopt::LN_BOBYQA, k);
    opt.set_lower_bounds(pb.lo);
    opt.set_upper_bounds(pb.hi);
    opt.set_min_objective(nlopt_objective, &data);
    opt.set_xtol_rel(1e-8);   // the Ceres polish below takes it to full precision
    opt.set_maxeval(3000);
    double f = kHuge;
    try {
      opt.optimize(u, f);
    } catch (const std::exception&) {
      f = sum_of_squares(pb, u.data(), data.r);   // roundoff-limited stop: keep where it got
    }
    if (!(f < kHuge)) continue;
    // Distinct minima: 1e-3 apart in some ln p (0.1 %), the resolution of the BOBYQA stop.
    bool known = false;
    for (std::size_t m = 0; m < minima.size() && !known; ++m) {
      double d = 0.0;
      for (int a = 0; a < k; ++a) d = std::max(d, std::fabs(minima[m][a] - u[a]));
      if (d < 1e-3) {
        known = true;
        if (f < minima_ssr[m]) {
          minima[m] = u;
          minima_ssr[m] = f;
        }
      }
    }
    if (!known) {
      minima.push_back(u);
      minima_ssr.push_back(f);
    }
  }
  out.local_minima = static_cast<int>(minima.size());
  if (minima.empty()) return out;
  const std::size_t best =
      std::min_element(minima_ssr.begin(), minima_ssr.end()) - minima_ssr.begin();
  out.u = minima[best];

  // 2. Ceres polish with bounds, then the covariance of u.
  ceres::Problem problem;
  auto* cost = new ceres::DynamicNumericDiffCostFunction<CeresFunctor, ceres::CENTRAL>(
      new CeresFunctor{&pb});
  cost->AddParameterBlock(k);
  cost->SetNumResiduals(pb.n);
  problem.AddResidualBlock(cost, nullptr, out.u.data());
  for (int a = 0; a < k; ++a) {
    problem.SetParameterLowerBound(out.u.data(), a, pb.lo[a]);
    problem.SetParameterUpperBound(out.u.data(), a, pb.hi[a]);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 200;
  so.function_tolerance = 1e-15;
  so.parameter_tolerance = 1e-13;
  so.gradient_tolerance = 1e-16;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  const std::vector<double> bobyqa_u = out.u;
  ceres::Solve(so, &problem, &summary);
  out.ssr = sum_of_squares(pb, out.u.data(), data.r);
  // A polish that cannot evaluate its difference stencil (the optimum next to a no-arrest
  // boundary) leaves the BOBYQA optimum, which is a converged minimum in its own right.
  out.polished = summary.IsSolutionUsable() && out.ssr <= minima_ssr[best];
  if (!out.polished) {
    out.u = bobyqa_u;
    out.ssr = minima_ssr[best];
  }
  out.converged = true;

  // Ceres returns the unscaled (J^T J)^-1: the residuals carry no sigmas, so the caller scales
  // it by the residual variance s^2 = SSR / (n - k).
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> blocks{{out.u.data(), out.u.data()}};
  if (cov.Compute(blocks, &problem)) {
    std::vector<double> c(k * k);
    out.covariance_ok = cov.GetCovarianceBlock(out.u.data(), out.u.data(), c.data());
    out.covariance_u.assign(k, std::vector<double>(k, 0.0));
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j) out.covariance_u[i][j] = c[i * k + j];
    for (int i = 0; i < k && out.covariance_ok; ++i)
      for (int j = 0; j < k; ++j) out.covariance_ok = out.covariance_ok && std::isfinite(c[i * k + j]);
  }
  return out;
}

// Fills the parameter-space result from the core result: p = exp(u), Cov(p) = P Cov(u) P s^2.
void finish(LawFitResult& f, const CoreResult& c) {
  const int k = static_cast<int>(f.names.size());
  f.local_minima = c.local_minima;
  f.converged = c.converged && !c.u.empty();
  if (c.u.empty()) {
    f.note = "no parameter set inside the bounds reproduces the data (every start failed)";
    return;
  }
  f.values.resize(k);
  for (int a = 0; a < k; ++a) f.values[a] = std::exp(c.u[a]);
  f.ssr = c.ssr;
  const int n = f.points;
  const double s2 = n > k ? c.ssr / (n - k) : 0.0;
  f.residual_sigma = std::sqrt(s2);
  // Gaussian log-likelihood with the noise variance profiled out (constants common to every law
  // dropped); the floor keeps ln finite for an exact fit.
  const double mean_sq = std::max(c.ssr / n, 1e-300);
  f.aic = n * std::log(mean_sq) + 2.0 * k;
  f.bic = n * std::log(mean_sq) + k * std::log(static_cast<double>(n));
  f.covariance.assign(k, std::vector<double>(k, 0.0));
  f.covariance_ok = c.covariance_ok;
  if (c.covariance_ok)
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j)
        f.covariance[i][j] = f.values[i] * f.values[j] * c.covariance_u[i][j] * s2;
  f.method = "nlopt bobyqa multi-start (" + std::to_string(c.starts) + " starts, " +
             std::to_string(c.local_minima) + " distinct minima)" +
             (c.polished ? " + ceres levenberg-marquardt" : " (ceres polish not possible there)") +
             "; covariance (J^T J)^-1 s^2";
  if (!c.covariance_ok) f.note = "covariance undetermined (rank-deficient Jacobian at the optimum)";
}

}  // namespace

std::vector<DepthPoint> select_points(const std::vector<DepthPoint>& data,
                                      const CalibrationOptions& opt) {
  std::vector<DepthPoint> in;
  for (const auto& p : data) {
    if (!(std::isfinite(p.froude) && p.froude >= 0.0 && std::isfinite(p.depth_over_d) &&
          p.depth_over_d > 0.0))
      throw std::invalid_argument("a data point (Fr = " + model::message_number(p.froude) +
                                  ", z_stop/D = " + model::message_number(p.depth_over_d) +
                                  ") is not finite with Fr >= 0 and z_stop/D > 0");
    if (p.froude >= opt.fr_min && p.froude <= opt.fr_max) in.push_back(p);
  }
  if (in.size() < 4)
    throw std::invalid_argument(std::to_string(in.size()) + " points lie in the Froude range " +
                                model::message_number(opt.fr_min) + ":" +
                                model::message_number(opt.fr_max) +
                                "; at least 4 are needed for 3 constants and a residual");
  return in;
}

LawFitResult fit_eq12(const std::vector<DepthPoint>& data, const CalibrationOptions& opt) {
  const std::vector<DepthPoint> pts = select_points(data, opt);
  const double m = opt.mass_kg;
  Problem pb;
  pb.n = static_cast<int>(pts.size());
  pb.residuals = [&pts, m](const double* u, double* r) {
    const model::ScaledDrag s{std::exp(u[0]) / m, std::exp(u[1]) / m, std::exp(u[2])};
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double z = model::depth_scaled(s, pts[i].froude);
      if (!std::isfinite(z)) return false;   // no arrest: f'_o <= m
      r[i] = z - pts[i].depth_over_d;
    }
    return true;
  };
  // Bounds: f'_o just above m (below it nothing arrests) to 100 m; h' and z'_1 over wide decades.
  double z1_max = 10.0;
  if (opt.regime2_bound)
    for (const auto& p : pts) z1_max = std::min(z1_max, p.depth_over_d);
  pb.lo = {std::log(m * (1.0 + 1e-6)), std::log(m * 1e-3), std::log(1e-3)};
  pb.hi = {std::log(m * 100.0), std::log(m * 100.0), std::log(z1_max)};
  LawFitResult f;
  f.law = "sunday2022";
  f.names = {"f0_prime", "h_prime", "z1_ratio"};
  f.units = {"kg", "kg", "dimensionless"};
  f.points = pb.n;
  finish(f, least_squares(pb, opt.starts_per_axis));
  return f;
}

model::FitConstants fit_constants(const LawFitResult& eq12) {
  return {eq12.values.at(0), eq12.values.at(1), eq12.values.at(2)};
}

model::ScalingConstantsWithCovariance derive_scaling(const LawFitResult& eq12,
                                                     const model::Projectile& p,
                                                     const model::Material& m) {
  const double f0 = eq12.values.at(0), h = eq12.values.at(1), z1 = eq12.values.at(2);
  const double mu = std::tan(m.friction_angle_rad);
  const double A = p.area(), D = p.diameter_m;
  // f_o = f'_o g = alpha mu sqrt(rho_p rho_g) g A z'_1 D and h = h' / D = eta mu rho_g A.
  const double a = f0 / (mu * std::sqrt(p.density() * m.bulk_density_kgpm3) * A * z1 * D);
  const double e = h / (mu * m.bulk_density_kgpm3 * A * D);
  model::ScalingConstantsWithCovariance s;
  s.value = {a, e, z1};
  // Jacobian of (alpha, eta, z1') with respect to (f'_o, h', z'_1).
  const double J[3][3] = {{a / f0, 0.0, -a / z1}, {0.0, e / h, 0.0}, {0.0, 0.0, 1.0}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double c = 0.0;
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) c += J[i][k] * eq12.covariance.at(k).at(l) * J[j][l];
      s.covariance[i][j] = c;
    }
  s.source = "fit of " + std::to_string(eq12.points) + " points";
  return s;
}

namespace {
// A starting scale for a law parameter from its unit, for the projectile and gravity at hand.
double unit_scale(const std::string& unit, double m, double D, double g) {
  if (unit == "N/m") return m * g / D;
  if (unit == "N") return m * g;
  if (unit == "kg/s") return m * std::sqrt(g / D);
  if (unit == "kg/m") return m / D;
  if (unit == "m") return D;
  if (unit == "kg") return m;
  return 1.0;   // dimensionless
}
}  // namespace

std::vector<LawFitResult> fit_table1_laws(const std::vector<DepthPoint>& data,
                                          const CalibrationOptions& opt,
                                          const model::LawContext& ctx) {
  const std::vector<DepthPoint> pts = select_points(data, opt);
  const double m = ctx.projectile.mass_kg, D = ctx.projectile.diameter_m, g = ctx.gravity_mps2;
  std::vector<LawFitResult> out;
  for (const auto& info : model::law_catalogue()) {
    if (info.name == "sunday2022") continue;   // fit_eq12
    LawFitResult f;
    f.law = info.name;
    f.points = static_cast<int>(pts.size());
    for (const auto& prm : info.parameters) {
      f.names.push_back(prm.key);
      f.units.push_back(prm.unit);
    }
    const int k = static_cast<int>(f.names.size());
    if (info.needs_material && !ctx.material) {
      f.note = "needs the material (friction angle and bulk density)";
      out.push_back(f);
      continue;
    }
    auto build = [&](const double* u) -> std::unique_ptr<model::DragLaw> {
      std::map<std::string, double> params;
      for (int a = 0; a < k; ++a) params[f.names[a]] = std::exp(u[a]);
      try {
        return model::make_law(info.name, params, ctx);
      } catch (const std::invalid_argument&) {
        return nullptr;
      }
    };
    Problem pb;
    pb.n = f.points;
    for (int a = 0; a < k; ++a) {
      const double c = std::log(unit_scale(f.units[a], m, D, g));
      pb.lo.push_back(c - std::log(1e4));   // four decades either way of the natural scale
      pb.hi.push_back(c + std::log(1e4));
    }
    {
      std::vector<double> mid(k);
      for (int a = 0; a < k; ++a) mid[a] = 0.5 * (pb.lo[a] + pb.hi[a]);
      const auto law = build(mid.data());
      if (!law || !law->closed_form_depth_m(1.0)) {
        f.note = "no closed-form depth to fit";
        out.push_back(f);
        continue;
      }
    }
    pb.residuals = [&](const double* u, double* r) {
      const auto law = build(u);
      if (!law) return false;
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const auto z = law->closed_form_depth_m(pts[i].froude * std::sqrt(g * D));
        if (!z || !std::isfinite(*z)) return false;
        r[i] = *z / D - pts[i].depth_over_d;
      }
      return true;
    };
    finish(f, least_squares(pb, opt.starts_per_axis));
    out.push_back(f);
  }
  return out;
}

void rank_by_aic(std::vector<LawFitResult>& fits) {
  std::stable_sort(fits.begin(), fits.end(), [](const LawFitResult& a, const LawFitResult& b) {
    if (a.converged != b.converged) return a.converged;
    return a.aic < b.aic;
  });
}

}  // namespace regolith::inversion
