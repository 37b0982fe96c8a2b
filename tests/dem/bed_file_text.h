// Bed file text for the tests: the body after the checksum line, and a file of any version
// around a body with its checksum made to match (as a deliberate edit would leave it).
#pragma once

#include <cstdio>
#include <string>

#include "regolith/dem/bed.h"

namespace regolith::dem::testing {

inline std::string body_of(const std::string& text) {
  return text.substr(text.find('\n', text.find("# checksum")) + 1);
}

inline std::string with_checksum(int version, const std::string& body) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(bed_checksum(body, version)));
  return "# regolith dem bed v" + std::to_string(version) + "\n# checksum = fnv1a64:" + hex + "\n" + body;
}

// The text with the value of `key = ...` replaced and the checksum made to match.
inline std::string with_key(const std::string& text, const std::string& key, const std::string& value) {
  std::string body = body_of(text);
  const std::size_t at = body.find("\n" + key + " = ") + 1;
  body.replace(at, body.find('\n', at) - at, key + " = " + value);
  return with_checksum(bed_file_version(text), body);
}

}  // namespace regolith::dem::testing
