#include "regolith/integrate/trajectory.h"

namespace regolith::integrate {

std::string Options::check() const {
  if (!(rtol > 0.0 && rtol < 1.0)) return "rtol must lie in (0, 1)";
  if (!(atol > 0.0 && std::isfinite(atol))) return "atol must be a finite number > 0";
  if (!(initial_step > 0.0 && std::isfinite(initial_step)))
    return "initial_step must be a finite number > 0";
  if (max_steps < 1) return "max_steps must be >= 1";
  if (!(t_max > 0.0)) return "t_max must be > 0";
  if (!(z_max > 0.0)) return "z_max must be > 0";
  return {};
}

const char* termination_name(Termination t) {
  switch (t) {
    case Termination::stopped: return "stopped";
    case Termination::never_moved: return "never_moved";
    case Termination::depth_limit: return "depth_limit";
    case Termination::time_limit: return "time_limit";
    case Termination::step_cap: return "step_cap";
    case Termination::step_failure: return "step_failure";
    case Termination::non_finite: return "non_finite";
  }
  return "?";
}

}  // namespace regolith::integrate
