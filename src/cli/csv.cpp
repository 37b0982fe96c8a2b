#include "regolith/cli/csv.h"

#include <algorithm>
#include <fstream>
#include <optional>
#include <thread>

#include "regolith/cli/errors.h"
#include "regolith/cli/output.h"

namespace regolith::cli {

namespace {
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split_quoted(const std::string& line) {
  std::vector<std::string> cells;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  cells.push_back(trim(cur));
  return cells;
}

// Cells of text[b, e): a fast path for the usual unquoted line, the general one otherwise.
std::vector<std::string> split_line(const std::string& text, std::size_t b, std::size_t e) {
  const char* p = text.data() + b;
  const char* end = text.data() + e;
  if (std::find(p, end, '"') != end) return split_quoted(text.substr(b, e - b));
  std::vector<std::string> cells;
  auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (true) {
    const char* comma = std::find(p, end, ',');
    const char* lo = p;
    const char* hi = comma;
    while (lo < hi && is_space(*lo)) ++lo;
    while (hi > lo && is_space(hi[-1])) --hi;
    cells.emplace_back(lo, hi);
    if (comma == end) break;
    p = comma + 1;
  }
  return cells;
}
}  // namespace

int CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

CsvTable parse_csv(const std::string& text, const std::string& source) {
  CsvTable t;
  t.source = source;
  // Line boundaries first (serial, memchr-fast), then the cells of the rows on every core: a
  // batch of 3e5 cases must not wait on one core to split its input.
  struct Line {
    std::size_t begin, end;
    int number;
  };
  std::vector<Line> lines;
  bool have_header = false;
  int line_no = 0;
  for (std::size_t pos = 0; pos < text.size();) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    ++line_no;
    std::size_t b = pos;
    while (b < end && (text[b] == ' ' || text[b] == '\t' || text[b] == '\r')) ++b;
    if (b < end && text[b] != '#') {
      if (!have_header) {
        t.header = split_line(text, pos, end);
        have_header = true;
      } else {
        lines.push_back({pos, end, line_no});
      }
    }
    pos = end + 1;
  }
  if (!have_header) throw InputError(source + " is empty: expected a header line and rows");

  const std::size_t n = lines.size();
  t.rows.resize(n);
  t.line_numbers.resize(n);
  const unsigned threads = n < 10000 ? 1u : std::max(1u, std::min(2u, std::thread::hardware_concurrency()));
  std::vector<std::optional<std::string>> errors(threads);
  auto work = [&](unsigned part) {
    for (std::size_t r = n * part / threads; r < n * (part + 1) / threads; ++r) {
      const Line& l = lines[r];
      t.rows[r] = split_line(text, l.begin, l.end);
      t.line_numbers[r] = l.number;
      if (t.rows[r].size() != t.header.size()) {
        errors[part] = source + " line " + std::to_string(l.number) + ": has " +
                       std::to_string(t.rows[r].size()) + " cells, the header has " +
                       std::to_string(t.header.size());
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned i = 1; i < threads; ++i) pool.emplace_back(work, i);
  work(0);
  for (auto& th : pool) th.join();
  for (const auto& e : errors)
    if (e) throw InputError(*e);   // parts are in line order: the first bad line is reported
  return t;
}

CsvTable read_csv_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f) throw InputError("--batch = " + path + " cannot be read");
  std::string text(static_cast<std::size_t>(f.tellg()), '\0');
  f.seekg(0);
  f.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (!f) throw InputError("--batch = " + path + " cannot be read");
  return parse_csv(text, path);
}

double parse_number_cell(const CsvTable& t, std::size_t row, int col) {
  const std::string& cell = t.rows[row][col];
  const auto v = parse_double(cell);
  if (!v)
    throw InputError(t.source + " line " + std::to_string(t.line_numbers[row]) + ": " +
                     t.header[col] + " = '" + cell + "' is not a number");
  return *v;
}

}  // namespace regolith::cli
