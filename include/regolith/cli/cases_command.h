// `regolith cases`: the mission-case table from case files (docs/mission-cases.md).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace regolith::cli {

// The whole command; returns the exit status (0, 1 or 2).
int cases_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace regolith::cli
