#include "regolith/inversion/grid_posterior.h"

#include "regolith/inversion/log_sum_exp.h"
#include "regolith/inversion/posterior_1d.h"


#include <algorithm>
#include <cmath>
#include <limits>

#include "regolith/inversion/quantiles.h"
#include "regolith/model/eq12_closed_form.h"
#include "regolith/model/eq12_duration.h"

namespace regolith::inversion {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxNuisancePoints = 64;
constexpr int kMaxPlainPoints = 24;   // beyond this, adaptive Gauss-Hermite on that nuisance
constexpr int kAdaptivePoints = 16;
// chi^2 with 1 degree of freedom exceeds this with probability 0.001.
constexpr double kChi2Dof1P001 = 10.827566170662733;

std::string num(double v) { return model::message_number(v); }

// The scaled Eq. 12 drag for a value x of the free parameter and a value k of the fixed one.
model::ScaledDrag drag_of(const Problem& p, double x, double k) {
  model::Material m;
  if (p.target == Target::friction_angle) {
    m.friction_angle_rad = x * kPi / 180.0;
    m.bulk_density_kgpm3 = k;
  } else {
    m.friction_angle_rad = k * kPi / 180.0;
    m.bulk_density_kgpm3 = x;
  }
  return model::scaled(model::physical_drag(p.known.projectile, m, p.known.gravity_mps2,
                                            p.known.constants));
}

double depth_at(const Problem& p, double x, double fr, double k) {
  return model::depth_scaled(drag_of(p, x, k), fr) * p.known.projectile.diameter_m;
}

double time_scale(const Problem& p) {
  return std::sqrt(p.known.projectile.diameter_m / p.known.gravity_mps2);
}

double duration_at(const Problem& p, double x, double fr, double k) {
  return model::duration_vstar_scaled(drag_of(p, x, k), fr) * time_scale(p);
}

bool property_valid(const Problem& p, double k) {
  if (p.target == Target::friction_angle) return k > 0.0;   // known bulk density
  return k > 0.0 && k < 90.0;                               // known friction angle
}

// Gaussian nuisance nodes (truncated to the physical range) with normalized log weights.
void nuisance_nodes(double mean, double sigma, int n, bool (*valid)(const Problem&, double),
                    const Problem& p, std::vector<double>& nodes, std::vector<double>& logw) {
  nodes.clear();
  logw.clear();
  if (!(sigma > 0.0) || n <= 1) {
    nodes.push_back(mean);
    logw.push_back(0.0);
    return;
  }
  std::vector<double> x, w;
  gauss_hermite(n, x, w);
  double total = 0.0;
  for (int i = 0; i < n; ++i) {
    const double v = mean + std::sqrt(2.0) * sigma * x[i];
    if (!valid(p, v)) continue;
    nodes.push_back(v);
    logw.push_back(w[i]);
    total += w[i];
  }
  for (double& lw : logw) lw = std::log(lw / total);
}

bool froude_valid(const Problem&, double fr) { return fr >= 0.0; }


// x where depth(x) = z (depth decreasing in x), within [lo, hi], by bisection.
template <class F>
double monotone_root(F&& depth, double lo, double hi, double z) {
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    if (depth(mid) > z) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

int points_for(double ratio) {
  // GH nodes near the centre are about pi / sqrt(n) standard deviations apart; the likelihood,
  // seen as a function of the nuisance, is about sigma_obs / (d obs / d nuisance) wide. Resolve it.
  if (!std::isfinite(ratio)) return kMaxNuisancePoints + 1;
  const double n = std::ceil(std::pow(kPi * ratio, 2.0)) + 6.0;
  return static_cast<int>(std::clamp(n, 8.0, double(kMaxNuisancePoints + 1)));
}

}  // namespace

const char* target_name(Target t) {
  return t == Target::friction_angle ? "friction-angle" : "bulk-density";
}
const char* target_unit(Target t) { return t == Target::friction_angle ? "deg" : "kg/m^3"; }

Prior default_prior(Target t) {
  return t == Target::friction_angle ? Prior{10.0, 60.0} : Prior{300.0, 3500.0};
}

void gauss_hermite(int n, std::vector<double>& x, std::vector<double>& w) {
  // Newton iteration on the orthonormal Hermite recurrence (Golub-Welsch would do as well).
  x.assign(n, 0.0);
  w.assign(n, 0.0);
  if (n == 1) {
    w[0] = std::sqrt(kPi);
    return;
  }
  const double pim4 = 0.7511255444649425;   // pi^(-1/4)
  const int m = (n + 1) / 2;
  double z = 0.0;
  for (int i = 0; i < m; ++i) {
    if (i == 0) z = std::sqrt(2.0 * n + 1) - 1.85575 * std::pow(2.0 * n + 1, -0.16667);
    else if (i == 1) z -= 1.14 * std::pow(double(n), 0.426) / z;
    else if (i == 2) z = 1.86 * z - 0.86 * x[0];
    else if (i == 3) z = 1.91 * z - 0.91 * x[1];
    else z = 2.0 * z - x[i - 2];
    double pp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p1 = pim4, p2 = 0.0;
      for (int j = 0; j < n; ++j) {
        const double p3 = p2;
        p2 = p1;
        p1 = z * std::sqrt(2.0 / (j + 1)) * p2 - std::sqrt(double(j) / (j + 1)) * p3;
      }
      pp = std::sqrt(2.0 * n) * p2;
      const double z1 = z;
      z = z1 - p1 / pp;
      if (std::abs(z - z1) <= 1e-15 * std::max(1.0, std::abs(z))) break;
    }
    x[i] = z;
    x[n - 1 - i] = -z;
    w[i] = w[n - 1 - i] = 2.0 / (pp * pp);
  }
  if (n % 2 == 1) x[m - 1] = 0.0;
}

