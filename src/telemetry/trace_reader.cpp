#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <stdexcept>

#include "regolith/model/parameters.h"
#include "regolith/telemetry/trace.h"
#include "regolith/util/errors.h"
#include "regolith/util/input_file.h"

namespace regolith::telemetry {

namespace {

using model::message_number;

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string> split_header(std::string_view line) {
  std::vector<std::string> out;
  while (true) {
    const auto comma = line.find(',');
    std::string_view cell = trim(line.substr(0, comma));
    if (cell.size() >= 2 && cell.front() == '"' && cell.back() == '"')
      cell = cell.substr(1, cell.size() - 2);
    out.emplace_back(cell);
    if (comma == std::string_view::npos) return out;
    line.remove_prefix(comma + 1);
  }
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

// Lines of the text without their terminator; `number` counts from 1.
struct LineCursor {
  std::string_view text;
  std::size_t pos = 0;
  int number = 0;
  bool next(std::string_view& line) {
    if (pos >= text.size()) return false;
    const char* b = text.data() + pos;
    const void* nl = std::memchr(b, '\n', text.size() - pos);
    const std::size_t len = nl ? static_cast<const char*>(nl) - b : text.size() - pos;
    line = std::string_view(b, len);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos += len + 1;
    ++number;
    return true;
  }
};

// What a spreadsheet writes in front of UTF-8 text: no part of the first line.
constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";

void reject_utf16(std::string_view text, const std::string& source) {
  if (text.size() >= 2 && ((text[0] == '\xFF' && text[1] == '\xFE') ||
                           (text[0] == '\xFE' && text[1] == '\xFF')))
    throw TraceError(source + " is UTF-16 text; save it as UTF-8 CSV, comma-separated");
}

// A header read as one column whose name holds a semicolon or a tab is a file of another CSV
// dialect: name the separator seen rather than report a column missing.
void reject_other_separator(const std::vector<std::string>& header, const std::string& source,
                            int line_no) {
  if (header.size() != 1) return;
  const char* seen = header[0].find(';') != std::string::npos    ? "';' (semicolon)"
                     : header[0].find('\t') != std::string::npos ? "a tab"
                                                                 : nullptr;
  if (!seen) return;
  throw TraceError(source + " line " + std::to_string(line_no) +
                   ": the header is read as one column; its names are separated by " + seen +
                   ", but the file must be comma-separated (numbers with a decimal point)");
}

// The accepted range of each trace v1 metadata value: where the measurement's arithmetic holds
// (t* = sqrt(D / g) sizes its windows: below g = 1e-6 m/s^2 or above D = 100 m they grow past
// hours of samples) and beyond every body and projectile the model is meant for.
struct MetaRange {
  const char* key;
  double lo, hi;
  const char* unit;
};
constexpr MetaRange kMetaRanges[] = {
    {"gravity_mps2", 1e-6, 1e3, "m/s^2"},   // a 10 m asteroid to 100 g
    {"diameter_m", 1e-4, 100.0, "m"},       // a 0.1 mm grain to a 100 m body
    {"mass_kg", 1e-9, 1e9, "kg"},
    {"froude", 0.0, std::numeric_limits<double>::max(), ""},   // for the reader only
};

std::optional<double> Trace::* meta_field(const std::string& key) {
  if (key == "gravity_mps2") return &Trace::gravity_mps2;
  if (key == "diameter_m") return &Trace::diameter_m;
  if (key == "mass_kg") return &Trace::mass_kg;
  if (key == "froude") return &Trace::froude;
  return nullptr;
}

// One "# key = value" line of a trace v1 file; keys other than the four numbers are comments.
void read_metadata(Trace& tr, const std::string& key, std::string_view val,
                   const std::string& source, int line_no) {
  const auto field = meta_field(key);
  if (!field) return;
  const MetaRange* range = nullptr;
  for (const auto& r : kMetaRanges)
    if (key == r.key) range = &r;
  const std::string at = source + " line " + std::to_string(line_no) + ": " + key + " = '" +
                         std::string(val) + "' ";
  double x = 0.0;
  const auto r = std::from_chars(val.data(), val.data() + val.size(), x);
  if (val.empty() || r.ptr != val.data() + val.size() || r.ec == std::errc::invalid_argument)
    throw TraceError(at + "is not a number");
  const std::string unit = *range->unit ? std::string(" ") + range->unit : std::string();
  const std::string accepted =
      range->hi == std::numeric_limits<double>::max()
          ? "accepted: finite and >= " + message_number(range->lo)
          : "accepted: " + message_number(range->lo) + unit + " to " + message_number(range->hi) + unit;
  if (r.ec != std::errc() || !(x >= range->lo && x <= range->hi) || (range->lo > 0 && x <= 0))
    throw TraceError(at + "is out of range; " + accepted);
  if (tr.*field) throw TraceError(at + "repeats " + key + " (one value a file)");
  tr.*field = x;
}

// Runs of three or more equal samples at the column's maximum or minimum: a saturated sensor.
std::size_t clipped_runs(const std::vector<double>& x) {
  if (x.size() < 3) return 0;
  const auto [lo_it, hi_it] = std::minmax_element(x.begin(), x.end());
  const double lo = *lo_it, hi = *hi_it;
  // An extreme that is also the median is a resting or free-falling sensor, not a saturated one
  // (the median of at most 2^16 evenly strided samples).
  const std::size_t stride = std::max<std::size_t>(1, x.size() / 65536);
  std::vector<double> sorted;
  for (std::size_t i = 0; i < x.size(); i += stride) sorted.push_back(x[i]);
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double med = sorted[sorted.size() / 2];
  if (lo == hi) return 0;
  std::size_t runs = 0, len = 1;
  for (std::size_t i = 1; i <= x.size(); ++i) {
    if (i < x.size() && x[i] == x[i - 1]) {
      ++len;
      continue;
    }
    if (len >= 3 && (x[i - 1] == lo || x[i - 1] == hi) && x[i - 1] != med) ++runs;
    len = 1;
  }
  return runs;
}

// How a source's columns become the trace's kinematic, positive-down m/s^2.
struct Conversion {
  double t_scale = 1.0, a_scale = 1.0, sign = 1.0, offset = 0.0;
  bool norm = false;
  int vertical = 1;              // the vertical one among the read columns (0 is time)
  std::vector<int> laterals;     // a three-axis source's two other axes
};

// The conversion of a foreign source of `ncolumns` read columns (time and one axis, or time and
// three), from the options: what is missing or contradictory is a TraceError naming the option.
// Sets the trace's signal text and its warnings.
Conversion foreign_conversion(const ReadOptions& opt, std::size_t ncolumns, Trace& tr) {
  if (ncolumns == 4 && opt.axis == Axis::single)
    throw TraceError("--axis is required with four --columns: x, y, z or norm");
  if (ncolumns == 2 && opt.axis != Axis::single)
    throw TraceError("--axis needs four --columns (TIME,AX,AY,AZ)");
  if (!opt.signal)
    throw TraceError("--signal is required for a foreign trace: kinematic (d2z/dt2, as a "
                     "simulation gives) or specific-force (what an accelerometer reads)");
  if (!opt.positive)
    throw TraceError("--positive is required for a foreign trace: down or up (where the "
                     "column's positive sign points)");
  if (!opt.time_scale_s) throw TraceError("--time-unit is required for a foreign trace: s or ms");
  if (!opt.accel_scale_mps2)
    throw TraceError("--accel-unit is required for a foreign trace: m/s2 or g");
  Conversion c;
  c.t_scale = *opt.time_scale_s;
  c.a_scale = *opt.accel_scale_mps2;
  c.norm = opt.axis == Axis::norm;
  if (c.norm && *opt.positive == Positive::down)
    throw TraceError("--positive = down is not accepted with --axis norm: a norm has no sign "
                     "and reads as an up-pointing axis (use --positive up)");
  c.sign = *opt.positive == Positive::down ? 1.0 : -1.0;
  if (*opt.signal == Signal::specific_force) {
    if (!opt.gravity_mps2) throw TraceError("--gravity is required to convert a specific force");
    c.offset = *opt.gravity_mps2;   // kinematic (down) = specific force (down) + g
  }
  tr.signal_text = std::string(*opt.signal == Signal::kinematic ? "kinematic" : "specific force") +
                   ", positive " + (*opt.positive == Positive::down ? "down" : "up");
  if (c.norm) {
    tr.signal_text += ", norm of three axes";
    tr.warnings.push_back("--axis norm loses the sign: the magnitude is read as an up-pointing "
                          "axis, so free fall (kinematic) and a rebound cannot be told from a "
                          "deceleration");
  }
  if (ncolumns == 4 && !c.norm) {
    c.vertical = opt.axis == Axis::x ? 1 : opt.axis == Axis::y ? 2 : 3;
    for (int k = 1; k <= 3; ++k)
      if (k != c.vertical) c.laterals.push_back(k);
  }
  return c;
}

// The trace from its read columns (raw[0] the time, then the axes; a trace v1 file's a, z, v),
// converted and checked: at least 16 rows, time strictly increasing without gaps, every value
// finite once converted. `row(i)` names row i in a message ("FILE line 7"), `names[j]` column j.
void fill_trace(Trace& tr, std::vector<std::vector<double>>& raw, const Conversion& c,
                const std::function<std::string(std::size_t)>& row,
                const std::vector<std::string>& names, const ReadOptions& opt) {
  const std::size_t n = raw[0].size();
  if (n < 16)
    throw TraceError(tr.source + ": has " + std::to_string(n) + " data rows; at least 16 are needed");

  // Time: strictly increasing, no gaps.
  tr.t_s.resize(n);
  for (std::size_t i = 0; i < n; ++i) tr.t_s[i] = raw[0][i] * c.t_scale;
  std::vector<double> sorted;   // sample intervals, at most 2^16 evenly strided, for the median
  const std::size_t stride = std::max<std::size_t>(1, n / 65536);
  for (std::size_t i = 1; i < n; ++i) {
    const double dti = tr.t_s[i] - tr.t_s[i - 1];
    if (i % stride == 0) sorted.push_back(dti);
    if (!(dti > 0))
      throw TraceError(row(i) + ": time " + names[0] +
                       " = " + message_number(raw[0][i], 10) + " is not after the previous " +
                       message_number(raw[0][i - 1], 10) +
                       " (time stamps must increase strictly: no repeats, no reordering)");
  }
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double dt_med = sorted[sorted.size() / 2];
  for (std::size_t i = 0; i + 1 < n; ++i)
    if (tr.t_s[i + 1] - tr.t_s[i] > opt.max_gap_samples * dt_med)
      throw TraceError(row(i + 1) + ": gap of " +
                       message_number(tr.t_s[i + 1] - tr.t_s[i]) + " s in " + names[0] + " after t = " +
                       message_number(tr.t_s[i]) + " s, " + message_number((tr.t_s[i + 1] - tr.t_s[i]) / dt_med, 3) +
                       " median sample intervals (" + message_number(dt_med) + " s); at most " +
                       std::to_string(opt.max_gap_samples) + " accepted");

  // Acceleration: kinematic, positive down, m/s^2.
  tr.a_mps2.resize(n);
  if (tr.own_format) {
    tr.a_mps2 = std::move(raw[1]);
    tr.z_m = std::move(raw[2]);
    tr.v_mps = std::move(raw[3]);
    // A simulation's record has no sensor range to clip at: a sphere in free flight reads
    // a = g exactly for many samples, which is not clipping.
    tr.clipped_runs = 0;
  } else if (c.norm) {
    for (int k = 1; k <= 3; ++k) tr.clipped_runs += clipped_runs(raw[k]);
    for (std::size_t i = 0; i < n; ++i)
      tr.a_mps2[i] = c.sign * c.a_scale * std::hypot(raw[1][i], raw[2][i], raw[3][i]) + c.offset;
  } else {
    tr.clipped_runs = clipped_runs(raw[c.vertical]);
    for (std::size_t i = 0; i < n; ++i) tr.a_mps2[i] = c.sign * c.a_scale * raw[c.vertical][i] + c.offset;
    if (!c.laterals.empty()) {
      tr.lateral1_mps2.resize(n);
      tr.lateral2_mps2.resize(n);
      for (std::size_t i = 0; i < n; ++i) {
        tr.lateral1_mps2[i] = c.a_scale * raw[c.laterals[0]][i];
        tr.lateral2_mps2[i] = c.a_scale * raw[c.laterals[1]][i];
      }
    }
  }
  // Finite cells may overflow once converted (a value near 1.8e308 in g, or a norm).
  auto require_finite = [&](const std::vector<double>& x, const std::string& what) {
    for (std::size_t i = 0; i < x.size(); ++i)
      if (!std::isfinite(x[i]))
        throw TraceError(row(i) + ": " + what +
                         " is beyond the range of a double once converted to m/s^2");
  };
  const std::string vertical_name =
      c.norm ? "the norm of columns '" + names[1] + "', '" + names[2] + "', '" + names[3] + "'"
             : "column '" + names[c.vertical] + "'";
  require_finite(tr.a_mps2, vertical_name);
  if (!c.laterals.empty()) {
    require_finite(tr.lateral1_mps2, "column '" + names[c.laterals[0]] + "'");
    require_finite(tr.lateral2_mps2, "column '" + names[c.laterals[1]] + "'");
  }
}

double median_of(std::vector<double> x) {
  std::nth_element(x.begin(), x.begin() + x.size() / 2, x.end());
  return x[x.size() / 2];
}

}  // namespace

Trace parse_trace(std::string_view text, const std::string& source, const ReadOptions& opt) {
  Trace tr;
  tr.source = source;
  reject_utf16(text, source);
  if (text.substr(0, kUtf8Bom.size()) == kUtf8Bom) text.remove_prefix(kUtf8Bom.size());
  LineCursor cur{text};
  std::string_view line;

  // Metadata ('#' lines) and the header.
  std::vector<std::string> header;
  bool first = true;
  while (cur.next(line)) {
    const std::string_view s = trim(line);
    if (first && s == "# regolith trace v1") tr.own_format = true;
    first = false;
    if (s.empty()) continue;
    if (s.front() == '#') {
      const auto eq = s.find('=');
      if (tr.own_format && eq != std::string_view::npos) {
        const std::string key(trim(s.substr(1, eq - 1)));
        const std::string_view val = trim(s.substr(eq + 1));
        read_metadata(tr, key, val, source, cur.number);
      }
      continue;
    }
    header = split_header(s);
    reject_other_separator(header, source, cur.number);
    break;
  }
  if (header.empty()) throw TraceError(source + ": no header line (a CSV header naming the columns is required)");

  // Which columns hold time and acceleration, and how to convert them.
  std::vector<int> col;   // time, vertical (or the three axes)
  Conversion conv;
  auto find = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    throw TraceError("--columns: column '" + name + "' is not in the header of " + source +
                     " (its columns: " + join(header) + ")");
  };
  if (tr.own_format) {
    if (!opt.columns.empty() || opt.axis != Axis::single || opt.time_scale_s ||
        opt.accel_scale_mps2 || opt.signal || opt.positive)
      throw TraceError(source + " is a regolith trace v1 file, which states its columns, units, "
                       "signal and sign itself: --columns, --axis, --time-unit, --accel-unit, "
                       "--signal and --positive do not apply to it");
    if (header.size() < 4 || header[0] != "t" || header[1] != "z" || header[2] != "v" ||
        header[3] != "a")
      throw TraceError(source + ": a regolith trace v1 file must have the header t,z,v,a (found: " +
                       join(header) + ")");
    col = {0, 3, 1, 2};
    tr.signal_text = "regolith trace v1 (kinematic, positive down)";
  } else {
    if (opt.columns.size() != 2 && opt.columns.size() != 4)
      throw TraceError(source + " is not a regolith trace v1 file: --columns TIME,ACCEL or "
                       "--columns TIME,AX,AY,AZ is required (its columns: " + join(header) + ")");
    conv = foreign_conversion(opt, opt.columns.size(), tr);   // the options first, then the columns
    for (const auto& c : opt.columns) col.push_back(find(c));
  }

