// A small reader for the numeric case tables of --batch: a header line naming the columns, then
// one case per line. Written here because the rows must report their own line numbers and
// parse fast enough for 3e5 cases a second; no Debian-packaged CSV library offers both.
#pragma once

#include <string>
#include <vector>

namespace regolith::cli {

struct CsvTable {
  std::string source;                          // file name, for messages
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  // cells as written (trimmed)
  std::vector<int> line_numbers;               // 1-based line of each row in the file
  int column(const std::string& name) const;   // -1 when absent
};

// Reads a file (throws InputError naming the file when it cannot be read, is empty, or a row has
// a different number of cells than the header). Blank lines and lines starting with '#' are
// skipped. Quoted cells ("a,b") are honoured.
CsvTable read_csv_file(const std::string& path);
CsvTable parse_csv(const std::string& text, const std::string& source);

// A cell as a finite or infinite double; throws InputError "<source> line N: <column> = <cell> is
// not a number" otherwise.
double parse_number_cell(const CsvTable& t, std::size_t row, int col);

}  // namespace regolith::cli