Likelihood::Likelihood(const Problem& p, const NuisanceRule& rule)
    : p_(p), adaptive_(rule.adaptive) {
  const bool fr_adaptive = adaptive_ == NuisanceAxis::froude;
  const bool k_adaptive = adaptive_ == NuisanceAxis::property;
  nuisance_nodes(p.known.froude, fr_adaptive ? 0.0 : p.known.froude_sigma, rule.points_froude,
                 froude_valid, p, fr_nodes_, fr_weights_);
  nuisance_nodes(p.known.property, k_adaptive ? 0.0 : p.known.property_sigma,
                 rule.points_property, property_valid, p, k_nodes_, k_weights_);
  if (adaptive_ != NuisanceAxis::none) {
    gauss_hermite(fr_adaptive ? rule.points_froude : rule.points_property, agh_x_, agh_logw_);
    for (double& w : agh_logw_) w = std::log(w);
    const double m = fr_adaptive ? p.known.froude : p.known.property;
    const double sd = fr_adaptive ? p.known.froude_sigma : p.known.property_sigma;
    auto Phi = [](double t) { return 0.5 * std::erfc(-t / std::sqrt(2.0)); };
    double inside = 1.0;
    if (fr_adaptive || p.target == Target::friction_angle) inside = Phi(m / sd);   // speed, density > 0
    else inside = Phi((90.0 - m) / sd) - Phi(-m / sd);                           // angle in (0, 90)
    log_truncation_ = std::log(inside);
  }
  log_norm_ = -std::log(p.obs.depth_sigma_m * std::sqrt(2.0 * kPi));
  if (p.obs.duration_s) log_norm_ -= std::log(*p.obs.duration_sigma_s * std::sqrt(2.0 * kPi));
}

