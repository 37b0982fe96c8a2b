// The five numbers every method's summary of one parameter carries (median, MAP, the 68 % and
// 95 % equal-tailed bounds), copied between the summary types (Summary1d, Posterior,
// ParameterSummary, CoordinateSummary) in one place until they are one type.
#pragma once

namespace regolith::inversion {

template <class To, class From>
void copy_quantiles(const From& from, To& to) {
  to.median = from.median;
  to.map = from.map;
  to.ci68_lo = from.ci68_lo;
  to.ci68_hi = from.ci68_hi;
  to.ci95_lo = from.ci95_lo;
  to.ci95_hi = from.ci95_hi;
}

}  // namespace regolith::inversion
