#include "toml_fields.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "regolith/model/parameters.h"
#include "regolith/util/errors.h"
#include "regolith/util/input_file.h"

namespace regolith::cases::detail {

namespace {

std::string type_name(const Value& v) {
  switch (v.type()) {
    case toml::value_t::boolean: return "a boolean";
    case toml::value_t::integer: return "an integer";
    case toml::value_t::floating: return "a number";
    case toml::value_t::string: return "a string";
    case toml::value_t::array: return "an array";
    case toml::value_t::table: return "a table";
    case toml::value_t::empty: return "empty";
    default: return "a date or time";
  }
}

// The literal of a number as the file spells it, without TOML's digit separators.
std::string literal_text(const Value& v) {
  const auto& loc = v.location();
  const std::string& line = loc.line_str();
  const std::size_t at = loc.column() > 0 ? loc.column() - 1 : 0;
  std::string s = at < line.size() ? line.substr(at, loc.region()) : std::string();
  s.erase(std::remove(s.begin(), s.end(), '_'), s.end());
  return s;
}

std::string where(const std::string& file, int line) {
  return file + " line " + std::to_string(line);
}

// First line of a toml11 message, without its "[error] " tag.
std::string first_line(const std::string& s) {
  std::string l = s.substr(0, s.find('\n'));
  const std::string tag = "[error] ";
  if (l.rfind(tag, 0) == 0) l = l.substr(tag.size());
  return l;
}

}  // namespace

TableReader::TableReader(const Value& table, std::string file, std::string prefix)
    : table_(table), file_(std::move(file)), prefix_(std::move(prefix)) {}

int TableReader::line() const {
  return static_cast<int>(table_.location().line());
}

void TableReader::fail(const std::string& key, const std::string& message) const {
  if (table_.is_table()) {
    const auto& t = table_.as_table();
    const auto it = t.find(key);
    if (it != t.end()) fail_at(it->second, field(key), message);
  }
  throw CaseFileError(where(file_, line()) + ": " + field(key) + ": " + message);
}

void TableReader::fail_at(const Value& v, const std::string& f, const std::string& message) const {
  throw CaseFileError(where(file_, static_cast<int>(v.location().line())) + ": " + f + ": " +
                      message);
}

bool TableReader::has(const std::string& key) const {
  return table_.as_table().count(key) > 0;
}

const Value* TableReader::find(const std::string& key) {
  const auto& t = table_.as_table();
  const auto it = t.find(key);
  if (it == t.end()) return nullptr;
  read_.insert(key);
  return &it->second;
}

const Value& TableReader::get(const std::string& key) {
  const Value* v = find(key);
  if (!v) fail(key, "is required");
  return *v;
}

std::optional<std::string> TableReader::optional_string(const std::string& key) {
  const Value* v = find(key);
  if (!v) return std::nullopt;
  if (!v->is_string()) fail_at(*v, field(key), "is " + type_name(*v) + "; expected a string");
  return v->as_string().str;
}

std::string TableReader::required_string(const std::string& key) {
  get(key);
  std::string s = *optional_string(key);
  if (s.empty()) fail(key, "is empty; expected a non-empty string");
  return s;
}

std::optional<bool> TableReader::optional_bool(const std::string& key) {
  const Value* v = find(key);
  if (!v) return std::nullopt;
  if (!v->is_boolean()) fail_at(*v, field(key), "is " + type_name(*v) + "; expected true or false");
  return v->as_boolean();
}

double TableReader::number_value(const Value& v, const std::string& f) const {
  if (!v.is_integer() && !v.is_floating())
    fail_at(v, f, "is " + type_name(v) + "; expected a number");
  // toml11 reads with a stream, which clamps an out-of-range literal to the largest value (or
  // rounds it to 0) without a word: read the literal itself again.
  const std::string literal = literal_text(v);
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(literal.c_str(), &end);
  const bool whole = !literal.empty() && end == literal.c_str() + literal.size();
  if (v.is_floating()) {
    if (whole && errno == ERANGE && (std::isinf(x) || x == 0.0))
      fail_at(v, f, literal + " is out of the range of a double (magnitude up to 1.8e308, "
                    "down to 4.9e-324, or 0)");
    const double got = v.as_floating();
    if (!std::isfinite(got)) fail_at(v, f, "= " + model::message_number(got) + " is not finite");
    return got;
  }
  const auto got = v.as_integer();
  if (got == std::numeric_limits<toml::integer>::max() ||
      got == std::numeric_limits<toml::integer>::min()) {
    // TOML's prefixes 0x, 0o and 0b are the bases 16, 8 and 2.
    int base = 10;
    std::string digits = literal;
    if (digits.size() > 2 && digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'o' || digits[1] == 'b')) {
      base = digits[1] == 'x' ? 16 : digits[1] == 'o' ? 8 : 2;
      digits.erase(0, 2);
    }
    errno = 0;
    std::strtoll(digits.c_str(), &end, base);
    if (errno == ERANGE)
      fail_at(v, f, literal + " is out of the range of a 64-bit integer (write it as a "
                    "float, e.g. 1e19)");
  }
  return static_cast<double>(got);
}

