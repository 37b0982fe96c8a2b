// `regolith dem prepare | impact | sweep`: the embedded DEM (docs/dem.md).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace regolith::cli {

// args: the words after "dem". Exit codes as every command (0, 1, 2); 130 when interrupted by
// SIGINT (the outputs written so far are complete and consistent).
int dem_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace regolith::cli
