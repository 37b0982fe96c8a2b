// `regolith forecast`: expected interval widths per mission case for a stated measurement
// accuracy, before the measurement is made (docs/forecast.md).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace regolith::cli {

int forecast_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace regolith::cli
