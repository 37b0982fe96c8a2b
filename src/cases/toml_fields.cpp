#include "toml_fields.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "regolith/model/parameters.h"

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

std::optional<double> TableReader::optional_number(const std::string& key) {
  const Value* v = find(key);
  if (!v) return std::nullopt;
  double x = 0.0;
  if (v->is_integer()) x = static_cast<double>(v->as_integer());
  else if (v->is_floating()) x = v->as_floating();
  else fail_at(*v, field(key), "is " + type_name(*v) + "; expected a number");
  if (!std::isfinite(x)) fail_at(*v, field(key), "= " + model::message_number(x) + " is not finite");
  return x;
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
  const Value& v = get(key);
  if (!v.is_table())
    fail_at(v, field(key), "is " + type_name(v) + "; expected { value = ..., unit = \"" + unit +
                               "\", source = \"...\" }");
  TableReader q(v, file_, field(key));
  Sourced s;
  s.value = q.required_number("value");
  read_provenance(q, unit, s);
  check_range(q.get("value"), q.field("value"), s.value, range);
  q.reject_unknown({"value", "unit", "source", "assumption", "note"});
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

Value parse_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CaseFileError(path + ": cannot be read");
  try {
    return toml::parse(in, path);
  } catch (const toml::syntax_error& e) {
    throw CaseFileError(where(path, static_cast<int>(e.location().line())) +
                        ": TOML syntax: " + first_line(e.what()));
  } catch (const std::exception& e) {
    throw CaseFileError(path + ": TOML: " + first_line(e.what()));
  }
}

void check_schema(TableReader& root, const std::string& expected) {
  const std::string s = root.required_string("schema");
  if (s != expected)
    root.fail("schema", "schema = '" + s + "' is not accepted here; expected '" + expected + "'");
}

}  // namespace regolith::cases::detail
