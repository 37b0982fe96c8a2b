// What every fuzz target shares: a finding is reported by aborting, so that libFuzzer (or the
// replay driver of the normal build) stops with the input that caused it.
#pragma once

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

namespace regolith::fuzz {

[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::abort();
}

// A parser may return inf or NaN only where the text spells it (a range check downstream names
// it); anywhere else a NaN is a finding.
inline void require_not_nan(double v, const std::string& what) {
  if (std::isnan(v)) finding("NaN in " + what);
}
inline void require_finite(double v, const std::string& what) {
  if (!std::isfinite(v)) finding("non-finite value in " + what);
}
inline void require_finite(const std::vector<double>& v, const std::string& what) {
  for (double x : v) require_finite(x, what);
}

inline bool spells_nan(std::string_view cell) {
  for (std::size_t i = 0; i + 3 <= cell.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(cell[i])) == 'n' &&
        std::tolower(static_cast<unsigned char>(cell[i + 1])) == 'a' &&
        std::tolower(static_cast<unsigned char>(cell[i + 2])) == 'n')
      return true;
  return false;
}

inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace regolith::fuzz
