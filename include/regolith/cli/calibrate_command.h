// `regolith calibrate`: f'_o, h', z'_1 (and alpha, eta) fitted to (Fr, z_stop / D) data, with
// covariance; the Table 1 laws fitted to the same data and ranked (docs/calibration.md).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace regolith::cli {

// The whole command; returns the exit status (0, 1 or 2).
int calibrate_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace regolith::cli
