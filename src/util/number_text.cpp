#include "regolith/util/number_text.h"

#include <charconv>
#include <system_error>

namespace regolith::util {

std::optional<double> parse_double(std::string_view text) {
  double v = 0.0;
  const char* b = text.data();
  const char* e = b + text.size();
  // from_chars takes no leading '+': skip one, but not before a sign ("+-1" is no number).
  if (!text.empty() && *b == '+') {
    ++b;
    if (b != e && (*b == '-' || *b == '+')) return std::nullopt;
  }
  const auto r = std::from_chars(b, e, v);
  if (text.empty() || r.ec != std::errc() || r.ptr != e) return std::nullopt;
  return v;
}

}  // namespace regolith::util
