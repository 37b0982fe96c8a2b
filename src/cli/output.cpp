#include "regolith/cli/output.h"

#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <ostream>
#include <sstream>

#include "regolith/cli/errors.h"

namespace regolith::cli {

Format parse_format(const std::string& s) {
  if (s == "table") return Format::table;
  if (s == "markdown") return Format::markdown;
  if (s == "json") return Format::json;
  if (s == "csv") return Format::csv;
  throw InputError("--format = " + s + " is not accepted: use table, markdown, json or csv");
}

bool parse_command_line(const std::string& command, const std::vector<std::string>& args,
                        const boost::program_options::options_description& desc,
                        boost::program_options::variables_map& vm, std::ostream& err,
                        const boost::program_options::positional_options_description* positional) {
  namespace po = boost::program_options;
  try {
    po::command_line_parser parser(args);
    parser.options(desc);
    if (positional) parser.positional(*positional);
    po::store(parser.run(), vm);
    po::notify(vm);
    return true;
  } catch (const po::error& e) {
    err << "regolith " << command << ": " << e.what() << " (see regolith " << command
        << " --help; negative numbers as --flag=-1)\n";
    return false;
  }
}

double parse_flag_number(const std::string& flag, const std::string& text) {
  if (const auto v = parse_double(text)) return *v;
  throw InputError("--" + flag + " = '" + text + "' is not a number");
}

long long parse_flag_integer(const std::string& flag, const std::string& text, double lo, double hi) {
  const double v = parse_flag_number(flag, text);
  if (!(v >= lo && v <= hi && v == std::floor(v)))
    throw InputError("--" + flag + " = " + text + " is out of range: must be an integer in [" +
                     exact_number(lo) + ", " + exact_number(hi) + "]");
  return static_cast<long long>(v);
}

void append_exact_number(std::string& out, double v) {
  assert(!std::isnan(v));
  if (std::isinf(v)) {
    out += v > 0 ? "inf" : "-inf";
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);   // shortest round-trip form
  out.append(buf, r.ptr);
}

void append_csv_row(std::string& out, std::initializer_list<double> values) {
  bool first = true;
  for (double v : values) {
    if (!first) out += ',';
    append_exact_number(out, v);
    first = false;
  }
  out += '\n';
}

std::string exact_number(double v) {
  std::string s;
  append_exact_number(s, v);
  return s;
}

std::string rounded_number(double v, int digits) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

void append_csv_field(std::string& out, std::string_view s) {
  bool plain = true;
  for (char c : s) plain = plain && c != ',' && c != '"' && c != '\n' && c != '\r';
  if (plain) {
    out += s;
    return;
  }
  out += '"';
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

std::string csv_field(const std::string& s) {
  std::string q;
  append_csv_field(q, s);
  return q;
}

std::string render_table(const std::vector<std::string>& header,
                         const std::vector<std::vector<std::string>>& rows, bool markdown) {
  std::vector<std::size_t> width(header.size());
  for (std::size_t c = 0; c < header.size(); ++c) width[c] = header[c].size();
  for (const auto& r : rows)
    for (std::size_t c = 0; c < r.size() && c < width.size(); ++c)
      width[c] = std::max(width[c], r[c].size());
  std::ostringstream os;
  auto line = [&](const std::vector<std::string>& cells) {
    if (markdown) os << "| ";
    for (std::size_t c = 0; c < width.size(); ++c) {
      const std::string& cell = c < cells.size() ? cells[c] : std::string();
      os << cell << std::string(width[c] - cell.size(), ' ');
      if (c + 1 < width.size()) os << (markdown ? " | " : "  ");
    }
    os << (markdown ? " |\n" : "\n");
  };
  line(header);
  if (markdown) {
    os << "|";
    for (std::size_t c = 0; c < width.size(); ++c) os << std::string(width[c] + 2, '-') << "|";
    os << "\n";
  }
  for (const auto& r : rows) line(r);
  return os.str();
}

}  // namespace regolith::cli
