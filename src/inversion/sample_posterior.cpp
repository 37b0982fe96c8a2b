// The JointModel adapter of the ensemble sampler: a start, per-coordinate scales, and each free
// parameter's summary in the grid's Posterior struct with the sampler's flags.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "regolith/inversion/ensemble_sampler.h"
#include "regolith/inversion/posterior_1d.h"
#include "regolith/inversion/quantiles.h"
#include "regolith/inversion/site_grid.h"

namespace regolith::inversion {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// Golden-section refinement of coordinate k of x on [a, b] (the density is unimodal along a free
// axis of a depth-only problem, MODEL-NOTES "Sensitivity"; elsewhere this only improves a start).
void refine_axis(const JointModel& m, std::vector<double>& x, int k, double a, double b) {
  auto f = [&](double v) {
    const double keep = x[k];
    x[k] = v;
    const double lp = m.log_density(x.data());
    x[k] = keep;
    return lp;
  };
  const double best = golden_section_max(f, a, b, 1e-15);
  if (f(best) >= m.log_density(x.data())) x[k] = best;
}

std::vector<double> scan_start(const JointModel& m) {
  const int nf = m.free_dimension();
  const int per_axis = 65;
  const auto& co = m.coordinates();
  std::vector<double> x(m.dimension(), 0.0), best;
  double best_lp = -kInf;
  long total = 1;
  for (int k = 0; k < nf; ++k) total *= per_axis;
  for (long i = 0; i < total; ++i) {
    long rest = i;
    for (int k = 0; k < nf; ++k) {
      const long j = rest % per_axis;
      rest /= per_axis;
      x[k] = co[k].lo + (static_cast<double>(j) + 0.5) / per_axis * (co[k].hi - co[k].lo);
    }
    const double lp = m.log_density(x.data());
    if (lp > best_lp) {
      best_lp = lp;
      best = x;
    }
  }
  if (best.empty()) throw NoPosterior("no point of the prior range has a positive posterior density");
  for (int sweep = 0; sweep < 3; ++sweep)
    for (int k = 0; k < nf; ++k) {
      const double cell = (co[k].hi - co[k].lo) / per_axis;
      refine_axis(m, best, k, std::max(co[k].lo, best[k] - cell), std::min(co[k].hi, best[k] + cell));
    }
  return best;
}

// A coordinate's scale from the log density's drop along it: for a Gaussian of sd s, a step h
// drops it by h^2 / (2 s^2). The step shrinks until the drop is below 1 (inside the peak).
double axis_scale(const JointModel& m, std::vector<double> x, int k, double cap) {
  const double f0 = m.log_density(x.data());
  const double x0 = x[k];
  double h = cap;
  for (int it = 0; it < 60; ++it, h *= 0.1) {
    x[k] = x0 + h;
    const double up = f0 - m.log_density(x.data());
    x[k] = x0 - h;
    const double down = f0 - m.log_density(x.data());
    // One side may be outside the prior (a start at a bound): the other side then measures.
    const bool fu = std::isfinite(up), fd = std::isfinite(down);
    const double drop = std::max(fu ? up : 0.0, fd ? down : 0.0);
    if ((fu || fd) && drop < 1.0) {
      if (!(drop > 0.0)) return cap;
      return std::min(cap, h / std::sqrt(2.0 * drop));
    }
  }
  return h;
}

// Sampled mass against a bound: the density in the histogram bin next to the bound against the
// histogram's peak, e^-2 as the grid's criterion (the bound cuts the 2-sigma region).
bool piles_at(const std::vector<double>& v, double lo, double hi, double bound, bool lower,
              double bin, double& ratio) {
  const double edge = lower ? lo : hi;
  if (!(bin > 0.0) || std::abs(edge - bound) >= bin) return false;
  const int bins = std::max(1, static_cast<int>(std::ceil((hi - lo) / bin)));
  std::vector<long> count(bins, 0);
  // Bins laid from the bound so the first (or last) bin ends on it.
  const double origin = lower ? bound : bound - bins * bin;
  for (double x : v) {
    const int b = std::clamp(static_cast<int>((x - origin) / bin), 0, bins - 1);
    ++count[b];
  }
  const long peak = *std::max_element(count.begin(), count.end());
  ratio = static_cast<double>(lower ? count.front() : count.back()) / static_cast<double>(peak);
  return ratio > std::exp(-2.0);
}

}  // namespace

