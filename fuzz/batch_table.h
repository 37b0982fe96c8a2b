// The table reader of `predict --batch` and `invert --batch`, driven as the commands drive it:
// parse the text, split every data line into cells (the count checked against the header's),
// and read the numeric columns the command knows. What a row then means (ranges, paths) is the
// command's own validation.
#pragma once

#include <string>
#include <vector>

#include "fuzz_common.h"
#include "regolith/cli/csv.h"
#include "regolith/cli/errors.h"

namespace regolith::fuzz {

inline void drive_batch_table(const std::uint8_t* data, std::size_t size,
                              const std::vector<std::string>& numeric_columns) {
  try {
    const cli::CsvTable t = cli::parse_csv(text_of(data, size), "fuzz.csv");
    std::vector<int> cols;
    for (const auto& name : numeric_columns)
      if (const int c = t.column(name); c >= 0) cols.push_back(c);
    std::vector<std::string_view> cells;
    std::vector<std::string> scratch;
    for (std::size_t r = 0; r < t.lines.size(); ++r) {
      t.cells(r, cells, scratch);
      if (cells.size() != t.header.size()) finding("cells() returned a row of another width");
      for (int c : cols) {
        if (cells[c].empty()) continue;   // a flag fills an empty cell
        const double v = cli::parse_number_cell(t, r, c, cells[c]);
        if (std::isnan(v) && !spells_nan(cells[c])) finding("NaN from cell '" + std::string(cells[c]) + "'");
      }
    }
  } catch (const cli::InputError&) {
  }
}

}  // namespace regolith::fuzz