  const int ncols = static_cast<int>(col.size());
  const int max_col = *std::max_element(col.begin(), col.end());

  std::vector<std::vector<double>> raw(ncols);
  const std::size_t guess = text.size() / 24 + 16;
  for (auto& r : raw) r.reserve(guess);
  std::vector<int> line_of;
  line_of.reserve(guess);
  std::vector<std::string_view> cells(max_col + 1);
  while (cur.next(line)) {
    // Blank and '#' lines are skipped; every other line must hold a value in each used column.
    std::size_t k = 0;
    while (k < line.size() && is_space(line[k])) ++k;
    if (k == line.size() || line[k] == '#') continue;
    std::string_view rest = line;
    int c = 0;
    for (; c <= max_col; ++c) {
      const auto comma = rest.find(',');
      cells[c] = rest.substr(0, comma);
      if (comma == std::string_view::npos) {
        ++c;
        break;
      }
      rest.remove_prefix(comma + 1);
    }
    if (c <= max_col) {
      int missing = max_col;
      for (int j : col)
        if (j >= c) missing = std::min(missing, j);
      throw TraceError(source + " line " + std::to_string(cur.number) + ": column '" +
                       header[missing] + "' is missing (the line has " + std::to_string(c) +
                       " cells)");
    }
    for (int j = 0; j < ncols; ++j) {
      std::string_view cell = trim(cells[col[j]]);
      if (!cell.empty() && cell.front() == '+') cell.remove_prefix(1);
      double x = 0.0;
      const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), x);
      if (cell.empty() || r.ec != std::errc() || r.ptr != cell.data() + cell.size() ||
          !std::isfinite(x)) {
        const std::string what = cell.empty() ? "is empty"
                                 : (r.ec == std::errc() && r.ptr == cell.data() + cell.size())
                                     ? "= " + std::string(cell) + " is not a finite number"
                                     : "= '" + std::string(cell) + "' is not a number";
        throw TraceError(source + " line " + std::to_string(cur.number) + ": column '" +
                         header[col[j]] + "' " + what);
      }
      raw[j].push_back(x);
    }
    line_of.push_back(cur.number);
  }
  std::vector<std::string> names;
  for (int j : col) names.push_back(header[j]);
  fill_trace(tr, raw, conv, [&](std::size_t i) { return source + " line " + std::to_string(line_of[i]); },
             names, opt);
  return tr;
}

