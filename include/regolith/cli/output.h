// Number formatting and file output shared by the commands.
#pragma once

#include <boost/program_options.hpp>

#include <initializer_list>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "regolith/util/number_text.h"

namespace regolith::cli {

enum class Format { table, markdown, json, csv };
Format parse_format(const std::string& s);   // throws InputError naming --format

// Parses a whole string as a double ("inf" and "nan" included, for the range checks to name);
// nothing when it is not a number (util/number_text.h).
using util::parse_double;

// A flag's value; throws InputError "--FLAG = 'TEXT' is not a number".
double parse_flag_number(const std::string& flag, const std::string& text);

// A flag's whole-number value in [lo, hi]; throws InputError naming the flag and the range.
long long parse_flag_integer(const std::string& flag, const std::string& text, double lo, double hi);

// Parses a command's flags into vm. On a parser error (unknown flag, missing value) writes one
// line "regolith COMMAND: ..." to err and returns false (the caller exits 2). `positional` names
// the bare arguments (e.g. a data file), when the command takes any.
bool parse_command_line(const std::string& command, const std::vector<std::string>& args,
                        const boost::program_options::options_description& desc,
                        boost::program_options::variables_map& vm, std::ostream& err,
                        const boost::program_options::positional_options_description* positional =
                            nullptr);

// Shortest decimal form that reads back to the same double (what CSV and JSON carry); "inf" for
// +infinity (CSV), "-inf" for -infinity. Never called with NaN (asserted).
std::string exact_number(double v);
void append_exact_number(std::string& out, double v);

// One CSV data row of numbers in the exact form above, comma-separated, ending in a newline.
void append_csv_row(std::string& out, std::initializer_list<double> values);

// A rounded form for people: `digits` significant digits, "inf" spelled as given.
std::string rounded_number(double v, int digits = 4);

// The CSV header of a row visitor (a command's visit function calls num, opt, count, str or flag
// with each key and its value): the keys, comma-separated, whatever the values. `first` false
// continues a header already begun.
struct CsvHeaderRow {
  std::string& out;
  bool first = true;
  void key(const char* k) {
    if (!first) out += ',';
    first = false;
    out += k;
  }
  template <class T> void num(const char* k, const T&) { key(k); }
  template <class T> void opt(const char* k, const T&) { key(k); }
  template <class T> void count(const char* k, const T&) { key(k); }
  template <class T> void str(const char* k, const T&) { key(k); }
  template <class T> void flag(const char* k, const T&) { key(k); }
};

// CSV field: quoted when it holds a comma, quote or line break.
std::string csv_field(const std::string& s);
void append_csv_field(std::string& out, std::string_view s);

// Plain text table with aligned columns; markdown when `markdown` is set.
std::string render_table(const std::vector<std::string>& header,
                         const std::vector<std::vector<std::string>>& rows, bool markdown);

}  // namespace regolith::cli
