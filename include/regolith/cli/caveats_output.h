// How every command writes a result's caveats (util::Caveats), one way in each format:
//   JSON    "flags" (names), "messages" (one line each) and "warnings";
//   CSV     a `flags` cell (names joined by ';'), `messages` and `warnings` cells (joined by "; ");
//   table   a `flags` row (names joined by ';', or "none"), then "note: " and "warning: " lines
//           under the table;
//   figure  "flags: a, b" and "warning: ..." label lines (see caveat_label_lines).
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <vector>

#include "regolith/util/caveats.h"

namespace regolith::cli {

// Sets j["flags"] and j["messages"], and j["warnings"] when `with_warnings`.
void put_caveats(nlohmann::ordered_json& j, const util::Caveats& c, bool with_warnings = true);

std::string flags_cell(const util::Caveats& c);        // "a;b", or "none" (a table cell)
std::string messages_cell(const util::Caveats& c);     // "m1; m2" (a CSV cell, before quoting)
std::string warnings_cell(const util::Caveats& c);     // "w1; w2" (a CSV cell, before quoting)

// The lines printed under a table: "note: <message>" each, then "warning: <warning>" each.
std::string caveat_notes(const util::Caveats& c);

// The lines a figure carries: "flags: a, b" (when any), then "warning: <warning>" each; when
// more than `max_lines`, the last shown line counts the rest.
std::vector<std::string> caveat_label_lines(const util::Caveats& c, std::size_t max_lines);

}  // namespace regolith::cli
