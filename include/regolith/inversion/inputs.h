// The inputs of an inversion, read the same way from command-line flags, from the rows of a
// --batch file (columns named like the flags, with '_' for '-') and from Python's keywords, so
// that all give the same checks, defaults and derived numbers, and the same messages, each
// naming its flag, its keyword, or its file, line and column. Bad input throws util::InputError.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "regolith/inversion/grid_posterior.h"
#include "regolith/inversion/joint_model.h"

namespace regolith::inversion {

// Where the values come from: `get("depth-sigma")` is the text of --depth-sigma or of the row's
// depth_sigma cell (nothing when absent or empty); `name("depth-sigma")` names it in a message.
struct FieldSource {
  std::function<std::optional<std::string>(const std::string& key)> get;
  std::function<std::string(const std::string& key)> name;
};

// The keys an impact row or the command line may carry, with their help text (SI units).
struct InputKey {
  const char* key;
  const char* help;
  bool site_level;   // shared by every impact of a site (must agree across its rows)
};
const std::vector<InputKey>& invert_input_keys();

// The accepted range of a number `invert` reads (key as the flag, without "--"): [lo, hi] in
// `unit`, and for a quantity that may carry a sigma, the largest sigma as a fraction of the value
// (0: no such bound). Keys without an entry are only checked for being numbers, finite, positive.
// Derived numbers are checked against the entry of what they stand for: the projectile density
// m / (pi D^3 / 6) against "projectile-density", v / sqrt(g D) against "froude".
struct AcceptedRange {
  const char* key;
  double lo, hi;
  const char* unit;
  double sigma_of_value;
};
const std::vector<AcceptedRange>& invert_accepted_ranges();

// One impact: projectile, speed, observations. Throws InputError naming the field. With --area
// and no --diameter, the diameter is the effective D' = 2 sqrt(A / pi) (paper Sect. 4.3), as in
// predict; `diameter_from_area` (when given) says so.
Impact read_impact(const FieldSource& src, const std::string& label, double gravity_mps2,
                   bool* diameter_from_area = nullptr);

// The site-level settings: what is solved for, the known property, priors, gravity and the
// constants with their sigmas. The impacts are left empty.
SiteProblem read_site(const FieldSource& src);

}  // namespace regolith::inversion
