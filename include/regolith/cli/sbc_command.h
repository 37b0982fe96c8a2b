// `regolith sbc`: the simulation-based calibration table of the inversion (docs/inversion.md).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace regolith::cli {

int sbc_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace regolith::cli