McmcPosterior sample_posterior(const JointModel& m, const EnsembleOptions& opt,
                               std::mt19937_64& rng, const std::vector<double>* start) {
  McmcPosterior out;
  out.coordinates = m.coordinates();
  if (start) {
    if (static_cast<int>(start->size()) != m.dimension())
      throw std::invalid_argument("the MCMC start must have one value per coordinate");
    out.start = *start;
  } else {
    out.start = scan_start(m);
  }
  if (!(m.log_density(out.start.data()) > -kInf))
    throw NoPosterior("the MCMC start has zero posterior density");
  std::vector<double> scale(m.dimension());
  for (int k = 0; k < m.dimension(); ++k) {
    const bool free = k < m.free_dimension();
    const double cap = free ? 0.1 * (out.coordinates[k].hi - out.coordinates[k].lo) : 1.0;
    scale[k] = axis_scale(m, out.start, k, cap);
  }
  // Walkers must start inside the prior: shrink the ball for a start within it of a bound.
  for (int k = 0; k < m.free_dimension(); ++k) {
    const double room = std::min(out.start[k] - out.coordinates[k].lo,
                                 out.coordinates[k].hi - out.start[k]);
    if (room > 0.0) scale[k] = std::min(scale[k], room / (3.0 * opt.init_ball));
  }
  const LogDensityFn f = [&m](const double* th) { return m.log_density(th); };
  out.chain = run_ensemble(f, out.start, scale, opt, rng);

  std::string nuisance = "none";
  if (m.nuisance_dimension() > 0) {
    nuisance = "sampled jointly:";
    for (int k = m.free_dimension(); k < m.dimension(); ++k)
      nuisance += std::string(k > m.free_dimension() ? ", " : " ") + nuisance_name(m, k);
  }
  const EnsembleResult& ch = out.chain;
  const std::size_t count = ch.samples.size() / ch.dimension;
  const bool angle_free = m.problem().solve_for != FreeSet::bulk_density;
  for (int k = 0; k < m.free_dimension(); ++k) {
    const CoordinateSummary& c = ch.coordinates[k];
    Posterior p;
    p.target = (k == 0 && angle_free) ? Target::friction_angle : Target::bulk_density;
    p.method = "mcmc";
    p.nuisance = nuisance;
    assign_summary(p, c);
    p.support_lo = c.min;
    p.support_hi = c.max;
    p.evaluations = ch.evaluations;
    const std::string param = target_name(p.target);
    if (ch.chain_too_short) {
      p.caveats.raise(util::Flag::chain_too_short, param + ": " + ch.message);
    }
    std::vector<double> v(count);
    for (std::size_t i = 0; i < count; ++i) v[i] = ch.samples[i * ch.dimension + k];
    const double bin = (c.ci95_hi - c.ci95_lo) / 20.0;
    const Coordinate& co = out.coordinates[k];
    for (int side = 0; side < 2; ++side) {
      double ratio = 0.0;
      const double bound = side == 0 ? co.lo : co.hi;
      if (piles_at(v, c.min, c.max, bound, side == 0, bin, ratio)) {
        std::ostringstream msg;
        msg << param << ": the sampled density at the "
            << (side == 0 ? "lower" : "upper") << " prior bound " << model::message_number(bound)
            << " " << target_unit(p.target) << " is " << model::message_number(ratio, 3)
            << " of its peak (> e^-2): the bound cuts the posterior";
        p.caveats.raise(util::Flag::at_prior_bound, msg.str());
      }
    }
    flag_interval(c.ci68_lo, c.ci68_hi, co.lo, co.hi, param, p.caveats);
    out.parameters.push_back(p);
  }
  return out;
}

}  // namespace regolith::inversion
