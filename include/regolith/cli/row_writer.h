// One result row written as JSON members or as CSV cells by the same visitor: a command that
// prints a table of rows (cases, forecast) calls num, opt, count, str and flag once a column, in
// column order, on either writer. No NaN gets through (a NaN is a defect: it is reported naming
// the key); an unbounded quantity is null in JSON and inf in CSV; an empty optional, not
// applicable, is null in JSON and an empty CSV cell.
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "regolith/cli/output.h"

namespace regolith::cli {

// The last guard before a number is printed.
inline double printable(const char* key, double x) {
  if (std::isnan(x)) throw std::runtime_error(std::string("result ") + key + " is not a number (NaN)");
  return x;
}

struct JsonRow {
  nlohmann::ordered_json& j;
  void num(const char* k, double x) {
    if (std::isinf(printable(k, x))) j[k] = nullptr;
    else j[k] = x;
  }
  void opt(const char* k, std::optional<double> x) {
    if (x) num(k, *x);
    else j[k] = nullptr;
  }
  void count(const char* k, std::optional<long> n) {
    if (n) j[k] = *n;
    else j[k] = nullptr;
  }
  void str(const char* k, const std::string& s) { j[k] = s; }
  void flag(const char* k, bool b) { j[k] = b; }
};

struct CsvRow {
  std::string& out;
  bool first = true;   // false: the row already has cells (a second visitor continues it)
  void sep() {
    if (!first) out += ',';
    first = false;
  }
  void num(const char* k, double x) {
    sep();
    append_exact_number(out, printable(k, x));
  }
  void opt(const char* k, std::optional<double> x) {
    sep();
    if (x) append_exact_number(out, printable(k, *x));
  }
  void count(const char*, std::optional<long> n) {
    sep();
    if (n) out += std::to_string(*n);
  }
  void str(const char*, const std::string& s) {
    sep();
    append_csv_field(out, s);
  }
  void flag(const char*, bool b) {
    sep();
    out += b ? "true" : "false";
  }
};

}  // namespace regolith::cli
