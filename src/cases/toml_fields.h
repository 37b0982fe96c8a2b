// Reading the fields of one TOML table with one-line errors that name the file, the line and the
// dotted field (toml11 values carry their source location). Private to the cases layer.
#pragma once

#include <toml.hpp>

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "regolith/cases/case_file.h"

namespace regolith::cases::detail {

using Value = toml::value;

class TableReader {
 public:
  // `table` must be a TOML table; `prefix` is its dotted name ("" for the root).
  TableReader(const Value& table, std::string file, std::string prefix);

  // Throws CaseFileError "FILE line N: FIELD: MESSAGE" at the value of `key` (or at the table
  // when the key is absent).
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
  [[noreturn]] void fail_at(const Value& v, const std::string& field,
                            const std::string& message) const;

  bool has(const std::string& key) const;
  const Value& get(const std::string& key);   // required; marks the key read
  const Value* find(const std::string& key);  // optional; marks the key read

  std::string required_string(const std::string& key);
  std::optional<std::string> optional_string(const std::string& key);
  std::optional<bool> optional_bool(const std::string& key);
  double required_number(const std::string& key);   // integer or float, finite
  // A value that must be a number: finite, its literal within the range of a double (or of a
  // 64-bit integer). Throws at the value, naming `field`.
  double number_value(const Value& v, const std::string& field) const;
  std::optional<double> optional_number(const std::string& key);
  TableReader sub_table(const std::string& key);

  // A quantity: an inline table {value, unit, source, assumption, note}. `unit` is the only unit
  // accepted (the schema fixes one per field); `range` is the accepted range of the value.
  enum class Range { positive, non_negative, angle };
  Sourced quantity(const std::string& key, const std::string& unit, Range range);
  // The same, also taking `sigma` (>= 0) and `min` and `max` (together, min <= value <= max).
  Sourced quantity_with_spread(const std::string& key, const std::string& unit, Range range);
  std::optional<Sourced> optional_quantity(const std::string& key, const std::string& unit,
                                           Range range);
  // A range quantity {min, max, unit, source, assumption, note}; `value` alone means min = max.
  SourcedRange range_quantity(const std::string& key, const std::string& unit, Range range);

  // Throws at the first key that is not in `accepted` and no reader asked for, listing the
  // accepted keys. Callable before the accepted keys are read.
  void reject_unknown(const std::vector<std::string>& accepted) const;

  std::string field(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  const std::string& file() const { return file_; }
  int line() const;

 private:
  Sourced read_quantity(const std::string& key, const std::string& unit, Range range, bool spread);
  void check_range(const Value& v, const std::string& field, double x, Range range) const;
  const Value& table_;
  std::string file_, prefix_;
  std::set<std::string> read_;
};

// Parses a whole file; a file that is a folder, missing or unreadable, larger or more deeply
// nested than any file of the schemas, and a syntax error become a CaseFileError naming the file
// (and the line).
Value parse_file(const std::string& path);
Value parse_text(const std::string& text, const std::string& path);

// Checks the root's `schema` key against the accepted names, oldest first; returns the version
// (1 for the first name).
int check_schema(TableReader& root, const std::vector<std::string>& accepted);

}  // namespace regolith::cases::detail