std::optional<double> TableReader::optional_number(const std::string& key) {
  const Value* v = find(key);
  if (!v) return std::nullopt;
  return number_value(*v, field(key));
}

double TableReader::required_number(const std::string& key) {
  get(key);
  return *optional_number(key);
}

TableReader TableReader::sub_table(const std::string& key) {
  const Value& v = get(key);
  if (!v.is_table()) fail_at(v, field(key), "is " + type_name(v) + "; expected a table");
  return TableReader(v, file_, field(key));
}

void TableReader::check_range(const Value& v, const std::string& f, double x, Range range) const {
  const std::string value = "value = " + model::message_number(x);
  switch (range) {
    case Range::positive:
      if (!(x > 0.0)) fail_at(v, f, value + " is out of range: must be > 0");
      break;
    case Range::non_negative:
      if (!(x >= 0.0)) fail_at(v, f, value + " is out of range: must be >= 0");
      break;
    case Range::angle:
      if (!(x > 0.0 && x < 90.0)) fail_at(v, f, value + " is out of range: must lie in (0, 90) deg");
      break;
  }
}

namespace {
// Unit, source, assumption and note of a quantity table.
template <class Q>
void read_provenance(TableReader& q, const std::string& unit, Q& out) {
  const Value& u = q.get("unit");
  const std::optional<std::string> got = q.optional_string("unit");
  if (*got != unit)
    q.fail_at(u, q.field("unit"), "unit = '" + *got + "' is not accepted; use '" + unit + "'");
  out.source = q.required_string("source");
  out.assumption = q.optional_bool("assumption").value_or(false);
  out.note = q.optional_string("note").value_or("");
}
}  // namespace

std::optional<Sourced> TableReader::optional_quantity(const std::string& key,
                                                      const std::string& unit, Range range) {
  if (!has(key)) return std::nullopt;
  return quantity(key, unit, range);
}

Sourced TableReader::quantity(const std::string& key, const std::string& unit, Range range) {
  return read_quantity(key, unit, range, false);
}

Sourced TableReader::quantity_with_spread(const std::string& key, const std::string& unit,
                                          Range range) {
  return read_quantity(key, unit, range, true);
}

Sourced TableReader::read_quantity(const std::string& key, const std::string& unit, Range range,
                                   bool spread) {
  const Value& v = get(key);
  if (!v.is_table())
    fail_at(v, field(key), "is " + type_name(v) + "; expected { value = ..., unit = \"" + unit +
                               "\", source = \"...\" }");
  TableReader q(v, file_, field(key));
  Sourced s;
  s.value = q.required_number("value");
  read_provenance(q, unit, s);
  check_range(q.get("value"), q.field("value"), s.value, range);
  if (!spread) {
    q.reject_unknown({"value", "unit", "source", "assumption", "note"});
    return s;
  }
  if (q.has("sigma")) {
    s.sigma = q.required_number("sigma");
    check_range(q.get("sigma"), q.field("sigma"), *s.sigma, Range::non_negative);
  }
  if (q.has("min") != q.has("max"))
    q.fail(q.has("min") ? "max" : "min", std::string("is required with ") + (q.has("min") ? "min" : "max"));
  if (q.has("min")) {
    s.min = q.required_number("min");
    s.max = q.required_number("max");
    check_range(q.get("min"), q.field("min"), *s.min, range);
    check_range(q.get("max"), q.field("max"), *s.max, range);
    if (!(*s.min <= s.value && s.value <= *s.max))
      q.fail("min", "min = " + model::message_number(*s.min) + " and max = " +
                        model::message_number(*s.max) + " must hold value = " +
                        model::message_number(s.value) + " (min <= value <= max)");
  }
  q.reject_unknown({"value", "sigma", "min", "max", "unit", "source", "assumption", "note"});
  return s;
}

