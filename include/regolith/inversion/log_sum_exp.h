// A running log-sum-exp: log(sum_i exp(a_i)) without overflow or underflow, for quadrature sums
// whose terms are logs of likelihoods many hundreds apart.
#pragma once

#include <cmath>
#include <limits>

namespace regolith::inversion {

struct LogSumExp {
  double m = -std::numeric_limits<double>::infinity();   // largest term so far
  double s = 0.0;                                        // sum of exp(a_i - m)
  void add(double a) {
    if (a == -std::numeric_limits<double>::infinity()) return;
    if (a > m) {
      s = s * std::exp(m - a) + 1.0;
      m = a;
    } else {
      s += std::exp(a - m);
    }
  }
  bool empty() const { return m == -std::numeric_limits<double>::infinity(); }
  double value() const { return empty() ? m : m + std::log(s); }
};

}  // namespace regolith::inversion