// log of int phi(u) L(x | nuisance = mean + sd u, other = outer) du by adaptive Gauss-Hermite:
// Gauss-Newton finds the mode u* of the integrand, its curvature the scale s*, and the nodes
// u* + sqrt(2) s* x_j integrate it. The integrand is close to a Gaussian of width s* there, however
// narrow (a depth sigma far below the nuisance's effect), where plain Gauss-Hermite needs
// hundreds of points.
double Likelihood::inner_log_integral(double x, double outer) const {
  const bool fr_axis = adaptive_ == NuisanceAxis::froude;
  const double mean = fr_axis ? p_.known.froude : p_.known.property;
  const double sd = fr_axis ? p_.known.froude_sigma : p_.known.property_sigma;
  const double D = p_.known.projectile.diameter_m;
  const double ts = time_scale(p_);
  const bool with_t = p_.obs.duration_s.has_value();
  const model::ScaledDrag fixed_drag = fr_axis ? drag_of(p_, x, outer) : model::ScaledDrag{};
  // Residuals (z - z_obs) / sigma_z and (t - t_obs) / sigma_t at standardized u; false when the
  // nuisance is outside its range or the impact does not arrest.
  int spent = 0;   // forward evaluations of the mode search, against kModeSearchBudget
  auto residuals = [&](double u, double& rz, double& rt) {
    ++spent;
    const double val = mean + sd * u;
    rt = 0.0;
    if (fr_axis ? !froude_valid(p_, val) : !property_valid(p_, val)) return false;
    const double fr = fr_axis ? val : outer;
    const model::ScaledDrag d = fr_axis ? fixed_drag : drag_of(p_, x, val);
    const double z = model::depth_scaled(d, fr) * D;
    if (!std::isfinite(z)) return false;
    rz = (z - p_.obs.depth_m) / p_.obs.depth_sigma_m;
    if (with_t) {
      const double t = model::duration_vstar_scaled(d, fr) * ts;
      if (!std::isfinite(t)) return false;
      rt = (t - *p_.obs.duration_s) / *p_.obs.duration_sigma_s;
    }
    return true;
  };
  auto h = [&](double u) {
    double rz, rt;
    if (!residuals(u, rz, rt)) return -kInf;
    return -0.5 * (u * u + rz * rz + rt * rt);
  };
  // Gauss-Newton gradient and (positive) Hessian of h at u, derivatives by central differences
  // (the closed forms are smooth on the nuisance's scale and exact to ~1e-12).
  auto gauss_newton = [&](double u, double& grad, double& hess) {
    const double del = 1e-5;
    double rz, rt, rzp, rtp, rzm, rtm;
    if (!residuals(u, rz, rt)) return false;
    const bool up = residuals(u + del, rzp, rtp), dn = residuals(u - del, rzm, rtm);
    double dz, dt;
    if (up && dn) {
      dz = (rzp - rzm) / (2 * del);
      dt = (rtp - rtm) / (2 * del);
    } else if (up) {
      dz = (rzp - rz) / del;
      dt = (rtp - rt) / del;
    } else if (dn) {
      dz = (rz - rzm) / del;
      dt = (rt - rtm) / del;
    } else {
      return false;
    }
    grad = -u - rz * dz - rt * dt;
    hess = 1.0 + dz * dz + dt * dt;
    return true;
  };
  double u = 0.0, hu = h(u);
  if (hu == -kInf) {
    for (double s : {-1.0, 1.0, -2.0, 2.0, -3.0, 3.0, -4.0, 4.0, -6.0, 6.0}) {
      if ((hu = h(s)) > -kInf) {
        u = s;
        break;
      }
    }
    if (hu == -kInf) return -kInf;
  }
  double scale = 1.0;
  bool capped = false;
  for (int it = 0; it < 60; ++it) {
    if (spent >= kModeSearchBudget) {
      capped = true;
      break;
    }
    double grad, hess;
    if (!gauss_newton(u, grad, hess)) break;
    scale = 1.0 / std::sqrt(hess);
    double step = std::clamp(grad / hess, -2.0, 2.0);
    if (std::abs(step) <= 1e-6 * scale) break;
    double un = u + step, hn = h(un);
    for (int bt = 0; bt < 40 && !(hn >= hu) && spent < kModeSearchBudget; ++bt) {
      step *= 0.5;
      un = u + step;
      hn = h(un);
    }
    if (!(hn >= hu)) {
      capped = spent >= kModeSearchBudget;   // stopped by the budget, not by convergence
      break;
    }
    u = un;
    hu = hn;
  }
  double grad, hess;
  if (gauss_newton(u, grad, hess)) {
    scale = 1.0 / std::sqrt(hess);
    // Stopped by the budget yet within a tenth of the integrand's width of its mode (|h'| /
    // sqrt(-h'') is that distance for a Gaussian): the rule laid there is as good as at the mode
    // (it integrates the shifted Gaussian's exp(c x) factor to rounding), so nothing is lost.
    if (capped && std::abs(grad) * scale < 0.1) capped = false;
  }
  ++searches_;
  if (capped) ++capped_searches_;
  LogSumExp sum;
  for (std::size_t j = 0; j < agh_x_.size(); ++j) {
    const double hj = h(u + std::sqrt(2.0) * scale * agh_x_[j]);
    if (hj == -kInf) continue;
    sum.add(agh_logw_[j] + agh_x_[j] * agh_x_[j] + hj);
  }
  if (sum.empty()) return -kInf;
  return sum.value() + std::log(std::sqrt(2.0) * scale) - 0.5 * std::log(2.0 * kPi) -
         log_truncation_;
}

