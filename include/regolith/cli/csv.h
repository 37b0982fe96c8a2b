// A small reader for the numeric case tables of --batch: a header line naming the columns, then
// one case per line. Written here because the rows must report their own line numbers and be
// split on every core, straight from the file's text (3e5 cases a second); no Debian-packaged
// CSV library offers both.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace regolith::cli {

struct CsvTable {
  struct Line {
    std::size_t begin, end;   // [begin, end) in text
    int number;               // 1-based line in the file
  };
  std::string source;                 // file name, for messages
  std::string text;                   // the whole file
  std::vector<std::string> header;
  std::vector<Line> lines;            // data lines (blank and '#' lines skipped)

  int column(const std::string& name) const;   // -1 when absent
  // The trimmed cells of data line r: views into text, or into `scratch` for a line with quoted
  // cells ("a,b"). Throws InputError naming the line when their count differs from the header's.
  void cells(std::size_t r, std::vector<std::string_view>& out,
             std::vector<std::string>& scratch) const;
};

// Reads a file, or standard input for "-" (throws InputError "FIELD = PATH ..." when it is a
// folder, missing or unreadable, and naming the file when it has no header).
CsvTable read_csv_file(const std::string& path, const std::string& field = "--batch");
// Lines end in LF or CRLF; a UTF-8 byte-order mark (what spreadsheets write) is skipped; UTF-16
// text, and a header separated by semicolons or tabs, are refused naming what was seen.
CsvTable parse_csv(std::string text, const std::string& source);

// A cell as a double; throws InputError "<source> line N: <column> = '<cell>' is not a number".
double parse_number_cell(const CsvTable& t, std::size_t row, int col, std::string_view cell);

}  // namespace regolith::cli