SourcedRange TableReader::range_quantity(const std::string& key, const std::string& unit,
                                         Range range) {
  const Value& v = get(key);
  if (!v.is_table())
    fail_at(v, field(key), "is " + type_name(v) + "; expected { min = ..., max = ..., unit = \"" +
                               unit + "\", source = \"...\" }");
  TableReader q(v, file_, field(key));
  SourcedRange r;
  if (q.has("value")) {
    if (q.has("min") || q.has("max"))
      q.fail("value", "give either value or min and max, not both");
    r.min = r.max = q.required_number("value");
    check_range(q.get("value"), q.field("value"), r.min, range);
  } else {
    r.min = q.required_number("min");
    r.max = q.required_number("max");
    check_range(q.get("min"), q.field("min"), r.min, range);
    check_range(q.get("max"), q.field("max"), r.max, range);
    if (r.min > r.max)
      q.fail("min", "min = " + model::message_number(r.min) + " exceeds max = " +
                        model::message_number(r.max));
  }
  read_provenance(q, unit, r);
  q.reject_unknown({"value", "min", "max", "unit", "source", "assumption", "note"});
  return r;
}

void TableReader::reject_unknown(const std::vector<std::string>& accepted) const {
  // The table is a hash map: of several unknown keys the first in the file is reported, so that
  // the message does not depend on the hash order.
  const std::string* first_key = nullptr;
  const Value* first_value = nullptr;
  for (const auto& [key, value] : table_.as_table()) {
    if (read_.count(key)) continue;
    bool known = false;
    for (const auto& a : accepted) known = known || a == key;
    if (known) continue;   // an accepted key its reader has not reached yet
    if (!first_value || value.location().line() < first_value->location().line()) {
      first_key = &key;
      first_value = &value;
    }
  }
  if (!first_value) return;
  std::string list;
  for (const auto& a : accepted) list += (list.empty() ? "" : ", ") + a;
  fail_at(*first_value, field(*first_key), "is not a known key; accepted: " + list);
}