double Likelihood::log_likelihood(double x) const {
  ++evaluations_;
  if (adaptive_ != NuisanceAxis::none) {
    const bool fr_axis = adaptive_ == NuisanceAxis::froude;
    const std::vector<double>& nodes = fr_axis ? k_nodes_ : fr_nodes_;
    const std::vector<double>& logw = fr_axis ? k_weights_ : fr_weights_;
    LogSumExp sum;
    const long capped_before = capped_searches_;
    for (std::size_t i = 0; i < nodes.size(); ++i) sum.add(logw[i] + inner_log_integral(x, nodes[i]));
    const double l = sum.empty() ? -kInf : sum.value() + log_norm_;
    if (capped_searches_ > capped_before) capped_call_values_.push_back(l);
    return l;
  }
  const double D = p_.known.projectile.diameter_m;
  const double ts = time_scale(p_);
  const bool with_t = p_.obs.duration_s.has_value();
  LogSumExp sum;
  for (std::size_t j = 0; j < k_nodes_.size(); ++j) {
    const model::ScaledDrag d = drag_of(p_, x, k_nodes_[j]);
    for (std::size_t i = 0; i < fr_nodes_.size(); ++i) {
      const double fr = fr_nodes_[i];
      const double z = model::depth_scaled(d, fr) * D;
      if (!std::isfinite(z)) continue;   // no arrest: zero likelihood for a finite depth
      const double rz = (z - p_.obs.depth_m) / p_.obs.depth_sigma_m;
      double chi2 = rz * rz;
      if (with_t) {
        const double t = model::duration_vstar_scaled(d, fr) * ts;
        if (!std::isfinite(t)) continue;
        const double rt = (t - *p_.obs.duration_s) / *p_.obs.duration_sigma_s;
        chi2 += rt * rt;
      }
      sum.add(k_weights_[j] + fr_weights_[i] - 0.5 * chi2);
    }
  }
  return sum.empty() ? -kInf : sum.value() + log_norm_;
}

