// `regolith sensitivity`: the paper's Fig. 11 and Fig. 12 curves as CSV, and as PNG with --plot
// (gnuplot pngcairo); --observed-depth reads a measured depth off them.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace regolith::cli {

// The whole command; returns the exit status (0, 1 or 2).
int sensitivity_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace regolith::cli