Trace trace_from_samples(const std::vector<double>& t, const std::vector<std::vector<double>>& axes,
                         const ReadOptions& opt, const std::string& source) {
  if (axes.size() != 1 && axes.size() != 3)
    throw TraceError(source + ": give one acceleration column or three axes (x, y, z), not " +
                     std::to_string(axes.size()));
  std::vector<std::string> names{"t"};
  if (axes.size() == 1) names.push_back("a");
  else names.insert(names.end(), {"ax", "ay", "az"});
  std::vector<std::vector<double>> raw{t};
  for (std::size_t k = 0; k < axes.size(); ++k) {
    if (axes[k].size() != t.size())
      throw TraceError(source + ": " + names[k + 1] + " has " + std::to_string(axes[k].size()) +
                       " samples and t has " + std::to_string(t.size()) + ": one sample a time");
    raw.push_back(axes[k]);
  }
  for (std::size_t j = 0; j < raw.size(); ++j)
    for (std::size_t i = 0; i < raw[j].size(); ++i)
      if (!std::isfinite(raw[j][i]))
        throw TraceError(source + " element " + std::to_string(i) + ": " + names[j] + " = " +
                         message_number(raw[j][i]) + " is not a finite number");
  Trace tr;
  tr.source = source;
  const Conversion c = foreign_conversion(opt, raw.size(), tr);
  fill_trace(tr, raw, c, [&](std::size_t i) { return source + " element " + std::to_string(i); },
             names, opt);
  return tr;
}