std::vector<double> Likelihood::regime_breaks(double lo, double hi, int max_breaks) const {
  std::vector<double> out;
  if (adaptive_ != NuisanceAxis::none) return out;
  if (static_cast<long>(fr_nodes_.size()) * static_cast<long>(k_nodes_.size()) > max_breaks)
    return out;
  for (double k : k_nodes_)
    for (double fr : fr_nodes_) {
      // u(Z1) falls as the free parameter rises (more friction, or more drag); its sign change
      // is the transition, found by bisection to 2^-45 of the prior (1e-12 deg): a panel edge
      // needs no more, and every step costs a drag and a u(Z1) on a batch row's hot path.
      auto u1 = [&](double x) { return model::speed2_at_z1_scaled(drag_of(p_, x, k), fr); };
      double a = lo, b = hi;
      const double ua = u1(a), ub = u1(b);
      if (!(ua > 0.0) || !(ub <= 0.0)) continue;
      for (int it = 0; it < 45; ++it) {
        const double m = 0.5 * (a + b);
        if (m <= a || m >= b) break;
        if (u1(m) > 0.0) a = m;
        else b = m;
      }
      out.push_back(0.5 * (a + b));
    }
  std::sort(out.begin(), out.end());
  return out;
}

double Likelihood::depth_m(double x) const {
  return depth_at(p_, x, p_.known.froude, p_.known.property);
}

double Likelihood::duration_vstar_s(double x) const {
  return duration_at(p_, x, p_.known.froude, p_.known.property);
}