namespace {

// Bounds that the schemas allow many times over, checked before toml11 sees the text: its parse
// time grows with the values on a line times the line's length (each value keeps a copy of its
// line), so that a 1 MB array on one line takes minutes; and its parser recurses once per level
// of nesting.
constexpr std::size_t kMaxTomlBytes = 64 * 1024;   // forty times the largest shipped file
constexpr std::size_t kMaxLineBytes = 4096;        // ten times the longest shipped line (a note)
constexpr int kMaxNesting = 4;                      // the covariance: an array of arrays
constexpr int kMaxArrayValues = 16;                 // the covariance: 3 rows of 3

[[noreturn]] void reject(const std::string& path, int line, const std::string& what) {
  throw CaseFileError(where(path, line) + ": " + what);
}

// The offset of the first byte that does not begin or continue a valid UTF-8 sequence, or npos.
// TOML files are UTF-8; toml11 3.7 reads past its buffer while reporting an invalid sequence in a
// literal string, so none may reach it.
std::size_t invalid_utf8_at(std::string_view t) {
  std::size_t i = 0;
  const auto cont = [&](std::size_t k, unsigned char lo = 0x80, unsigned char hi = 0xBF) {
    return i + k < t.size() && static_cast<unsigned char>(t[i + k]) >= lo &&
           static_cast<unsigned char>(t[i + k]) <= hi;
  };
  while (i < t.size()) {
    const unsigned char c = static_cast<unsigned char>(t[i]);
    std::size_t n = 0;
    if (c < 0x80) n = 1;
    else if (c >= 0xC2 && c <= 0xDF && cont(1)) n = 2;
    else if (c == 0xE0 && cont(1, 0xA0) && cont(2)) n = 3;
    else if (((c >= 0xE1 && c <= 0xEC) || c == 0xEE || c == 0xEF) && cont(1) && cont(2)) n = 3;
    else if (c == 0xED && cont(1, 0x80, 0x9F) && cont(2)) n = 3;
    else if (c == 0xF0 && cont(1, 0x90) && cont(2) && cont(3)) n = 4;
    else if (c >= 0xF1 && c <= 0xF3 && cont(1) && cont(2) && cont(3)) n = 4;
    else if (c == 0xF4 && cont(1, 0x80, 0x8F) && cont(2) && cont(3)) n = 4;
    else return i;
    i += n;
  }
  return std::string_view::npos;
}

// Walks the text once with just enough of TOML's grammar (strings, comments, table headers) to
// see its nesting and array lengths.
void check_shape(std::string_view text, const std::string& path) {
  if (text.size() > kMaxTomlBytes)
    throw CaseFileError(path + " is " + std::to_string(text.size()) + " bytes; a file of this "
                        "schema is a few kilobytes (at most " + std::to_string(kMaxTomlBytes) +
                        " accepted)");
  if (const std::size_t bad = invalid_utf8_at(text); bad != std::string_view::npos) {
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned char>(text[bad]));
    reject(path, 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(bad), '\n')),
            std::string("is not UTF-8 text (byte ") + hex + "); save the file as UTF-8");
  }
  struct Level {
    char close;
    int values;
  };
  std::vector<Level> open;
  int line = 1;
  std::size_t line_start = 0;
  char last = '\n';   // the last character that is neither white space nor in a comment
  auto end_line = [&](std::size_t at) {
    if (at - line_start > kMaxLineBytes)
      reject(path, line, "the line is " + std::to_string(at - line_start) + " bytes long (at most " +
                              std::to_string(kMaxLineBytes) + " accepted)");
    ++line;
    line_start = at + 1;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      end_line(i);
      if (open.empty()) last = '\n';
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') continue;
    if (c == '#' || (c == '[' && open.empty() && last == '\n')) {
      // A comment or a table header: to the end of the line.
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
      continue;
    }
    const bool in_array = !open.empty() && open.back().close == ']';
    if (in_array && c != ',' && c != ']' && (last == '[' || last == ',') &&
        ++open.back().values > kMaxArrayValues)
      reject(path, line, "an array holds more than " + std::to_string(kMaxArrayValues) +
                              " values (no field of this schema takes more than 3)");
    last = c;
    if (c == '"' || c == '\'') {
      const std::size_t quotes = text.substr(i, 3) == std::string(3, c) ? 3 : 1;
      std::size_t j = i + quotes;
      for (; j < text.size(); ++j) {
        if (c == '"' && text[j] == '\\') {
          ++j;
          if (j < text.size() && text[j] == '\n') end_line(j);
          continue;
        }
        if (text[j] == '\n') {
          if (quotes == 1) break;   // toml11 names the unterminated string
          end_line(j);
        }
        if (text.compare(j, quotes, text.substr(i, quotes)) == 0) break;
      }
      i = std::min(j + quotes - 1, text.size() - 1);
      continue;
    }
    if (c == '[' || c == '{') {
      open.push_back({c == '[' ? ']' : '}', 0});
      if (static_cast<int>(open.size()) > kMaxNesting)
        reject(path, line, "values are nested more than " + std::to_string(kMaxNesting) +
                                " deep (no field of this schema is)");
    } else if ((c == ']' || c == '}') && !open.empty() && open.back().close == c) {
      open.pop_back();
    }
  }
  if (text.size() - line_start > kMaxLineBytes)
    reject(path, line, "the line is " + std::to_string(text.size() - line_start) +
                            " bytes long (at most " + std::to_string(kMaxLineBytes) + " accepted)");
}

}  // namespace

Value parse_text(const std::string& text, const std::string& path) {
  check_shape(text, path);
  std::istringstream in(text);
  try {
    return toml::parse(in, path);
  } catch (const toml::syntax_error& e) {
    throw CaseFileError(where(path, static_cast<int>(e.location().line())) +
                        ": TOML syntax: " + first_line(e.what()));
  } catch (const std::exception& e) {
    throw CaseFileError(path + ": TOML: " + first_line(e.what()));
  }
}

Value parse_file(const std::string& path) {
  std::string text;
  try {
    text = util::read_input_file(path, "");
  } catch (const util::InputError& e) {
    throw CaseFileError(e.what());
  }
  return parse_text(text, path);
}

int check_schema(TableReader& root, const std::vector<std::string>& accepted) {
  const std::string s = root.required_string("schema");
  for (std::size_t i = 0; i < accepted.size(); ++i)
    if (s == accepted[i]) return static_cast<int>(i) + 1;
  std::string names;
  for (const auto& a : accepted) names += (names.empty() ? "'" : " or '") + a + "'";
  root.fail("schema", "schema = '" + s + "' is not accepted here; expected " + names);
}

}  // namespace regolith::cases::detail
