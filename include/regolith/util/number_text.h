// A number read from a user's text the one way every reader does it: the whole string, a
// leading '+' allowed, "inf" and "nan" read (so that the range checks can name them).
#pragma once

#include <optional>
#include <string_view>

namespace regolith::util {

// Nothing when `text` is not a number as a whole ("9.81abc", "0.1 mm", "", "+-1").
std::optional<double> parse_double(std::string_view text);

}  // namespace regolith::util