namespace {


// Posterior predictive check: the least total chi^2 over the free parameter and the nuisances,
//   chi^2(x, u) = r_z^2 + r_t^2 + sum u_i^2   (u: nuisances in standard deviations),
// by Levenberg-Marquardt from (x_start, 0). With n_obs observations it is chi^2 with n_obs - 1
// degrees of freedom (each nuisance brings its own prior term and its own parameter).
double profile_chi2(const Problem& p, double x_start) {
  const bool with_t = p.obs.duration_s.has_value();
  const bool fr_n = p.known.froude_sigma > 0.0, k_n = p.known.property_sigma > 0.0;
  const int n = 1 + (fr_n ? 1 : 0) + (k_n ? 1 : 0);
  auto chi2 = [&](const double* th) {
    const double x = th[0];
    if (!(x >= p.prior.lo && x <= p.prior.hi)) return kInf;
    int i = 1;
    const double uf = fr_n ? th[i++] : 0.0, uk = k_n ? th[i++] : 0.0;
    const double fr = p.known.froude + p.known.froude_sigma * uf;
    const double k = p.known.property + p.known.property_sigma * uk;
    if (!froude_valid(p, fr) || !property_valid(p, k)) return kInf;
    const model::ScaledDrag d = drag_of(p, x, k);
    const double z = model::depth_scaled(d, fr) * p.known.projectile.diameter_m;
    if (!std::isfinite(z)) return kInf;
    const double rz = (z - p.obs.depth_m) / p.obs.depth_sigma_m;
    double c = rz * rz + uf * uf + uk * uk;
    if (with_t) {
      const double t = model::duration_vstar_scaled(d, fr) * time_scale(p);
      if (!std::isfinite(t)) return kInf;
      const double rt = (t - *p.obs.duration_s) / *p.obs.duration_sigma_s;
      c += rt * rt;
    }
    return c;
  };
  double th[3] = {x_start, 0.0, 0.0};
  double c = chi2(th);
  if (!std::isfinite(c)) return c;
  const double W = p.prior.hi - p.prior.lo;
  double lambda = 1e-3;
  for (int it = 0; it < 100 && c > 0.0; ++it) {
    // Gradient and Hessian of chi^2 by central differences (n <= 3).
    double step[3], g[3], H[3][3];
    for (int a = 0; a < n; ++a) step[a] = a == 0 ? 1e-7 * W : 1e-4;
    auto at = [&](int a, double da, int b, double db) {
      double t[3] = {th[0], th[1], th[2]};
      t[a] += da;
      t[b] += db;
      return chi2(t);
    };
    bool ok = true;
    for (int a = 0; a < n && ok; ++a) {
      const double cp = at(a, step[a], a, 0.0), cm = at(a, -step[a], a, 0.0);
      if (!std::isfinite(cp) || !std::isfinite(cm)) ok = false;
      g[a] = (cp - cm) / (2 * step[a]);
      H[a][a] = (cp - 2 * c + cm) / (step[a] * step[a]);
      for (int b = 0; b < a && ok; ++b) {
        const double pp = at(a, step[a], b, step[b]), pm = at(a, step[a], b, -step[b]);
        const double mp = at(a, -step[a], b, step[b]), mm = at(a, -step[a], b, -step[b]);
        H[a][b] = H[b][a] = (pp - pm - mp + mm) / (4 * step[a] * step[b]);
      }
    }
    if (!ok) break;
    // Solve (H + lambda diag(H)) delta = -g by Gaussian elimination; accept if chi^2 falls.
    bool improved = false;
    for (int tries = 0; tries < 30 && !improved; ++tries) {
      double A[3][4];
      for (int a = 0; a < n; ++a) {
        for (int b = 0; b < n; ++b) A[a][b] = H[a][b] + (a == b ? lambda * std::abs(H[a][a]) + 1e-300 : 0.0);
        A[a][n] = -g[a];
      }
      for (int col = 0; col < n; ++col) {
        int piv = col;
        for (int r = col + 1; r < n; ++r)
          if (std::abs(A[r][col]) > std::abs(A[piv][col])) piv = r;
        for (int k2 = 0; k2 <= n; ++k2) std::swap(A[col][k2], A[piv][k2]);
        for (int r = col + 1; r < n; ++r) {
          const double f = A[r][col] / A[col][col];
          for (int k2 = col; k2 <= n; ++k2) A[r][k2] -= f * A[col][k2];
        }
      }
      double delta[3] = {0.0, 0.0, 0.0};
      for (int a = n - 1; a >= 0; --a) {
        double sum = A[a][n];
        for (int b = a + 1; b < n; ++b) sum -= A[a][b] * delta[b];
        delta[a] = sum / A[a][a];
      }
      double t[3] = {th[0] + delta[0], th[1] + delta[1], th[2] + delta[2]};
      t[0] = std::clamp(t[0], p.prior.lo, p.prior.hi);
      const double ct = chi2(t);
      if (std::isfinite(ct) && ct < c) {
        const double drop = c - ct;
        std::copy(t, t + 3, th);
        c = ct;
        lambda = std::max(lambda * 0.3, 1e-12);
        improved = true;
        if (drop < 1e-12 * (1.0 + c)) return c;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) break;
  }
  return c;
}

}  // namespace

std::string GridOptions::check() const {
  if (!(panels >= 1 && panels <= max_panels)) return "panels must lie in [1, max_panels]";
  if (!(max_panels <= 65536)) return "max_panels must be <= 65536";
  if (!(panel_tolerance > 0.0 && panel_tolerance < 1.0)) return "panel_tolerance must lie in (0, 1)";
  if (!(nuisance_points >= 0 && nuisance_points <= 64)) return "nuisance_points must lie in [0, 64]";
  if (!(tail_log_drop > 0.0 && std::isfinite(tail_log_drop)))
    return "tail_log_drop must be a finite number > 0";
  if (!(curve_points >= 0 && curve_points <= 1000000)) return "curve_points must lie in [0, 1e6]";
  return "";
}

Posterior grid_posterior(const Problem& p, const GridOptions& opt) {
  if (const std::string bad = opt.check(); !bad.empty())
    throw std::invalid_argument("grid options: " + bad);
  Posterior post;
  post.target = p.target;
  const double lo = p.prior.lo, hi = p.prior.hi;
  const std::string unit = target_unit(p.target);
  const std::string name = target_name(p.target);

  // Nominal forward model: reachable depths, no-arrest part of the prior, noise-free root.
  auto depth = [&](double x) { return depth_at(p, x, p.known.froude, p.known.property); };
  const double z_hi = depth(lo), z_lo = depth(hi);   // depth decreases with x
  post.reachable_depth_lo_m = z_lo;
  post.reachable_depth_hi_m = z_hi;
  auto arrests = [&](double x) { return drag_of(p, x, p.known.property).F > 1.0; };
  if (!arrests(hi) && !(p.known.property_sigma > 0.0) && !(p.known.froude_sigma > 0.0))
    throw NoPosterior("no " + name + " in the prior range " + num(lo) + ":" + num(hi) + " " +
                      unit + " stops the projectile (f_o <= m g everywhere: no arrest)");
  if (!arrests(lo)) {
    double a = lo, b = hi;   // F increases with x
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (a + b);
      if (mid <= a || mid >= b) break;
      if (arrests(mid)) b = mid;
      else a = mid;
    }
    post.caveats.raise(util::Flag::no_arrest_region, name + " below " + num(b) + " " + unit +
                            " predicts no arrest (f_o <= m g) at the nominal inputs");
  }
  const double zo = p.obs.depth_m, sz = p.obs.depth_sigma_m;
  if (zo + 3.0 * sz < z_lo || zo - 3.0 * sz > z_hi) {
    post.caveats.raise(util::Flag::observation_outside_model_range, "depth " + num(zo) + " m is more than 3 sigma outside the depths the prior range reaches, [" +
                            num(z_lo) + ", " + (std::isfinite(z_hi) ? num(z_hi) : "inf") +
                            "] m (nominal inputs)");
  }
  double x_root = zo >= z_hi ? lo : zo <= z_lo ? hi : monotone_root(depth, lo, hi, zo);

