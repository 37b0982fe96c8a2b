#include "regolith/model/input_ranges.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace regolith::model {

namespace {
// %g's exponent without its '+' and leading zeros: 1e+12 -> 1e12, 1e-09 -> 1e-9.
std::string tidy_exponent(std::string s) {
  const auto e = s.find('e');
  if (e == std::string::npos) return s;
  std::string exp = s.substr(e + 1), sign;
  if (!exp.empty() && (exp[0] == '+' || exp[0] == '-')) {
    if (exp[0] == '-') sign = "-";
    exp.erase(0, 1);
  }
  while (exp.size() > 1 && exp[0] == '0') exp.erase(0, 1);
  return s.substr(0, e) + "e" + sign + exp;
}

// The fewest digits that read back to the value, so that a value just outside a bound never
// prints as the bound itself; in exponent form from `big` up and below `small`.
std::string shortest_text(double v, double big, double small) {
  char buf[40];
  const double a = std::fabs(v);
  const bool exponent = a != 0.0 && std::isfinite(v) && (a >= big || a < small);
  for (int digits = 1; digits <= 17; ++digits) {
    if (exponent) std::snprintf(buf, sizeof buf, "%.*e", digits - 1, v);
    else std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (!exponent && digits < 17 && std::strchr(buf, 'e')) continue;   // 100, not 1e+02
    if (!std::isfinite(v) || std::strtod(buf, nullptr) == v) break;
  }
  return tidy_exponent(buf);
}

// A value as typed (30001, 0.005), a bound as a power of ten where it is one (3e4, 1e-3).
std::string value_text(double v) { return shortest_text(v, 1e6, 1e-4); }
std::string bound_text(double v) { return shortest_text(v, 1e4, 1e-2); }
}  // namespace

const std::vector<InputRange>& input_ranges() {
  // Every bound keeps the products named in the header normal doubles for every combination of
  // the other accepted inputs (the worst corners: rho_p = m / (pi D^3 / 6) from 2e-21 to 2e30
  // kg/m^3, H from 1e-55 to 1e52, Fr up to 3.2e11) and is wider than any slow impact.
  static const std::vector<InputRange> ranges{
      {"mass", "kg", 1e-9, 1e12,
       "a 0.1 mm grain to a 1 km boulder; m g stays a normal double for every accepted g"},
      {"diameter", "m", 1e-6, 1e4,
       "a micron grain to a 10 km body; D^3 (the sphere's volume) stays a normal double"},
      {"area", "m^2", 1e-12, 1e8, "the cross-sections pi D^2 / 4 of the accepted diameters"},
      {"gravity", "m/s^2", 1e-9, 1e4,
       "below any body's surface gravity (a 1 m rubble pile: about 3e-7) to centrifuge tests; "
       "sqrt(D / g) and sqrt(g D), the units of time and speed, stay normal doubles"},
      {"velocity", "m/s", 0.0, 1e4,
       "at rest to 10 km/s, far beyond a slow impact; keeps Fr below 3.2e11"},
      {"froude", "", 0.0, 1e12,
       "every Fr the accepted v, g and D give; the closed forms are exact there (the model is "
       "tested to Fr 10 and warns beyond)"},
      {"friction-angle", "deg", 1.0, 89.0,
       "mu = tan(phi) from 0.017 to 57: below 1 deg no granular bed holds a slope, and tan "
       "diverges at 90 deg"},
      {"bulk-density", "kg/m^3", 1.0, 3e4,
       "lighter than any granular bed (cometary dust: about 100) to a bed of the densest grains "
       "(osmium: 22600)"},
      {"projectile-density", "kg/m^3", 1e-3, 1e9,
       "an effective density m / V, not a material's: a light lander's is tens of kg/m^3, a "
       "spacecraft pushing a small sampler head reaches 1.2e5 (OSIRIS-REx TAG); the bounds are "
       "those of m / (pi D^3 / 6) over the accepted m and D, trimmed to twelve decades"},
      {"alpha", "", 1e-3, 1e4,
       "more than three decades either side of Eq. 12's 19.6 (fits fall within a factor 2)"},
      {"eta", "", 1e-3, 1e4,
       "more than three decades either side of Eq. 12's 3.7 (fits fall within a factor 2)"},
      {"z1-ratio", "", 1e-3, 100.0,
       "z_1 from a thousandth of D to 100 D (Eq. 12: 0.4; the DEM fits 0.3-0.5)"},
      {"f0-prime", "kg", 1e-12, 1e15,
       "F = f'_o / m from 1e-24 to 1e24 over the accepted masses, where the closed forms hold"},
      {"h-prime", "kg", 1e-20, 1e15,
       "H = h' / m from 1e-32 to 1e24 over the accepted masses (accuracy tested to h' = 1e-8 m)"},
      {"law-param", "", 1e-12, 1e12,
       "a Table 1 constant in its SI unit: twelve decades either side of 1 keep its forces, "
       "divided by m g, normal doubles"},
      {"law-param-or-zero", "", 0.0, 1e12,
       "a Table 1 drag term that may be switched off (0), otherwise as law-param"},
  };
  return ranges;
}

const InputRange& input_range(std::string_view name) {
  for (const auto& r : input_ranges())
    if (name == r.name) return r;
  throw std::logic_error("no input range named " + std::string(name));
}

std::string range_text(const InputRange& r, const std::string& unit_override) {
  const std::string unit = unit_override.empty() ? r.unit : unit_override;
  return "[" + bound_text(r.lo) + ", " + bound_text(r.hi) + "]" +
         (unit.empty() || unit == "dimensionless" ? "" : " " + unit);
}

std::optional<std::string> range_problem(std::string_view name, double value,
                                         const std::string& label,
                                         const std::string& unit_override) {
  const InputRange& r = input_range(name);
  if (value >= r.lo && value <= r.hi) return std::nullopt;   // false for NaN
  return (label.empty() ? std::string(r.name) : label) + " = " + value_text(value) +
         " is out of range: must lie in " + range_text(r, unit_override);
}

void check_range(std::string_view name, double value, const std::string& label,
                 const std::string& unit_override) {
  if (auto problem = range_problem(name, value, label, unit_override))
    throw InputRangeError(*problem);
}

}  // namespace regolith::model
