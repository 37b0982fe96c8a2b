// The five numbers every method's summary of one parameter carries: the median, the MAP, and
// the 68 % and 95 % equal-tailed bounds. One type, which each method's summary is (the grid's
// Posterior and Summary1d, the site's ParameterSummary, the sampler's CoordinateSummary), so a
// summary passes from one to another in one assignment.
#pragma once

namespace regolith::inversion {

struct Summary {
  double median = 0.0, map = 0.0;
  double ci68_lo = 0.0, ci68_hi = 0.0, ci95_lo = 0.0, ci95_hi = 0.0;   // equal-tailed
};

// The five numbers of `from` into `to`, whichever summaries they are.
inline void assign_summary(Summary& to, const Summary& from) { to = from; }

}  // namespace regolith::inversion
