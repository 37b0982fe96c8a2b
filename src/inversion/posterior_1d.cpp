#include "regolith/inversion/posterior_1d.h"

#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/tools/minima.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "regolith/model/parameters.h"

namespace regolith::inversion {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = std::numeric_limits<double>::epsilon();

struct Quadrature {
  const LogLikelihood1d& ll;
  double lmax;
  double density(double x) const {
    const double l = ll(x);
    return l == -kInf ? 0.0 : std::exp(l - lmax);
  }
  double integral(double a, double b) const {
    if (b <= a) return 0.0;
    return boost::math::quadrature::gauss<double, 10>::integrate(
        [this](double x) { return density(x); }, a, b);
  }
};

constexpr int kNodes = 10;

// The 10-point Gauss-Legendre rule on [-1, 1] (Boost keeps the positive half) and the Legendre
// polynomials P_0..P_9 at its nodes.
struct Legendre10 {
  std::array<double, kNodes> t{}, w{};
  std::array<std::array<double, kNodes>, kNodes> P{};   // P[j][i] = P_j(t_i)
};

// P_0(t) .. P_n(t) by Bonnet's recurrence.
template <std::size_t N>
void legendre_values(double t, std::array<double, N>& p) {
  p[0] = 1.0;
  if (N > 1) p[1] = t;
  for (std::size_t j = 1; j + 1 < N; ++j) p[j + 1] = ((2.0 * j + 1.0) * t * p[j] - j * p[j - 1]) / (j + 1.0);
}

const Legendre10& legendre10() {
  static const Legendre10 g = [] {
    Legendre10 r;
    const auto& x = boost::math::quadrature::gauss<double, kNodes>::abscissa();
    const auto& w = boost::math::quadrature::gauss<double, kNodes>::weights();
    const int half = kNodes / 2;   // an even rule: no node at 0
    for (int i = 0; i < half; ++i) {
      r.t[half - 1 - i] = -x[i];
      r.w[half - 1 - i] = w[i];
      r.t[half + i] = x[i];
      r.w[half + i] = w[i];
    }
    for (int i = 0; i < kNodes; ++i) {
      std::array<double, kNodes> p;
      legendre_values(r.t[i], p);
      for (int j = 0; j < kNodes; ++j) r.P[j][i] = p[j];
    }
    return r;
  }();
  return g;
}

// The Legendre series of the degree-9 interpolant through values f at the nodes: c_j =
// (2j + 1) / 2 sum_i w_i f_i P_j(t_i), exact because the rule integrates degree 18.
std::array<double, kNodes> legendre_coefficients(const Legendre10& g,
                                                const std::array<double, kNodes>& f) {
  std::array<double, kNodes> c{};
  for (int j = 0; j < kNodes; ++j) {
    double s = 0.0;
    for (int i = 0; i < kNodes; ++i) s += g.w[i] * f[i] * g.P[j][i];
    c[j] = 0.5 * (2.0 * j + 1.0) * s;
  }
  return c;
}

// The series' integral from -1 to t (int P_j = (P_{j+1} - P_{j-1}) / (2j + 1) for j >= 1, zero
// at -1), and the series itself at t in *density.
double legendre_cdf(const std::array<double, kNodes>& c, double t, double* density) {
  std::array<double, kNodes + 1> p;
  legendre_values(t, p);
  double cdf = c[0] * (t + 1.0), d = c[0];
  for (int j = 1; j < kNodes; ++j) {
    cdf += c[j] * (p[j + 1] - p[j - 1]) / (2.0 * j + 1.0);
    d += c[j] * p[j];
  }
  *density = d;
  return cdf;
}

}  // namespace

