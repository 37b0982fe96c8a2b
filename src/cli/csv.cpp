#include "regolith/cli/csv.h"

#include <algorithm>
#include <charconv>

#include "regolith/cli/errors.h"
#include "regolith/util/input_file.h"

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

namespace {
// What a spreadsheet writes in front of UTF-8 text; it is no part of the first column's name.
constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";

void reject_utf16(std::string_view text, const std::string& source) {
  if (text.size() >= 2 && ((text[0] == '\xFF' && text[1] == '\xFE') ||
                           (text[0] == '\xFE' && text[1] == '\xFF')))
    throw InputError(source + " is UTF-16 text (a spreadsheet's \"Unicode text\"); save it as "
                     "CSV UTF-8, comma-separated");
}

// A header read as one column whose name holds a semicolon or a tab is a file of another
// dialect (a spreadsheet set to a decimal comma writes ';'): name the separator seen, since no
// column name of ours holds one.
void reject_other_separator(const std::vector<std::string>& header, int line_no,
                            const std::string& source) {
  if (header.size() != 1) return;
  const std::string& h = header[0];
  const char* seen = h.find(';') != std::string::npos    ? "';' (semicolon)"
                     : h.find('\t') != std::string::npos ? "a tab"
                                                         : nullptr;
  if (!seen) return;
  throw InputError(source + " line " + std::to_string(line_no) +
                   ": the header is read as one column; its names are separated by " + seen +
                   ", but the file must be comma-separated (numbers with a decimal point)");
}
}  // namespace

CsvTable parse_csv(std::string text, const std::string& source) {
  CsvTable t;
  t.source = source;
  reject_utf16(text, source);
  if (std::string_view(text).substr(0, kUtf8Bom.size()) == kUtf8Bom) text.erase(0, kUtf8Bom.size());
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
        reject_other_separator(t.header, line_no, source);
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

CsvTable read_csv_file(const std::string& path, const std::string& field) {
  std::string text = util::read_input_file(path, field, /*allow_stdin=*/true);
  return parse_csv(std::move(text), path == "-" ? std::string("standard input") : path);
}

double parse_number_cell(const CsvTable& t, std::size_t row, int col, std::string_view cell) {
  auto fail = [&](const char* why) {
    throw InputError(t.source + " line " + std::to_string(t.lines[row].number) + ": " +
                     t.header[col] + " = '" + std::string(cell) + "' " + why);
  };
  std::string_view s = cell;
  if (s.size() > 1 && s[0] == '+' && s[1] != '+' && s[1] != '-') s.remove_prefix(1);
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ptr != s.data() + s.size() || s.empty()) fail("is not a number");
  if (r.ec == std::errc::result_out_of_range)
    fail("is out of the range of a double (magnitude up to 1.8e308, down to 4.9e-324, or 0)");
  if (r.ec != std::errc()) fail("is not a number");
  return v;   // inf and nan included, for the range checks to name
}

}  // namespace regolith::cli
