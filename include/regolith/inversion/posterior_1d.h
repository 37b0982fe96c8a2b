// Deterministic adaptive quadrature of a one-dimensional posterior given its log likelihood on a
// uniform prior [lo, hi]: MAP, support, equal-tailed quantiles and the density curve
// (docs/inversion.md, "Grid method and its accuracy"). Shared by the single-impact grid, the
// site grid and the marginals of the two-parameter grid.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <vector>

#include "regolith/inversion/grid_posterior.h"
#include "regolith/inversion/quantiles.h"

namespace regolith::inversion {

using LogLikelihood1d = std::function<double(double)>;

// Golden-section search for the maximum of a unimodal f on [a, b], until the bracket is below
// rel_tol of max(|a|, |b|) (the bracket ends are not evaluated: compare them if the maximum may be
// there).
template <class F>
double golden_section_max(F&& f, double a, double b, double rel_tol) {
  const double r = 0.6180339887498949;   // (sqrt(5) - 1) / 2
  double c = b - r * (b - a), d = a + r * (b - a);
  double fc = f(c), fd = f(d);
  for (int it = 0; it < 200 && (b - a) > rel_tol * std::max(std::abs(a), std::abs(b)); ++it) {
    if (fc >= fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - r * (b - a);
      fc = f(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + r * (b - a);
      fd = f(d);
    }
  }
  return fc >= fd ? c : d;
}

struct Summary1d : Summary {
  double support_lo = 0.0, support_hi = 0.0;
  double log_max = 0.0;                 // log likelihood at the MAP
  double log_at_lo = 0.0, log_at_hi = 0.0;   // at the prior bounds
  double log_integral = 0.0;             // log of the integral of exp(ll) over [lo, hi]
  // Differential entropy of the normalized posterior, -int p ln p [nats; ln of the parameter's
  // unit]: with a uniform prior of width W, ln W - entropy is the information the data gave.
  double entropy = 0.0;
};

// The posterior of ll on [lo, hi]; `hint` is a point near the mode (e.g. the noise-free root),
// added to the coarse pass; `breaks`, points where ll is not smooth (its curvature jumps), start
// quadrature panels. Empty when ll is -inf on every coarse point.
std::optional<Summary1d> summarize_1d(const LogLikelihood1d& ll, double lo, double hi, double hint,
                                      const GridOptions& opt,
                                      const std::vector<double>& breaks = {});

// Normalized density and CDF on n evenly spaced points of the summary's support; a single point
// of infinite density when the support is narrower than the doubles resolve.
std::vector<PosteriorSample> curve_1d(const LogLikelihood1d& ll, const Summary1d& s, int n);

// Flags every one-parameter summary can carry: unconstrained (flag_interval) and at_prior_bound,
// with their messages (`name`, `unit` for the text).
void flag_1d(const Summary1d& s, double lo, double hi, const std::string& name,
             const std::string& unit, util::Caveats& caveats);

// unconstrained: a 68 % interval [lo68, hi68] wider than half the prior range [lo, hi]. The one
// criterion of the grid, the sampler and the Laplace fit; `name` (may be empty) for the message.
void flag_interval(double lo68, double hi68, double lo, double hi, const std::string& name,
                   util::Caveats& caveats);

}  // namespace regolith::inversion
