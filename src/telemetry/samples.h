// Small helpers on sampled series shared by the stages of telemetry::measure.
#pragma once

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <string>
#include <vector>

#include "regolith/model/parameters.h"

namespace regolith::telemetry::samples {

inline double median(std::vector<double> x) {
  const std::size_t m = x.size() / 2;
  std::nth_element(x.begin(), x.begin() + m, x.end());
  return x[m];
}

inline double median_of(const std::vector<double>& x, std::size_t b, std::size_t e) {
  return median(std::vector<double>(x.begin() + b, x.begin() + e));
}

inline double mean_of(const std::vector<double>& x, std::size_t b, std::size_t e) {
  return std::accumulate(x.begin() + b, x.begin() + e, 0.0) / static_cast<double>(e - b);
}

// Time where the samples y[j] >= level > y[j + 1] (or the reverse) cross `level`, linearly.
inline double crossing(const std::vector<double>& t, const std::vector<double>& y, std::size_t j,
                       double level) {
  const double dy = y[j + 1] - y[j];
  const double f = dy != 0 ? std::clamp((level - y[j]) / dy, 0.0, 1.0) : 0.0;
  return t[j] + f * (t[j + 1] - t[j]);
}

inline double interp(const std::vector<double>& t, const std::vector<double>& y, double at) {
  const auto it = std::upper_bound(t.begin(), t.end(), at);
  if (it == t.begin()) return y.front();
  if (it == t.end()) return y.back();
  const std::size_t j = static_cast<std::size_t>(it - t.begin()) - 1;
  const double f = (at - t[j]) / (t[j + 1] - t[j]);
  return y[j] + f * (y[j + 1] - y[j]);
}

inline std::string hz(double f) { return model::message_number(f, 4) + " Hz"; }

}  // namespace regolith::telemetry::samples
