#include "regolith/cli/csv.h"

#include <algorithm>
#include <fstream>

#include "regolith/cli/errors.h"
#include "regolith/cli/output.h"

namespace regolith::cli {

namespace {
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::string_view trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && is_space(s[b])) ++b;
  while (e > b && is_space(s[e - 1])) --e;
  return s.substr(b, e - b);
}

// The general path: quoted cells, with "" for a quote inside them.
void split_quoted(std::string_view line, std::vector<std::string>& scratch) {
  scratch.clear();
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
      scratch.emplace_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  scratch.emplace_back(trim(cur));
}

void split(std::string_view line, std::vector<std::string_view>& out,
           std::vector<std::string>& scratch) {
  out.clear();
  if (line.find('"') != std::string_view::npos) {
    split_quoted(line, scratch);
    for (const auto& s : scratch) out.emplace_back(s);
    return;
  }
  while (true) {
    const std::size_t comma = line.find(',');
    out.push_back(trim(line.substr(0, comma)));
    if (comma == std::string_view::npos) return;
    line.remove_prefix(comma + 1);
  }
}
}  // namespace

int CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

void CsvTable::cells(std::size_t r, std::vector<std::string_view>& out,
                     std::vector<std::string>& scratch) const {
  const Line& l = lines[r];
  split(std::string_view(text).substr(l.begin, l.end - l.begin), out, scratch);
  if (out.size() != header.size())
    throw InputError(source + " line " + std::to_string(l.number) + ": has " +
                     std::to_string(out.size()) + " cells, the header has " +
                     std::to_string(header.size()));
}

CsvTable parse_csv(std::string text, const std::string& source) {
  CsvTable t;
  t.source = source;
  t.text = std::move(text);
  const std::string_view all(t.text);
  bool have_header = false;
  int line_no = 0;
  for (std::size_t pos = 0; pos < all.size();) {
    std::size_t end = all.find('\n', pos);
    if (end == std::string_view::npos) end = all.size();
    ++line_no;
    const std::string_view line = trim(all.substr(pos, end - pos));
    if (!line.empty() && line[0] != '#') {
      if (!have_header) {
        std::vector<std::string_view> cells;
        std::vector<std::string> scratch;
        split(all.substr(pos, end - pos), cells, scratch);
        for (auto c : cells) t.header.emplace_back(c);
        have_header = true;
      } else {
        t.lines.push_back({pos, end, line_no});
      }
    }
    pos = end + 1;
  }
  if (!have_header) throw InputError(source + " is empty: expected a header line and rows");
  return t;
}

CsvTable read_csv_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f) throw InputError("--batch = " + path + " cannot be read");
  std::string text(static_cast<std::size_t>(f.tellg()), '\0');
  f.seekg(0);
  f.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (!f) throw InputError("--batch = " + path + " cannot be read");
  return parse_csv(std::move(text), path);
}

double parse_number_cell(const CsvTable& t, std::size_t row, int col, std::string_view cell) {
  const auto v = parse_double(cell);
  if (!v)
    throw InputError(t.source + " line " + std::to_string(t.lines[row].number) + ": " +
                     t.header[col] + " = '" + std::string(cell) + "' is not a number");
  return *v;
}

}  // namespace regolith::cli
