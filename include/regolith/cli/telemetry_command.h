// `regolith telemetry`: an accelerometer trace to impact speed, peak deceleration, depth and
// duration with their uncertainties (docs/telemetry.md), optionally straight into the inversion.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace regolith::cli {

// The whole command; returns the exit status (0, 1 or 2).
int telemetry_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace regolith::cli