std::optional<Summary1d> summarize_1d(const LogLikelihood1d& ll, double lo, double hi,
                                      double x_root, const GridOptions& opt,
                                      const std::vector<double>& breaks) {
  Summary1d post;
  const double W = hi - lo;
  // Coarse pass over the prior (log likelihood is smooth even where the posterior is a spike).
  const int n_coarse = 65;
  std::vector<std::pair<double, double>> pts;
  double ll_lo = 0.0, ll_hi = 0.0;   // at the prior's ends, for the flags
  for (int i = 0; i < n_coarse; ++i) {
    const double x = i == n_coarse - 1 ? hi : lo + W * i / (n_coarse - 1);
    pts.emplace_back(x, ll(x));
    if (i == 0) ll_lo = pts.back().second;
    if (i == n_coarse - 1) ll_hi = pts.back().second;
  }
  pts.emplace_back(x_root, ll(x_root));
  std::sort(pts.begin(), pts.end());
  std::size_t best = 0;
  for (std::size_t i = 1; i < pts.size(); ++i)
    if (pts[i].second > pts[best].second) best = i;
  if (pts[best].second == -kInf)
    return std::nullopt;

  // MAP: Brent's parabolic search between the neighbours of the best coarse point, on the
  // bracket mapped to [-1, 1] so that its tolerance (relative to |y|, with a floor of a quarter)
  // is a fraction 2^-27 of the bracket however far from zero x lies: the position to about 1e-8
  // of two coarse spacings, the most a maximum's rounding-flat top allows. -inf (no arrest) enters
  // as a large finite value, which Brent's fits tolerate and NaN would not.
  const std::size_t ia = best == 0 ? 0 : best - 1, ib = std::min(best + 1, pts.size() - 1);
  const double ba = pts[ia].first, bb = pts[ib].first;
  double map = pts[best].first, lmax = pts[best].second;
  if (bb > ba) {
    const double mid = 0.5 * (ba + bb), half = 0.5 * (bb - ba);
    auto neg = [&](double y) {
      const double l = ll(std::clamp(mid + half * y, ba, bb));
      return l == -kInf ? 1e300 : -l;
    };
    boost::uintmax_t iters = 100;
    const auto m = boost::math::tools::brent_find_minima(neg, -1.0, 1.0, 64, iters);
    const double x = std::clamp(mid + half * m.first, ba, bb);
    if (-m.second > lmax) {
      lmax = -m.second;
      map = x;
    }
  }
  for (std::size_t e : {ia, ib})   // the bracket's ends, already known from the coarse pass
    if (pts[e].second > lmax) {
      lmax = pts[e].second;
      map = pts[e].first;
    }
  post.map = map;

  // Support: where log posterior is within tail_log_drop of the maximum. The first trial step
  // is where a Gaussian of the curvature seen one small step out would reach the level; steps
  // then double (or halve) until they straddle it, and 8 bisections place it to 1/256 of the
  // step: the edge needs no precision (beyond it lies e^-40 of the peak density).
  const double level = lmax - opt.tail_log_drop;
  const double tiny = 8.0 * kEps * std::max(std::abs(map), W);
  auto edge = [&](int dir) {
    const double bound = dir < 0 ? lo : hi;
    const double room = std::abs(bound - map);
    auto at = [&](double s) { return ll(map + dir * s); };
    double s0 = std::min(room, std::max(tiny, 1e-4 * (bb - ba)));
    double s = room;
    const double l0 = at(s0);
    if (!(l0 > level)) {
      s = s0;
    } else if (lmax - l0 > 0.0) {
      s = std::min(room, s0 * std::sqrt(opt.tail_log_drop / (lmax - l0)));
    }
    double inside = 0.0, outside = room;
    if (s >= room && ll(bound) > level) return bound;
    if (at(s) > level) {   // expand
      inside = s;
      for (;;) {
        s *= 2.0;
        if (s >= room) {
          if (ll(bound) > level) return bound;
          outside = room;
          break;
        }
        if (!(at(s) > level)) {
          outside = s;
          break;
        }
        inside = s;
      }
    } else {   // shrink
      outside = s;
      for (;;) {
        s *= 0.5;
        if (s <= tiny) break;
        if (at(s) > level) {
          inside = s;
          break;
        }
        outside = s;
      }
    }
    for (int it = 0; it < 8; ++it) {
      const double m = 0.5 * (inside + outside);
      if (at(m) > level) inside = m;
      else outside = m;
    }
    return map + dir * outside;
  };
  double a = map <= lo ? lo : edge(-1);
  double b = map >= hi ? hi : edge(+1);
  // Mass elsewhere (a second mode): extend the support over it.
  const double dx = W / (n_coarse - 1);
  for (const auto& [x, l] : pts) {
    if (l > level && (x < a || x > b)) {
      a = std::min(a, std::max(lo, x - dx));
      b = std::max(b, std::min(hi, x + dx));
    }
  }
  post.support_lo = a;
  post.support_hi = b;

  // Gauss-Legendre panels over the support, refined where the posterior needs them. Each
  // panel's density is kept as the degree-9 polynomial through its 10 nodes (its Legendre
  // series), whose integral is the panel's mass exactly. The series' last two terms measure what
  // the polynomial misses on that panel: a panel whose share of that, h (|c_8| + |c_9|), exceeds
  // opt.panel_tolerance of the total mass is halved (a peak much narrower than the support, a
  // steep edge), up to opt.max_panels. Quantiles are then read off the polynomials' CDF with no
  // further likelihood calls.
  const Quadrature q{ll, lmax};
  const Legendre10& gl = legendre10();
  struct Panel {
    double a, b, mass;
    double f_log_f;   // the integral of f ln f over the panel (f = density / peak density)
    std::array<double, kNodes> c;
    double miss() const { return 0.5 * (b - a) * (std::abs(c[kNodes - 2]) + std::abs(c[kNodes - 1])); }
  };
  auto make_panel = [&](double pa, double pb) {
    Panel pn{pa, pb, 0.0, 0.0, {}};
    const double c = 0.5 * (pa + pb), h = 0.5 * (pb - pa);
    std::array<double, kNodes> f;
    for (int i = 0; i < kNodes; ++i) f[i] = q.density(c + h * gl.t[i]);
    for (int i = 0; i < kNodes; ++i)
      if (f[i] > 0.0) pn.f_log_f += h * gl.w[i] * f[i] * std::log(f[i]);
    pn.c = legendre_coefficients(gl, f);
    pn.mass = h * 2.0 * pn.c[0];   // the integral of the series over [-1, 1] is 2 c_0
    return pn;
  };
  const int K0 = std::max(4, opt.panels);
  std::vector<double> cuts;
  for (int k = 0; k <= K0; ++k) cuts.push_back(k == K0 ? b : a + (b - a) * k / K0);
  for (double x : breaks)
    if (x > a && x < b) cuts.push_back(x);
  std::sort(cuts.begin(), cuts.end());
  std::vector<Panel> panels;
  double from = a;
  for (std::size_t k = 1; k < cuts.size(); ++k) {   // a sliver under 1e-9 of the support joins the next
    if (cuts[k] - from <= 1e-9 * (b - a) && cuts[k] < b) continue;
    panels.push_back(make_panel(from, cuts[k]));
    from = cuts[k];
  }
  for (int round = 0; round < 60; ++round) {
    double total = 0.0;
    for (const Panel& pn : panels) total += pn.mass;
    std::vector<Panel> next;
    bool split = false;
    int count = static_cast<int>(panels.size());   // after the splits made so far this round
    for (const Panel& pn : panels) {
      const double m = 0.5 * (pn.a + pn.b);
      if (count < opt.max_panels && pn.miss() > opt.panel_tolerance * total && m > pn.a && m < pn.b) {
        next.push_back(make_panel(pn.a, m));
        next.push_back(make_panel(m, pn.b));
        ++count;
        split = true;
      } else {
        next.push_back(pn);
      }
    }
    panels = std::move(next);
    if (!split || static_cast<int>(panels.size()) >= opt.max_panels) break;
  }
  const int K = static_cast<int>(panels.size());
  std::vector<double> edges(K + 1), mass(K), cum(K + 1, 0.0);
  std::vector<std::array<double, kNodes>> coef(K);
  for (int k = 0; k < K; ++k) {
    edges[k] = panels[k].a;
    mass[k] = panels[k].mass;
    coef[k] = panels[k].c;
    cum[k + 1] = cum[k] + mass[k];
  }
  edges[K] = b;
  const double Z = cum[K];
  double f_log_f = 0.0;
  for (const Panel& pn : panels) f_log_f += pn.f_log_f;
  // With p = f / Z: -int p ln p = ln Z - (int f ln f) / Z, on the same nodes as the mass.
  post.entropy = std::log(Z) - f_log_f / Z;
  auto quantile = [&](double prob) {
    const double target = prob * Z;
    int k = 0;
    while (k < K - 1 && cum[k + 1] < target) ++k;
    const double pa = edges[k], pb = edges[k + 1];
    if (!(mass[k] > 0.0)) return pa;
    const double h = 0.5 * (pb - pa);
    const double want = std::clamp((target - cum[k]) / h, 0.0, 2.0 * coef[k][0]);
    // Safeguarded Newton on the panel's polynomial CDF in t in [-1, 1].
    double l = -1.0, r = 1.0;
    double t = -1.0 + 2.0 * want / (2.0 * coef[k][0]);
    for (int it = 0; it < 100; ++it) {
      double dens = 0.0;
      const double g = legendre_cdf(coef[k], t, &dens) - want;
      if (g > 0) r = t;
      else l = t;
      if (std::abs(g) <= 8.0 * kEps * 2.0 * coef[k][0]) break;   // met to rounding
      double tn = dens > 0.0 ? t - g / dens : 0.5 * (l + r);
      if (!(tn > l && tn < r)) tn = 0.5 * (l + r);
      if (std::abs(tn - t) <= 1e-15 || r - l <= 4.0 * kEps) {
        t = tn;
        break;
      }
      t = tn;
    }
    double x = std::clamp(pa + h * (t + 1.0), pa, pb);
    // A panel the refinement could not resolve (at max_panels; a kink where a nuisance node
    // stops arresting): refine on the likelihood itself, safeguarded Newton on the CDF by
    // quadrature, from the interpolant's answer.
    if (panels[k].miss() <= opt.panel_tolerance * Z) return x;
    double lx = pa, rx = pb;
    for (int it = 0; it < 100; ++it) {
      const double g = cum[k] + q.integral(pa, x) - target;
      if (std::abs(g) <= 8.0 * kEps * Z) break;   // the CDF is met to rounding
      if (g > 0) rx = x;
      else lx = x;
      const double fx = q.density(x);
      if (fx > 0.0 && std::abs(g / fx) <= 1e-13 * (pb - pa)) break;   // Newton step negligible
      double xn = fx > 0.0 ? x - g / fx : 0.5 * (lx + rx);
      if (!(xn > lx && xn < rx)) xn = 0.5 * (lx + rx);
      if (std::abs(xn - x) <= 1e-13 * (pb - pa) || rx - lx <= 4.0 * kEps * std::abs(x)) {
        x = xn;
        break;
      }
      x = xn;
    }
    return x;
  };
  post.log_integral = lmax + std::log(Z);
  if (!opt.quantiles) {
    post.log_max = lmax;
    return post;
  }
  post.median = quantile(0.5);
  post.ci68_lo = quantile(0.15865525393145705);
  post.ci68_hi = quantile(0.84134474606854295);
  post.ci95_lo = quantile(0.025);
  post.ci95_hi = quantile(0.975);
  post.log_max = lmax;
  post.log_at_lo = ll_lo;
  post.log_at_hi = ll_hi;
  return post;
}