std::optional<double> given_or_stated(const std::string& field, std::optional<double> given,
                                      std::optional<double> stated, const std::string& unit, bool required) {
  if (given) {
    if (auto e = model::check_positive_finite(field, *given, unit)) throw TraceError(*e);
    if (stated && std::abs(*given - *stated) > 1e-12 * std::abs(*stated)) {
      // The metadata key: the field without its dashes or '='.
      std::string key = field;
      key.erase(0, key.find_first_not_of('-'));
      if (!key.empty() && key.back() == '=') key.pop_back();
      auto shortest = [](double x) {   // the shortest text that reads back as x
        char buf[32];
        return std::string(buf, std::to_chars(buf, buf + sizeof buf, x).ptr);
      };
      throw TraceError(field + (!field.empty() && field.back() == '=' ? "" : " = ") + shortest(*given) + " disagrees with the trace's " +
                       key + " = " + shortest(*stated) + " " + unit +
                       " (leave it out: the trace v1 file states it)");
    }
    return given;
  }
  if (stated) return stated;
  if (required) throw TraceError(field + " is required (" + unit + "): the trace does not give it");
  return std::nullopt;
}

// A time column in ms read as s leaves about a thousandth of the samples per scaled time
// sqrt(D/g) a trace can have; an acceleration column in g read as m/s^2 puts the free fall or the
// rest a factor 9.81 off the levels the gravity sets, which the g reading would meet.
void check_unit_slips(const Trace& tr, const ReadOptions& ro, double g, double D) {
  if (tr.own_format || tr.t_s.size() < 16) return;
  const double tau = std::sqrt(D / g);
  const double fs = static_cast<double>(tr.t_s.size() - 1) / (tr.t_s.back() - tr.t_s.front());
  // 20 samples per unit t*: the coarsest a collision of a few t* can be measured at.
  if (ro.time_scale_s && *ro.time_scale_s == 1.0 && fs * tau < 20.0 && fs * 1e3 * tau >= 20.0)
    throw TraceError("--time-unit = s gives " + message_number(fs, 4) + " samples/s, only " +
                     message_number(fs * tau, 3) + " per scaled time sqrt(D/g) = " + message_number(tau, 4) +
                     " s (a collision lasts a few of them): the time column looks like ms; give --time-unit ms");
  if (!ro.accel_scale_mps2 || *ro.accel_scale_mps2 != 1.0 || !ro.signal) return;
  // Levels of the first and last tenth of the record, in the kinematic reading, with the given
  // scale and with 9.80665 times it.
  const std::size_t n = tr.a_mps2.size(), k = std::max<std::size_t>(8, n / 10);
  const double offset = *ro.signal == Signal::specific_force ? g : 0.0;
  auto level = [&](std::size_t b, std::size_t e, double scale) {
    std::vector<double> x(tr.a_mps2.begin() + b, tr.a_mps2.begin() + e);
    for (double& v : x) v = (v - offset) * scale + offset;
    return median_of(std::move(x));
  };
  auto plausible = [&](double scale) {
    const double first = level(0, k, scale), last = level(n - k, n, scale);
    const double tol = 0.1 * g;
    const bool start_ok = std::abs(first - g) <= tol;                                // free fall
    const bool end_ok = std::abs(last) <= tol || std::abs(last - g) <= tol;         // rest, flight
    return start_ok + end_ok;
  };
  if (plausible(1.0) < 2 && plausible(kStandardGravity) == 2 && std::abs(g - 1.0) > 0.2)
    throw TraceError("--accel-unit = m/s2 puts the trace's free fall and rest levels a factor 9.81 off what "
                     "--gravity = " + message_number(g, 4) + " m/s^2 gives, and a reading in g meets both: "
                     "the acceleration column looks like g; give --accel-unit g");
}