  // Nuisance quadrature, from how far each nuisance moves the observables at x_root (in
  // observation sigmas per nuisance sigma).
  auto ratio = [&](auto&& shift) {
    double r = 0.0;
    const double zm = shift(-1, false), zp = shift(+1, false);
    r = std::max(r, std::abs(zp - zm) / 2.0 / sz);
    if (p.obs.duration_s) {
      const double tm = shift(-1, true), tp = shift(+1, true);
      r = std::max(r, std::abs(tp - tm) / 2.0 / *p.obs.duration_sigma_s);
    }
    return std::isnan(r) ? kInf : r;
  };
  const bool fr_nuisance = p.known.froude_sigma > 0.0, k_nuisance = p.known.property_sigma > 0.0;
  double r_fr = 0.0, r_k = 0.0;
  if (fr_nuisance) {
    const double sf = p.known.froude_sigma;
    r_fr = ratio([&](int sgn, bool t) {
      const double fr = std::max(0.0, p.known.froude + sgn * sf);
      return t ? duration_at(p, x_root, fr, p.known.property)
               : depth_at(p, x_root, fr, p.known.property);
    });
  }
  if (k_nuisance) {
    const double sk = p.known.property_sigma;
    r_k = ratio([&](int sgn, bool t) {
      double k = p.known.property + sgn * sk;
      if (!property_valid(p, k)) k = p.known.property;
      return t ? duration_at(p, x_root, p.known.froude, k) : depth_at(p, x_root, p.known.froude, k);
    });
  }
  NuisanceRule rule;
  if (opt.nuisance_points > 0) {
    rule.points_froude = fr_nuisance ? opt.nuisance_points : 1;
    rule.points_property = k_nuisance ? opt.nuisance_points : 1;
  } else if (std::max(points_for(r_fr), points_for(r_k)) <= kMaxPlainPoints) {
    rule.points_froude = fr_nuisance ? points_for(r_fr) : 1;
    rule.points_property = k_nuisance ? points_for(r_k) : 1;
  } else {
    // The dominant nuisance adaptively; the other then sees a smooth integrand (its effect
    // relative to the dominant one's is what it must resolve).
    const bool fr_inner = fr_nuisance && (!k_nuisance || !(r_k > r_fr));
    rule.adaptive = fr_inner ? NuisanceAxis::froude : NuisanceAxis::property;
    const double r_in = fr_inner ? r_fr : r_k, r_out = fr_inner ? r_k : r_fr;
    const int n_out = points_for(std::isfinite(r_in) ? r_out / r_in : 1.0);
    rule.points_froude = fr_inner ? kAdaptivePoints : fr_nuisance ? n_out : 1;
    rule.points_property = fr_inner ? (k_nuisance ? n_out : 1) : kAdaptivePoints;
  }
  post.rule = rule;
  const Likelihood like(p, rule);
  {
    const std::string other =
        p.target == Target::friction_angle ? "bulk-density" : "friction-angle";
    auto part = [&](int n, bool adaptive, const std::string& what) {
      return std::string(adaptive ? "adaptive " : "") + "gauss-hermite " + std::to_string(n) +
             " points (" + what + ")";
    };
    std::string what;
    if (rule.points_froude > 1)
      what = part(rule.points_froude, rule.adaptive == NuisanceAxis::froude, "velocity");
    if (rule.points_property > 1)
      what += (what.empty() ? "" : " x ") +
              part(rule.points_property, rule.adaptive == NuisanceAxis::property, other);
    post.nuisance = what.empty() ? "none" : what;
  }

