// Figures through gnuplot (Debian gnuplot-nox, pngcairo terminal): the script and its data go
// to gnuplot's standard input (data as inline blocks), the PNG to a temporary file renamed into
// place, so that a failed plot leaves no half-written figure.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace regolith::cli {

// Renders `script` (which plots the named data blocks, e.g. `$density`) to the PNG `path`.
// `blocks` are (name without '$', text rows). Throws InputError naming `field` when gnuplot is
// missing or fails (with its last message line).
void render_png(const std::string& path, const std::string& field, int width_px, int height_px,
                const std::vector<std::pair<std::string, std::string>>& blocks,
                const std::string& script);

}  // namespace regolith::cli
