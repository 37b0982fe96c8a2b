// Figures through gnuplot (Debian gnuplot-nox, pngcairo terminal): the script and its data go
// to gnuplot's standard input (data as inline blocks); the PNG is drawn into the output
// transaction's staging file, so that a failed plot, or a failure of another output, leaves no
// figure.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace regolith::util {
class OutputTransaction;
}

namespace regolith::cli {

// A missing or failing external tool (exit 1, DESIGN "Command-line contract").
struct ToolError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Renders `script` (which plots the named data blocks, e.g. `$density`) for the PNG `path`,
// declared in `outputs`; the figure is put in place when `outputs` commits. `blocks` are (name
// without '$', text rows). Throws ToolError naming `field` when gnuplot is missing or fails
// (with its last message line).
void render_png(util::OutputTransaction& outputs, const std::string& path, const std::string& field,
                int width_px, int height_px,
                const std::vector<std::pair<std::string, std::string>>& blocks,
                const std::string& script);

}  // namespace regolith::cli