Trace read_trace_file(const std::string& path, const ReadOptions& opt) {
  std::string text;
  try {
    text = util::read_input_file(path, "trace file");
  } catch (const util::InputError& e) {
    throw TraceError(e.what());
  }
  return parse_trace(text, path, opt);
}

void set_reading_choice(ReadOptions& opt, const std::string& field, const std::string& text) {
  auto refuse = [&](const char* accepted) {
    throw TraceError("--" + field + " = " + text + " is not accepted: use " + accepted);
  };
  if (field == "signal") {
    if (text == "kinematic") opt.signal = Signal::kinematic;
    else if (text == "specific-force" || text == "specific_force") opt.signal = Signal::specific_force;
    else refuse("kinematic or specific-force");
  } else if (field == "positive") {
    if (text == "down") opt.positive = Positive::down;
    else if (text == "up") opt.positive = Positive::up;
    else refuse("down or up");
  } else if (field == "axis") {
    if (text == "x") opt.axis = Axis::x;
    else if (text == "y") opt.axis = Axis::y;
    else if (text == "z") opt.axis = Axis::z;
    else if (text == "norm") opt.axis = Axis::norm;
    else refuse("x, y, z or norm");
  } else if (field == "time-unit") {
    if (text == "s") opt.time_scale_s = 1.0;
    else if (text == "ms") opt.time_scale_s = 1e-3;
    else refuse("s or ms");
  } else if (field == "accel-unit") {
    if (text == "m/s2" || text == "m/s^2") opt.accel_scale_mps2 = 1.0;
    else if (text == "g") opt.accel_scale_mps2 = kStandardGravity;
    else refuse("m/s2 or g (9.80665 m/s^2)");
  } else {
    throw std::invalid_argument("set_reading_choice: no reading choice named " + field);
  }
}

}  // namespace regolith::telemetry
