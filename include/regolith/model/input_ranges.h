// The accepted range of every input of the forward model, in one place: predict (single and
// --batch), cases, sensitivity and the inversion all check their numbers here, so that a value
// accepted by one command is accepted by all and every accepted value gives a finite result.
//
// The bounds come from where the arithmetic holds, not from "positive": every combination of
// accepted inputs keeps the products of Eqs. 10-12 (m g, rho_p = m / (pi D^3 / 6), f_o, h, the
// scaled numbers F, H and Fr, and the units sqrt(D / g), sqrt(g D) that convert back to SI) normal
// doubles, far from overflow and from the subnormal range, and the closed forms have been
// evaluated without a NaN over the whole box (tests/model/input_ranges_test.cpp evaluates its
// corners). Each bound is also wider than any slow impact into a granular surface: a range that
// rejects a real mission case is a bug. docs/model.md ("Accepted inputs") lists them.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace regolith::model {

struct InputRange {
  const char* name;   // dashed name, as the predict flag: "mass", "friction-angle"
  const char* unit;   // "kg", "deg", ... ("" for a dimensionless number)
  double lo, hi;      // accepted: lo <= value <= hi (a NaN never is)
  const char* why;    // where the bounds come from
};

// Every range, in the order of docs/model.md. Names: mass, diameter, area, gravity, velocity,
// froude, friction-angle, bulk-density, projectile-density, alpha, eta, z1-ratio, f0-prime,
// h-prime, law-param (a Table 1 constant, in its own SI unit; law-param-or-zero where the
// constant may be switched off).
const std::vector<InputRange>& input_ranges();

// The range of `name`. Throws std::logic_error for a name not listed above (a programming error).
const InputRange& input_range(std::string_view name);

// "[1e-9, 1e12] kg": the range as messages and docs write it.
std::string range_text(const InputRange& r, const std::string& unit_override = {});

// A value outside its range. The CLI maps it to exit 2 (bad input).
struct InputRangeError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Nothing when `value` lies in the range of `name`; otherwise one line naming the field, its
// value and the range: "<label> = <value> is out of range: must lie in [lo, hi] unit". `label`
// is how the caller names the field ("--mass", "cases.csv line 3: mass", "gravity_mps2"); empty:
// the range's own name. `unit_override` replaces the range's unit (law-param).
std::optional<std::string> range_problem(std::string_view name, double value,
                                         const std::string& label = {},
                                         const std::string& unit_override = {});

// The same check, throwing InputRangeError with that message.
void check_range(std::string_view name, double value, const std::string& label = {},
                 const std::string& unit_override = {});

}  // namespace regolith::model
