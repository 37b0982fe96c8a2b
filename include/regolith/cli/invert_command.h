// `regolith invert`: the friction angle or bulk density from a measured penetration depth (and
// optionally a collision duration), with credible intervals (docs/inversion.md).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace regolith::cli {

// The whole command; returns the exit status (0, 1 or 2).
int invert_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace regolith::cli
