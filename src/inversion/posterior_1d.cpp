#include "regolith/inversion/posterior_1d.h"

#include <boost/math/quadrature/gauss.hpp>

#include <algorithm>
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

}  // namespace

std::optional<Summary1d> summarize_1d(const LogLikelihood1d& ll, double lo, double hi,
                                      double x_root, const GridOptions& opt) {
  Summary1d post;
  const double W = hi - lo;
  // Coarse pass over the prior (log likelihood is smooth even where the posterior is a spike).
  const int n_coarse = 65;
  std::vector<std::pair<double, double>> pts;
  for (int i = 0; i < n_coarse; ++i) {
    const double x = i == n_coarse - 1 ? hi : lo + W * i / (n_coarse - 1);
    pts.emplace_back(x, ll(x));
  }
  pts.emplace_back(x_root, ll(x_root));
  std::sort(pts.begin(), pts.end());
  std::size_t best = 0;
  for (std::size_t i = 1; i < pts.size(); ++i)
    if (pts[i].second > pts[best].second) best = i;
  if (pts[best].second == -kInf)
    return std::nullopt;

  // MAP: golden section between the neighbours of the best coarse point.
  const double ba = pts[best == 0 ? 0 : best - 1].first;
  const double bb = pts[std::min(best + 1, pts.size() - 1)].first;
  double map = golden_section_max(ll, ba, bb, 4.0 * kEps);
  double lmax = ll(map);
  for (double e : {ba, bb, pts[best].first}) {   // endpoints are not sampled by golden section
    const double le = ll(e);
    if (le > lmax) {
      lmax = le;
      map = e;
    }
  }
  post.map = map;

  // Support: where log posterior is within tail_log_drop of the maximum.
  const double level = lmax - opt.tail_log_drop;
  auto edge = [&](int dir) {
    const double bound = dir < 0 ? lo : hi;
    double s = 8.0 * kEps * std::max(std::abs(map), W);
    double inside = map, outside = bound;
    for (;;) {
      const double x = map + dir * s;
      if (dir < 0 ? x <= lo : x >= hi) {
        if (ll(bound) > level) return bound;
        outside = bound;
        break;
      }
      if (ll(x) <= level) {
        outside = x;
        break;
      }
      inside = x;
      s *= 2.0;
    }
    for (int it = 0; it < 16; ++it) {   // the tail edge needs no precision: 2^-16 of a step
      const double mid = 0.5 * (inside + outside);
      if (ll(mid) > level) inside = mid;
      else outside = mid;
    }
    return outside;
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

  // Gauss-Legendre panels over the support; quantiles by safeguarded Newton on the CDF.
  const Quadrature q{ll, lmax};
  const int K = std::max(4, opt.panels);
  std::vector<double> edges(K + 1), mass(K), cum(K + 1, 0.0);
  for (int k = 0; k <= K; ++k) edges[k] = k == K ? b : a + (b - a) * k / K;
  for (int k = 0; k < K; ++k) {
    mass[k] = q.integral(edges[k], edges[k + 1]);
    cum[k + 1] = cum[k] + mass[k];
  }
  const double Z = cum[K];
  auto quantile = [&](double prob) {
    const double target = prob * Z;
    int k = 0;
    while (k < K - 1 && cum[k + 1] < target) ++k;
    const double pa = edges[k], pb = edges[k + 1];
    if (!(mass[k] > 0.0)) return pa;
    double l = pa, r = pb;
    double x = pa + (pb - pa) * std::clamp((target - cum[k]) / mass[k], 0.0, 1.0);
    for (int it = 0; it < 100; ++it) {
      const double g = cum[k] + q.integral(pa, x) - target;
      if (std::abs(g) <= 8.0 * kEps * Z) break;   // the CDF is met to rounding
      if (g > 0) r = x;
      else l = x;
      const double fx = q.density(x);
      if (fx > 0.0 && std::abs(g / fx) <= 1e-13 * (pb - pa)) break;   // Newton step negligible
      double xn = fx > 0.0 ? x - g / fx : 0.5 * (l + r);
      if (!(xn > l && xn < r)) xn = 0.5 * (l + r);
      if (std::abs(xn - x) <= 1e-13 * (pb - pa) || r - l <= 4.0 * kEps * std::abs(x)) {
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
  post.log_at_lo = ll(lo);
  post.log_at_hi = ll(hi);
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

void flag_1d(const Summary1d& s, double lo, double hi, const std::string& name,
             const std::string& unit, std::vector<std::string>& flags,
             std::vector<std::string>& messages) {
  const double W = hi - lo;
  auto num = [](double v) { return model::message_number(v); };
  if (s.ci68_hi - s.ci68_lo > 0.5 * W) {
    flags.push_back("unconstrained");
    messages.push_back("unconstrained: the 68 % interval spans more than half the prior "
                       "range; the data barely constrain " + name);
  }
  const double map = s.map, lmax = s.log_max;
  const bool map_at_bound = map <= lo + 1e-9 * W || map >= hi - 1e-9 * W;
  if (map_at_bound || s.log_at_lo > lmax - 2.0 || s.log_at_hi > lmax - 2.0) {
    flags.push_back("at_prior_bound");
    const bool lower = map_at_bound ? map <= lo + 1e-9 * W : s.log_at_lo > s.log_at_hi;
    messages.push_back(std::string("at_prior_bound: ") +
                       (map_at_bound ? "the MAP is at" : "the posterior is cut by") + " the " +
                       (lower ? "lower" : "upper") + " prior bound " + num(lower ? lo : hi) +
                       " " + unit + (name.empty() ? "" : " (" + name + ")"));
  }
}

}  // namespace regolith::inversion
