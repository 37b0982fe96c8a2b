// The inputs of `regolith invert`, read the same way from command-line flags and from the rows
// of a --batch file (columns named like the flags, with '_' for '-'), so that both give the same
// checks and the same messages, each naming its flag or its file, line and column.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "regolith/inversion/grid_posterior.h"
#include "regolith/inversion/joint_model.h"

namespace regolith::cli {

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

// One impact: projectile, speed, observations. Throws InputError naming the field.
inversion::Impact read_impact(const FieldSource& src, const std::string& label,
                              double gravity_mps2);

// The site-level settings: what is solved for, the known property, priors, gravity and the
// constants with their sigmas. The impacts are left empty.
inversion::SiteProblem read_site(const FieldSource& src);

// True when the problem is the single-impact, one-parameter case the specialized grid handles
// (nuisances: speed and the known property only), and its Problem.
bool is_single_impact_problem(const inversion::SiteProblem& s);
inversion::Problem single_impact_problem(const inversion::SiteProblem& s);

}  // namespace regolith::cli