  // The quadrature of the posterior itself (posterior_1d.cpp).
  long calls = 0;
  auto ll = [&](double x) {
    if (opt.progress && ++calls % 16 == 0) opt.progress(calls, std::max(450L, calls + 16));
    return like.log_likelihood(x);
  };
  const std::optional<Summary1d> s =
      summarize_1d(ll, lo, hi, x_root, opt, like.regime_breaks(lo, hi));
  if (!s)
    throw NoPosterior("no " + name + " in the prior range " + num(lo) + ":" + num(hi) + " " +
                      unit + " gives a finite likelihood (no arrest everywhere)");
  assign_summary(post, *s);
  post.support_lo = s->support_lo;
  post.support_hi = s->support_hi;
  post.entropy_nats = s->entropy;
  const double map = s->map;

  flag_1d(*s, lo, hi, "", unit, post.caveats);
  // Capped searches far in the tails are normal (measured: 0.1 % of them on a 1e-6 m depth
  // sigma) and move nothing; one in a call where the posterior is above e^-10 of its peak (the
  // mass that sets the quantiles) makes the posterior approximate.
  const long near_peak = std::count_if(like.capped_call_values().begin(), like.capped_call_values().end(),
                                       [&](double l) { return l > s->log_max - 10.0; });
  if (near_peak > 0) {
    post.caveats.raise(util::Flag::nuisance_search_capped,
        std::to_string(like.capped_searches()) + " of " +
        std::to_string(like.searches()) + " adaptive searches for the nuisance's mode stopped " +
        "at their budget of " + std::to_string(Likelihood::kModeSearchBudget) +
        " model evaluations, in " + std::to_string(near_peak) + " likelihood calls where the "
        "posterior is above e^-10 of its peak (the observations lie far outside what the model "
        "reaches); the posterior is approximate");
  }

  if (p.obs.duration_s) {
    const double chi2 = profile_chi2(p, map);
    post.min_chi2 = chi2;
    if (chi2 > kChi2Dof1P001) {
      post.caveats.raise(util::Flag::observations_inconsistent, "depth and duration cannot be fitted "
                              "together (min chi^2 = " + num(chi2) + " > " + num(kChi2Dof1P001) +
                              ", 1 degree of freedom, p < 0.001)");
    }
  }
  post.evaluations = like.evaluations();
  return post;
}

std::vector<PosteriorSample> posterior_curve(const Problem& p, const Posterior& post, int n,
                                             const GridOptions&) {
  const Likelihood like(p, post.rule);
  Summary1d s;
  s.support_lo = post.support_lo;
  s.support_hi = post.support_hi;
  s.log_max = like.log_likelihood(post.map);
  return curve_1d([&](double x) { return like.log_likelihood(x); }, s, n);
}

}  // namespace regolith::inversion