std::vector<PosteriorSample> curve_1d(const LogLikelihood1d& ll, const Summary1d& s, int n) {
  n = std::max(n, 2);
  const double a = s.support_lo, b = s.support_hi;
  if (!(b > a)) return {PosteriorSample{a, kInf, 1.0}};
  const Quadrature q{ll, s.log_max};
  std::vector<PosteriorSample> out(n);
  double cum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = i == n - 1 ? b : a + (b - a) * i / (n - 1);
    if (i > 0) cum += q.integral(out[i - 1].x, x);
    out[i] = {x, q.density(x), cum};
  }
  const double Z = cum > 0.0 ? cum : 1.0;
  for (auto& p : out) {
    p.density /= Z;
    p.cdf /= Z;
  }
  return out;
}

void flag_interval(double lo68, double hi68, double lo, double hi, const std::string& name,
                   util::Caveats& caveats) {
  if (hi68 - lo68 > 0.5 * (hi - lo))
    caveats.raise(util::Flag::unconstrained,
                  "the 68 % interval spans more than half the prior range; the data barely "
                  "constrain " + (name.empty() ? std::string("it") : name));
}

void flag_1d(const Summary1d& s, double lo, double hi, const std::string& name,
             const std::string& unit, util::Caveats& caveats) {
  const double W = hi - lo;
  auto num = [](double v) { return model::message_number(v); };
  flag_interval(s.ci68_lo, s.ci68_hi, lo, hi, name, caveats);
  const double map = s.map, lmax = s.log_max;
  const bool map_at_bound = map <= lo + 1e-9 * W || map >= hi - 1e-9 * W;
  if (map_at_bound || s.log_at_lo > lmax - 2.0 || s.log_at_hi > lmax - 2.0) {
    const bool lower = map_at_bound ? map <= lo + 1e-9 * W : s.log_at_lo > s.log_at_hi;
    caveats.raise(util::Flag::at_prior_bound,
                  std::string(map_at_bound ? "the MAP is at" : "the posterior is cut by") +
                      " the " + (lower ? "lower" : "upper") + " prior bound " +
                      num(lower ? lo : hi) + " " + unit + (name.empty() ? "" : " (" + name + ")"));
  }
}

}  // namespace regolith::inversion
