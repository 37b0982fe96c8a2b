#include "regolith/cli/predict_command.h"

#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "regolith/cases/constants_file.h"
#include "regolith/cli/csv.h"
#include "regolith/cli/errors.h"
#include "regolith/util/output_transaction.h"
#include "regolith/cli/output.h"
#include "regolith/cli/progress.h"
#include "regolith/cli/sweep_range.h"
#include "regolith/model/input_ranges.h"

namespace regolith::cli {

namespace po = boost::program_options;
using Json = nlohmann::ordered_json;

namespace {

// The last guard before a number is printed: no NaN reaches any format. A NaN here is a defect
// of the model (every accepted input has a finite result), reported as an internal error that
// names the key rather than printed.
struct NanResult : std::runtime_error {
  using std::runtime_error::runtime_error;
};
double printable(const char* key, double x) {
  if (std::isnan(x)) throw NanResult(std::string("result ") + key + " is not a number (NaN)");
  return x;
}

const char* source_name(bool derived) { return derived ? "derived" : "given"; }

// The result keys of DESIGN.md, in order, for every output format, with the derived inputs
// (diameter and projectile density used, and whether they were given or derived).
template <class Visitor>
void visit_fields(const model::Prediction& p, const DerivedInputs& d, Visitor&& v) {
  v.num("froude", p.froude);
  v.str("regime", model::regime_name(p.regime));
  v.num("z_stop", p.z_stop_m);
  v.num("t_stop", p.t_stop_s);
  v.num("t_stop_vstar", p.t_stop_vstar_s);
  v.num("z_stop_over_d", p.z_stop_over_d);
  v.num("t_stop_scaled", p.t_stop_scaled);
  v.opt("fr_transition", p.fr_transition);
  v.num("a_peak", p.a_peak_mps2);
  v.num("z_h", p.z_h_m);
  v.opt("f_o", p.f_o_N);
  v.opt("h", p.h_kgpm);
  v.opt("z_1", p.z_1_m);
  v.num("d_eff", d.diameter_m);
  v.str("d_eff_source", source_name(d.diameter_derived));
  v.num("rho_p", d.projectile_density_kgpm3);
  v.str("rho_p_source", source_name(d.density_derived));
  v.str("method", p.method);
  v.list("warnings", p.caveats.warnings);
}

struct JsonFields {
  Json& j;
  void num(const char* k, double x) { j[k] = std::isinf(printable(k, x)) ? Json(nullptr) : Json(x); }
  void opt(const char* k, const std::optional<double>& x) {
    if (x) num(k, *x);
    else j[k] = nullptr;
  }
  void str(const char* k, const std::string& s) { j[k] = s; }
  void list(const char* k, const std::vector<std::string>& l) { j[k] = l; }
};

struct CsvHeader {
  std::vector<std::string>& keys;
  void num(const char* k, double) { keys.push_back(k); }
  void opt(const char* k, const std::optional<double>&) { keys.push_back(k); }
  void str(const char* k, const std::string&) { keys.push_back(k); }
  void list(const char* k, const std::vector<std::string>&) { keys.push_back(k); }
};

// Appends the cells of the keys not in `skip` (keys that repeat an input column).
struct CsvCells {
  std::string& out;
  const std::vector<std::string>& skip;
  bool skipped(const char* k) const { return std::find(skip.begin(), skip.end(), k) != skip.end(); }
  void sep() { out += ','; }
  void num(const char* k, double x) {
    if (skipped(k)) return;
    sep();
    append_exact_number(out, printable(k, x));
  }
  void opt(const char* k, const std::optional<double>& x) {
    if (skipped(k)) return;
    if (x) num(k, *x);
    else sep();
  }
  void str(const char* k, const std::string& s) {
    if (skipped(k)) return;
    sep();
    append_csv_field(out, s);
  }
  void list(const char* k, const std::vector<std::string>& l) {
    if (skipped(k)) return;
    std::string joined;
    for (std::size_t i = 0; i < l.size(); ++i) {
      if (i) joined += ';';
      joined += l[i];
    }
    sep();
    append_csv_field(out, joined);
  }
};

// JSON text of a document whose strings may hold bytes that are not UTF-8 (a label column, a
// file name): each invalid byte becomes U+FFFD, so that the output is always valid JSON.
std::string json_text(const Json& j) {
  return j.dump(2, ' ', false, Json::error_handler_t::replace);
}

Json to_json(const model::Prediction& p, const DerivedInputs& d) {
  Json j;
  JsonFields f{j};
  visit_fields(p, d, f);
  j["law"] = p.law;
  j["path"] = p.path;
  return j;
}

std::vector<std::string> result_keys() {
  std::vector<std::string> keys;
  visit_fields(model::Prediction{}, DerivedInputs{}, CsvHeader{keys});
  return keys;
}

// A number for people; the NaN guard first.
std::string shown(const char* key, double v) { return rounded_number(printable(key, v), 4); }

// A markdown cell: '|' would end it.
std::string md_cell(const std::string& s, bool markdown) {
  if (!markdown || s.find('|') == std::string::npos) return s;
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::string regime_text(const model::Prediction& p) {
  if (p.regime == model::PredictedRegime::no_arrest)
    return "no_arrest (f_o <= m g: no arrest at any Fr, so no transition)";
  const std::string regime = model::regime_name(p.regime);
  if (!p.fr_transition) return regime;
  if (std::isinf(*p.fr_transition)) return regime + "  (Fr_t beyond the double range)";
  if (*p.fr_transition == 0.0) return regime + "  (Fr_t = 0: even Fr = 0 passes z_1)";
  return regime + "  (Fr_t = " + shown("fr_transition", *p.fr_transition) + ")";
}

std::string describe(const model::Prediction& p, const DerivedInputs& d, bool markdown) {
  auto m = [](const char* key, double v) { return shown(key, v); };
  std::ostringstream os;
  os << "Impact prediction: law " << p.law << (p.path.empty() ? "" : " (" + p.path + " path)")
     << ", method " << p.method << "\n";
  if (markdown) os << "\n";
  std::vector<std::vector<std::string>> rows;
  rows.push_back({"diameter", "d_eff", m("d_eff", d.diameter_m) + " m",
                  d.diameter_derived ? "derived: D' = 2 sqrt(A / pi)" : "given"});
  rows.push_back({"projectile density", "rho_p", m("rho_p", d.projectile_density_kgpm3) + " kg/m^3",
                  d.density_derived ? "derived: m / (pi D^3 / 6), a sphere's" : "given"});
  rows.push_back({"Froude number", "Fr", m("froude", p.froude), "v / sqrt(g D)"});
  rows.push_back({"regime", "", regime_text(p), ""});
  if (p.regime == model::PredictedRegime::no_arrest) {
    rows.push_back({"penetration depth", "z_stop", "unbounded", "no arrest: the projectile does not stop"});
    rows.push_back({"duration", "t_stop", "unbounded", ""});
  } else {
    rows.push_back({"penetration depth", "z_stop", m("z_stop", p.z_stop_m) + " m",
                    m("z_stop_over_d", p.z_stop_over_d) + " D"});
    rows.push_back({"duration to v = 0", "t_stop", m("t_stop", p.t_stop_s) + " s",
                    m("t_stop_scaled", p.t_stop_scaled) + " sqrt(D/g)"});
    rows.push_back({"duration to v* < 1e-2", "t_stop_vstar", m("t_stop_vstar", p.t_stop_vstar_s) + " s",
                    "paper Appendix B criterion"});
  }
  rows.push_back({"peak deceleration", "a_peak", m("a_peak", p.a_peak_mps2) + " m/s^2", ""});
  rows.push_back({"friction = inertial drag at", "z_h",
                  std::isinf(p.z_h_m) ? "never" : m("z_h", p.z_h_m) + " m", ""});
  if (p.f_o_N) rows.push_back({"saturated friction", "f_o", m("f_o", *p.f_o_N) + " N", ""});
  if (p.h_kgpm) rows.push_back({"inertial drag coefficient", "h", m("h", *p.h_kgpm) + " kg/m", ""});
  if (p.z_1_m) rows.push_back({"friction saturation depth", "z_1", m("z_1", *p.z_1_m) + " m", ""});
  for (auto& r : rows)
    for (auto& cell : r) cell = md_cell(cell, markdown);
  os << render_table({"quantity", "key", "value", "note"}, rows, markdown);
  if (markdown && !p.caveats.warnings.empty()) os << "\n";
  for (const auto& w : p.caveats.warnings) os << (markdown ? "- warning: " : "warning: ") << w << "\n";
  return os.str();
}

// Flags of one case, by their dashed names.
const std::vector<std::pair<std::string, std::optional<double> PredictInput::*>>& case_fields() {
  static const std::vector<std::pair<std::string, std::optional<double> PredictInput::*>> f{
      {"mass", &PredictInput::mass},
      {"diameter", &PredictInput::diameter},
      {"gravity", &PredictInput::gravity},
      {"velocity", &PredictInput::velocity},
      {"froude", &PredictInput::froude},
      {"friction-angle", &PredictInput::friction_angle},
      {"bulk-density", &PredictInput::bulk_density},
      {"alpha", &PredictInput::alpha},
      {"eta", &PredictInput::eta},
      {"z1-ratio", &PredictInput::z1_ratio},
      {"f0-prime", &PredictInput::f0_prime},
      {"h-prime", &PredictInput::h_prime},
      {"projectile-density", &PredictInput::projectile_density},
      {"area", &PredictInput::area},
  };
  return f;
}

// Columns a batch may carry without their being case fields.
bool is_label_column(const std::string& c) {
  return c == "id" || c == "label" || c == "name" || c == "site" || c == "note";
}

std::string usage() {
  std::ostringstream os;
  os << "Usage: regolith predict --mass KG --diameter M --gravity M/S2 (--velocity M/S | --froude FR)\n"
        "         (--friction-angle DEG --bulk-density KG/M3 [--alpha A --eta E --z1-ratio Z]\n"
        "          | --f0-prime KG --h-prime KG --z1-ratio Z)\n"
        "         [--projectile-density KG/M3] [--area M2] [--law NAME [--law-param KEY=VALUE ...]]\n"
        "         [--constants FILE.toml] [--method auto|closed|ode] [--trajectory FILE.csv [--samples N]]\n"
        "         [--batch CASES.csv [--keep-going] [--quiet]] [--format table|markdown|json|csv]\n\n"
        "Predicts depth z_stop [m], duration t_stop [s], peak deceleration a_peak [m/s^2] of a\n"
        "projectile hitting a granular surface (Sunday et al. 2022, A&A, Eq. 12, or a Table 1 law).\n\n"
        "Example (the paper's 1 kg, 10 cm sphere on glass beads at 0.1 m/s on Phobos):\n"
        "  regolith predict --mass 1 --diameter 0.1 --gravity 0.006 --velocity 0.1 \\\n"
        "                   --friction-angle 22 --bulk-density 1400 --format json\n\n"
        "Batch: one case a row, columns named like the flags with '_' (mass,diameter,gravity,\n"
        "velocity|froude,friction_angle,bulk_density or f0_prime,h_prime,z1_ratio; optional\n"
        "projectile_density, area, alpha, eta; label columns id,label,name,site,note pass through).\n"
        "A flag fills a column the file lacks; a flag and a column for the same field is an error.\n"
        "Output repeats the input columns and appends every result key.\n\n"
        "Ranges: --friction-angle, --bulk-density and --velocity also take LO:HI[:N] (N points,\n"
        "ends included, 11 when left out; several ranges give every combination): one row per\n"
        "point, as a batch gives them (label: the point's values), and under a table the band of\n"
        "depth and duration over the points. E.g. --friction-angle 20:45:6.\n\n"
        "Accepted ranges (SI; docs/model.md says why):";
  std::size_t width = 0;
  for (const auto& r : model::input_ranges()) {
    if (std::string(r.name).rfind("law-param", 0) == 0) continue;
    const std::string item = std::string(r.name) + " " + model::range_text(r);
    if (width == 0 || width + item.size() > 90) {
      os << "\n  " << item;
      width = 2 + item.size();
    } else {
      os << ", " << item;
      width += 2 + item.size();
    }
  }
  os << "\n  law-param " << model::range_text(model::input_range("law-param")) << " in its unit ("
     << model::range_text(model::input_range("law-param-or-zero")) << " where a drag term may be 0)\n\n";
  return os.str();
}

std::string law_help() {
  std::ostringstream os;
  os << "Drag laws (--law NAME, constants with --law-param KEY=VALUE; see docs/drag-laws.md):\n";
  for (const auto& l : model::law_catalogue()) {
    os << "  " << l.name << ": " << l.reference << (l.needs_material ? " [needs --friction-angle, --bulk-density]" : "") << "\n";
    if (!l.forces.empty()) os << "      " << l.forces << "\n";
    for (const auto& p : l.parameters)
      os << "      " << p.key << " [" << p.unit << "]"
         << (p.default_value ? " default " + rounded_number(*p.default_value, 6) : " required")
         << ": " << p.meaning << "\n";
  }
  return os.str();
}

// A batch row that failed for a reason other than its input (the ODE's limits, a defect): exit 1,
// the line named.
struct BatchRowFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct BatchOutcome {
  std::string csv;                            // rows, in order, already formatted
  std::vector<Json> json;
  std::vector<std::vector<std::string>> table;
  std::vector<std::string> table_notes;       // "line N: warning: ..." under the table
  std::size_t rows_with_warnings = 0;
  // The band over the rows (ranges: printed under the table): least and greatest depth and
  // duration, and whether some row does not arrest (its depth and duration unbounded).
  double z_lo = std::numeric_limits<double>::infinity(), z_hi = -std::numeric_limits<double>::infinity();
  double t_lo = std::numeric_limits<double>::infinity(), t_hi = -std::numeric_limits<double>::infinity();
  bool unbounded = false;
  struct Failure {
    std::string message;
    bool internal = false;                    // not bad input: exit 1
  };
  std::optional<Failure> first_error;
};

// A batch cell as JSON: label columns and anything that is not a finite number stay strings,
// empty cells are null, numbers are numbers.
Json cell_json(std::string_view cell, bool label) {
  if (label) return Json(std::string(cell));
  if (cell.empty()) return Json(nullptr);
  const auto v = parse_double(cell);
  if (v && std::isfinite(*v)) return Json(*v);
  return Json(std::string(cell));
}

// `points`: the rows are the points of flag ranges, not a file's lines: numbered from 1 under
// "point", with the band over them under the table.
int run_rows(const CsvTable& t, const PredictSetup& setup, const PredictInput& flags,
             bool keep_going, Format fmt, std::ostream& out, std::ostream& err, bool quiet,
             bool points) {
  const std::string& path = t.source;
  const FieldNamer column_name{nullptr, 0, false};
  std::vector<std::pair<int, std::optional<double> PredictInput::*>> columns;
  std::vector<int> label_columns;
  for (std::size_t c = 0; c < t.header.size(); ++c) {
    const std::string& h = t.header[c];
    if (is_label_column(h)) {
      label_columns.push_back(static_cast<int>(c));
      continue;
    }
    bool known = false;
    for (const auto& [dashed, member] : case_fields()) {
      if (column_name(dashed) == h) {
        if (flags.*member)
          throw InputError("--" + dashed + " and column " + h + " of " + path +
                           " both give " + h + ": give it once (a flag only fills a column the "
                           "file lacks)");
        columns.emplace_back(static_cast<int>(c), member);
        known = true;
      }
    }
    if (!known) {
      std::string names;
      for (const auto& f : case_fields()) names += (names.empty() ? "" : ", ") + column_name(f.first);
      throw InputError(path + ": column '" + h + "' is not a case field; accepted: " + names +
                       " (and label columns id, label, name, site, note)");
    }
  }
  const std::vector<std::string> keys = result_keys();
  std::vector<std::string> skip;   // result keys that repeat an input column (froude)
  for (const auto& k : keys)
    if (t.column(k) >= 0) skip.push_back(k);

  const std::size_t n = t.lines.size();
  const unsigned threads = std::max(1u, std::min(2u, std::thread::hardware_concurrency()));
  std::vector<BatchOutcome> parts(threads);
  // A million rows take seconds: a counter on a terminal, updated every 4096 rows (a row costs
  // microseconds, so a per-row update would cost more than the row).
  Progress progress(err, "regolith predict: rows", static_cast<long>(n), progress_wanted(err, quiet));
  std::atomic<long> rows_done{0};
  constexpr std::size_t kProgressRows = 4096;
  // Runs in a worker thread: nothing may escape it (an exception there would end the process).
  auto work = [&](unsigned part) {
    BatchOutcome& o = parts[part];
    const std::size_t lo = n * part / threads, hi = n * (part + 1) / threads;
    // One allocation for the whole part: growing a 100 MB string by doubling costs more in page
    // faults than the formatting itself.
    if (fmt == Format::csv) o.csv.reserve((hi - lo) * 400);
    std::string line;
    std::vector<std::string_view> cells;
    std::vector<std::string> scratch;
    for (std::size_t r = lo; r < hi; ++r) {
      if ((r - lo) % kProgressRows == kProgressRows - 1) progress.update(rows_done += kProgressRows);
      const int line_number = points ? static_cast<int>(r) + 1 : t.lines[r].number;
      try {
        t.cells(r, cells, scratch);
      } catch (const InputError& e) {   // a ragged row is a malformed file: always stop
        o.first_error = BatchOutcome::Failure{e.what(), false};
        return;
      } catch (const std::exception& e) {
        o.first_error = BatchOutcome::Failure{t.source + " line " + std::to_string(line_number) +
                                                  ": " + e.what(), true};
        return;
      }
      line.clear();
      for (std::size_t c = 0; c < cells.size(); ++c) {
        if (c) line += ',';
        append_csv_field(line, cells[c]);
      }
      auto row_json = [&] {
        Json j;
        for (std::size_t c = 0; c < t.header.size(); ++c) {
          const bool label = std::find(label_columns.begin(), label_columns.end(),
                                       static_cast<int>(c)) != label_columns.end();
          j[t.header[c]] = cell_json(cells[c], label);
        }
        return j;
      };
      auto labels = [&] {
        std::vector<std::string> l{std::to_string(line_number)};
        for (int c : label_columns) l.push_back(md_cell(std::string(cells[c]), fmt == Format::markdown));
        return l;
      };
      auto row_failed = [&](const std::string& message) {
        if (fmt == Format::csv) {
          for (std::size_t k = 0; k < keys.size() - skip.size(); ++k) line += ',';
          o.csv += line + ',' + csv_field(message) + '\n';
        } else if (fmt == Format::json) {
          Json j = row_json();
          j["error"] = message;
          o.json.push_back(std::move(j));
        } else {
          auto row = labels();
          row.insert(row.end(), {"", "", "error", "", "", "", "", ""});
          o.table.push_back(std::move(row));
          o.table_notes.push_back("error: " + md_cell(message, fmt == Format::markdown));
        }
      };
      try {
        PredictInput in = flags;
        for (const auto& [col, member] : columns)
          if (!cells[col].empty()) in.*member = parse_number_cell(t, r, col, cells[col]);
        const FieldNamer name{&t.source, line_number, false};
        const PreparedCase prepared = prepare_case(in, setup, name);
        const model::Prediction p = predict_prepared(prepared, setup);
        if (!p.caveats.warnings.empty()) ++o.rows_with_warnings;
        if (p.regime == model::PredictedRegime::no_arrest) {
          o.unbounded = true;
        } else {
          o.z_lo = std::min(o.z_lo, p.z_stop_m);
          o.z_hi = std::max(o.z_hi, p.z_stop_m);
          o.t_lo = std::min(o.t_lo, p.t_stop_s);
          o.t_hi = std::max(o.t_hi, p.t_stop_s);
        }
        if (fmt == Format::csv) {
          const std::size_t mark = line.size();
          try {
            CsvCells out_cells{line, skip};
            visit_fields(p, prepared.derived, out_cells);
          } catch (...) {
            line.resize(mark);   // a half-written row must not stay
            throw;
          }
          if (keep_going) line += ',';
          o.csv += line;
          o.csv += '\n';
        } else if (fmt == Format::json) {
          Json j = row_json();
          JsonFields f{j};
          visit_fields(p, prepared.derived, f);
          j["law"] = p.law;
          j["path"] = p.path;
          o.json.push_back(std::move(j));
        } else {
          auto row = labels();
          const bool bounded = p.regime != model::PredictedRegime::no_arrest;
          row.insert(row.end(),
                     {shown("d_eff", prepared.derived.diameter_m) +
                          (prepared.derived.diameter_derived ? " (derived)" : ""),
                      shown("froude", p.froude), model::regime_name(p.regime),
                      bounded ? shown("z_stop", p.z_stop_m) : "unbounded",
                      bounded ? shown("t_stop", p.t_stop_s) : "unbounded",
                      shown("a_peak", p.a_peak_mps2),
                      shown("rho_p", prepared.derived.projectile_density_kgpm3) +
                          (prepared.derived.density_derived ? " (derived)" : ""),
                      p.method});
          o.table.push_back(std::move(row));
          for (const auto& w : p.caveats.warnings)
            o.table_notes.push_back((points ? "point " : "line ") + std::to_string(line_number) + ": warning: " +
                                    md_cell(w, fmt == Format::markdown));
        }
      } catch (const InputError& e) {
        if (!keep_going) {
          o.first_error = BatchOutcome::Failure{e.what(), false};
          return;
        }
        row_failed(e.what());
      } catch (const std::exception& e) {
        // Not the input's fault (the ODE's limits, a defect): the line is still named.
        const std::string message =
            t.source + " line " + std::to_string(line_number) + ": " + e.what();
        if (!keep_going) {
          o.first_error = BatchOutcome::Failure{message, true};
          return;
        }
        row_failed(message);
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned i = 1; i < threads; ++i) pool.emplace_back(work, i);
  work(0);
  for (auto& th : pool) th.join();
  progress.finish();
  for (const auto& part : parts)   // parts are in row order
    if (part.first_error) {
      if (part.first_error->internal) throw BatchRowFailure(part.first_error->message);
      throw InputError(part.first_error->message);
    }

  std::size_t warned = 0;
  for (const auto& part : parts) warned += part.rows_with_warnings;
  if (fmt == Format::csv) {
    std::string header;
    for (std::size_t c = 0; c < t.header.size(); ++c) header += (c ? "," : "") + csv_field(t.header[c]);
    for (const auto& k : keys)
      if (std::find(skip.begin(), skip.end(), k) == skip.end()) header += "," + k;
    if (keep_going) header += ",error";
    out << header << '\n';
    for (const auto& part : parts) out << part.csv;
  } else if (fmt == Format::json) {
    Json arr = Json::array();
    for (auto& part : parts)
      for (auto& j : part.json) arr.push_back(std::move(j));
    out << json_text(arr) << '\n';
  } else {
    const bool markdown = fmt == Format::markdown;
    std::vector<std::string> header{points ? "point" : "line"};
    for (int c : label_columns) header.push_back(md_cell(t.header[c], markdown));
    header.insert(header.end(), {"D [m]", "Fr", "regime", "z_stop [m]", "t_stop [s]",
                                 "a_peak [m/s^2]", "rho_p [kg/m^3]", "method"});
    std::vector<std::vector<std::string>> rows;
    for (auto& part : parts)
      for (auto& r : part.table) rows.push_back(std::move(r));
    out << render_table(header, rows, markdown);
    bool first = true;
    for (const auto& part : parts)
      for (const auto& note : part.table_notes) {
        if (first && markdown) out << "\n";
        first = false;
        out << (markdown ? "- " : "") << note << '\n';
      }
    if (points) {
      BatchOutcome all;
      for (const auto& part : parts) {
        all.z_lo = std::min(all.z_lo, part.z_lo), all.z_hi = std::max(all.z_hi, part.z_hi);
        all.t_lo = std::min(all.t_lo, part.t_lo), all.t_hi = std::max(all.t_hi, part.t_hi);
        all.unbounded = all.unbounded || part.unbounded;
      }
      auto band = [&](double lo, double hi, const char* unit) {
        if (!(lo <= hi)) return std::string("unbounded");
        return rounded_number(lo, 4) + "-" + (all.unbounded ? std::string("unbounded") : rounded_number(hi, 4) + " " + unit);
      };
      out << (markdown ? "\n" : "") << "Band over the " << n << " points: z_stop "
          << band(all.z_lo, all.z_hi, "m") << ", t_stop " << band(all.t_lo, all.t_hi, "s")
          << (all.unbounded ? " (some points do not arrest)" : "") << "\n";
    }
  }
  // One line, not one a row: a batch of a million cases must not flood the terminal.
  if (warned > 0)
    err << "regolith predict: warning: " << warned << " of " << n << " rows carry warnings ("
        << (fmt == Format::csv || fmt == Format::json ? "the warnings key" : "listed under the table")
        << ")\n";
  return kExitOk;
}

int run_batch(const std::string& path, const PredictSetup& setup, const PredictInput& flags,
              bool keep_going, Format fmt, std::ostream& out, std::ostream& err, bool quiet) {
  return run_rows(read_csv_file(path), setup, flags, keep_going, fmt, out, err, quiet, false);
}

// --friction-angle, --bulk-density, --velocity given as LO:HI[:N] (N points, ends included;
// 11 when left out): their values, else nothing.
std::optional<std::vector<double>> flag_range(const po::variables_map& vm, const std::string& flag) {
  if (!vm.count(flag)) return std::nullopt;
  const std::string text = vm[flag].as<std::string>();
  const auto colons = std::count(text.begin(), text.end(), ':');
  if (colons == 0) return std::nullopt;
  const std::string full = colons == 1 ? text + ":11" : text;
  const SweepText t = split_sweep(flag, full);
  const double lo = parse_flag_number(flag, t.lo), hi = parse_flag_number(flag, t.hi);
  for (const double end : {lo, hi})   // the ends named as the flag's, before any row is made
    if (const auto problem = model::range_problem(flag, end, "--" + flag + " " + text))
      throw InputError(*problem);
  return sweep_values(flag, text, lo, hi, t.n, 2, 10000);
}

std::string trace_file(const model::Trajectory& tr, const PreparedCase& c,
                       const model::Prediction& p) {
  std::string s;
  s += "# regolith trace v1\n";
  s += "# source = regolith predict (law " + p.law + ", ode, " +
       integrate::termination_name(tr.status) + ")\n";
  s += "# gravity_mps2 = " + exact_number(c.context.gravity_mps2) + "\n";
  s += "# diameter_m = " + exact_number(c.context.projectile.diameter_m) + "\n";
  s += "# mass_kg = " + exact_number(c.context.projectile.mass_kg) + "\n";
  s += "# froude = " + exact_number(p.froude) + "\n";
  s += "# signal = kinematic; z, v, a positive downward; z from first contact\n";
  s += "t,z,v,a\n";
  for (const auto& x : tr.samples) append_csv_row(s, {x.t, x.z, x.v, x.a});
  return s;
}

model::Method parse_method(const std::string& m) {
  if (m == "auto") return model::Method::automatic;
  if (m == "closed") return model::Method::closed;
  if (m == "ode") return model::Method::ode;
  throw InputError("--method = " + m + " is not accepted: use auto, closed or ode");
}

}  // namespace

int predict_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  po::options_description desc("Options (SI units; angles in degrees)");
  desc.add_options()("help", "show this help");
  const std::map<std::string, std::string> units{
      {"mass", "projectile mass [kg]"},
      {"diameter", "projectile diameter [m] (effective diameter for a lander)"},
      {"gravity", "gravity [m/s^2]"},
      {"velocity", "impact speed at first contact [m/s]"},
      {"froude", "Froude number v / sqrt(g D), instead of --velocity"},
      {"friction-angle", "regolith internal friction angle [deg], in (0, 90)"},
      {"bulk-density", "regolith bulk density [kg/m^3]"},
      {"alpha", "friction scaling constant of Eq. 10 (default 19.6)"},
      {"eta", "inertial drag scaling constant of Eq. 11 (default 3.7)"},
      {"z1-ratio", "z_1 / D, depth where friction saturates (default 0.4)"},
      {"f0-prime", "fit path: f'_o = f_o / g [kg]"},
      {"h-prime", "fit path: h' = h D [kg]"},
      {"projectile-density", "projectile bulk density [kg/m^3] (default: m / sphere volume)"},
      {"area", "projectile cross-section [m^2] (default: pi D^2 / 4)"}};
  for (const auto& [dashed, member] : case_fields())
    desc.add_options()(dashed.c_str(), po::value<std::string>(), units.at(dashed).c_str());
  desc.add_options()
      ("law", po::value<std::string>()->default_value("sunday2022"), "drag law (see below)")
      ("law-param", po::value<std::vector<std::string>>()->composing(), "KEY=VALUE constant of the law (repeatable)")
      ("constants", po::value<std::string>(),
       "constants file (TOML, docs/calibration.md): alpha, eta, z1' of the physical path")
      ("method", po::value<std::string>()->default_value("auto"),
       "auto (closed form where exact), closed, ode")
      ("rtol", po::value<std::string>(), "ODE relative tolerance per step (default 1e-12)")
      ("trajectory", po::value<std::string>(), "write the time history t,z,v,a to FILE.csv (ODE)")
      ("samples", po::value<std::string>()->default_value("2000"), "rows of --trajectory")
      ("trajectory-spacing", po::value<std::string>()->default_value("linear"),
       "rows of --trajectory in time: linear (evenly over the run) or log (t = 0, then "
       "geometrically from 1e-3 of the contact time D / v to the end: resolves the contact of a "
       "long no-arrest run)")
      ("batch", po::value<std::string>(), "CASES.csv: one case a row")
      ("keep-going", "in --batch, write bad rows with an error column instead of stopping")
      ("quiet", "in --batch, no progress counter on the terminal (nothing else changes)")
      ("format", po::value<std::string>()->default_value("table"), "table, markdown, json or csv");

  po::variables_map vm;
  if (!parse_command_line("predict", args, desc, vm, err)) return kExitBadInput;
  if (vm.count("help")) {
    out << usage() << desc << "\n" << law_help();
    return kExitOk;
  }

  try {
    const Format fmt = parse_format(vm["format"].as<std::string>());
    // --trajectory checked before any work; neither input may be written over.
    util::OutputTransaction outputs;
    for (const char* f : {"constants", "batch"})
      if (vm.count(f)) outputs.add_input(std::string("--") + f, vm[f].as<std::string>());
    if (vm.count("trajectory") && !vm.count("batch"))
      outputs.declare("--trajectory", vm["trajectory"].as<std::string>());
    PredictSetup setup;
    setup.law = vm["law"].as<std::string>();
    if (setup.law != "sunday2022" && !model::find_law(setup.law)) {
      std::string names;
      for (const auto& l : model::law_catalogue()) names += (names.empty() ? "" : ", ") + l.name;
      throw InputError("--law = " + setup.law + " is unknown; known laws: " + names);
    }
    if (vm.count("law-param")) {
      if (setup.law == "sunday2022")
        throw InputError("--law-param is for the Table 1 laws; law sunday2022 takes its constants "
                         "from --alpha, --eta, --z1-ratio or --f0-prime, --h-prime, --z1-ratio");
      for (const auto& kv : vm["law-param"].as<std::vector<std::string>>()) {
        const auto eq = kv.find('=');
        if (eq == std::string::npos || eq == 0)
          throw InputError("--law-param = " + kv + " is not KEY=VALUE");
        setup.law_params[kv.substr(0, eq)] = parse_flag_number("law-param " + kv.substr(0, eq), kv.substr(eq + 1));
      }
    }
    if (vm.count("constants")) {
      if (setup.law != "sunday2022")
        throw InputError("--constants is for law sunday2022 (Eq. 12); law " + setup.law +
                         " takes --law-param KEY=VALUE");
      setup.constants_file = vm["constants"].as<std::string>();
      try {
        setup.constants = cases::read_constants_file(setup.constants_file).scaling.value;
      } catch (const cases::CaseFileError& e) {
        throw InputError(std::string("--constants: ") + e.what());
      }
      const std::string where = "--constants " + setup.constants_file + ": ";
      for (const auto& [range, value] : {std::pair<const char*, double>{"alpha", setup.constants->alpha},
                                         {"eta", setup.constants->eta},
                                         {"z1-ratio", setup.constants->z1_ratio}})
        if (auto problem = model::range_problem(range, value))
          throw InputError(where + *problem);
    }
    setup.options.method = parse_method(vm["method"].as<std::string>());
    if (vm.count("rtol")) {
      const double rtol = parse_flag_number("rtol", vm["rtol"].as<std::string>());
      if (!(rtol >= 1e-14 && rtol <= 1e-2))
        throw InputError("--rtol = " + exact_number(rtol) + " is out of range: must lie in [1e-14, 1e-2]");
      setup.options.ode.rtol = rtol;
      setup.options.ode.atol = rtol * 1e-3;
    }

    const std::string spacing = vm["trajectory-spacing"].as<std::string>();
    if (spacing == "log") setup.options.spacing = model::SampleSpacing::log;
    else if (spacing != "linear")
      throw InputError("--trajectory-spacing = " + spacing + " is not accepted: use linear or log");
    // Options that the run will not use: warnings, never silent.
    std::vector<std::string> unused;
    for (const char* option : {"samples", "trajectory-spacing"})
      if (!vm[option].defaulted() && !vm.count("trajectory"))
        unused.push_back(std::string("--") + option + " is not used without --trajectory and had no effect");
    const bool closed_only = setup.options.method == model::Method::closed ||
                             (setup.options.method == model::Method::automatic &&
                              setup.law == "sunday2022" && !vm.count("trajectory"));
    if (vm.count("rtol") && closed_only)
      unused.push_back("--rtol is not used by the closed forms (method " +
                       vm["method"].as<std::string>() + ", law sunday2022) and had no effect");

    // Ranges: the points' grid (every combination of the ranged flags) as rows.
    std::vector<std::pair<std::string, std::vector<double>>> ranges;
    for (const char* f : {"friction-angle", "bulk-density", "velocity"})
      if (auto v = flag_range(vm, f)) ranges.push_back({f, *v});
    PredictInput in;
    for (const auto& field : case_fields()) {
      const std::string& dashed = field.first;
      bool ranged = false;
      for (const auto& r : ranges) ranged = ranged || r.first == dashed;
      if (vm.count(dashed) && !ranged) in.*field.second = parse_flag_number(dashed, vm[dashed].as<std::string>());
    }
    if (!ranges.empty()) {
      if (vm.count("batch")) throw InputError("a range (" + ranges[0].first + " LO:HI[:N]) and --batch exclude each other");
      if (vm.count("trajectory")) throw InputError("--trajectory takes one case, not a range");
      if (vm.count("keep-going")) throw InputError("--keep-going only applies to --batch");
      std::size_t count = 1;
      for (const auto& r : ranges) count *= r.second.size();
      if (count > 100000)
        throw InputError("the ranges give " + std::to_string(count) + " points: at most 100000");
      std::string csv, header;
      for (const auto& r : ranges) {
        std::string col = r.first;
        std::replace(col.begin(), col.end(), '-', '_');
        header += col + ",";
      }
      csv = header + "label\n";
      std::vector<std::size_t> at(ranges.size(), 0);
      for (std::size_t k = 0; k < count; ++k) {
        std::string label;
        for (std::size_t i = 0; i < ranges.size(); ++i) {
          const double v = ranges[i].second[at[i]];
          csv += exact_number(v) + ",";
          label += (label.empty() ? "" : ", ") + ranges[i].first + " " + rounded_number(v, 6);
        }
        csv += csv_field(label) + "\n";
        for (std::size_t i = ranges.size(); i-- > 0;) {   // the last range varies fastest
          if (++at[i] < ranges[i].second.size()) break;
          at[i] = 0;
        }
      }
      for (const auto& w : unused) err << "regolith predict: warning: " << w << '\n';
      return run_rows(parse_csv(csv, "the ranges"), setup, in, false, fmt, out, err,
                      vm.count("quiet") > 0, true);
    }

    if (vm.count("batch")) {
      if (vm.count("trajectory")) throw InputError("--trajectory cannot be combined with --batch");
      for (const auto& w : unused) err << "regolith predict: warning: " << w << '\n';
      return run_batch(vm["batch"].as<std::string>(), setup, in, vm.count("keep-going") > 0, fmt,
                       out, err, vm.count("quiet") > 0);
    }
    if (vm.count("keep-going")) throw InputError("--keep-going only applies to --batch");

    const double samples = parse_flag_number("samples", vm["samples"].as<std::string>());
    if (!(samples >= 2 && samples <= 1e7 && samples == std::floor(samples)))
      throw InputError("--samples = " + vm["samples"].as<std::string>() +
                       " is out of range: must be an integer in [2, 10000000]");
    const PreparedCase prepared = prepare_case(in, setup, FieldNamer{});
    model::Prediction p = predict_prepared(prepared, setup);
    p.caveats.warnings.insert(p.caveats.warnings.end(), unused.begin(), unused.end());

    if (vm.count("trajectory")) {
      const model::Trajectory tr =
          trajectory_prepared(prepared, setup, static_cast<int>(samples));
      const std::string trace = trace_file(tr, prepared, p);
      outputs.stage(vm["trajectory"].as<std::string>(), trace);
    }

    // Formatted in full before anything is written, so that a failure prints nothing.
    std::string text;
    switch (fmt) {
      case Format::json: {
        Json j = to_json(p, prepared.derived);
        if (setup.constants) j["constants"] = setup.constants_file;
        text = json_text(j) + '\n';
        break;
      }
      case Format::csv: {
        std::string header, row;
        const auto keys = result_keys();
        for (std::size_t i = 0; i < keys.size(); ++i) header += (i ? "," : "") + keys[i];
        const std::vector<std::string> no_skip;
        CsvCells cells{row, no_skip};
        visit_fields(p, prepared.derived, cells);
        text = header + '\n' + row.substr(1) + '\n';
        break;
      }
      case Format::table:
      case Format::markdown:
        text = describe(p, prepared.derived, fmt == Format::markdown);
        if (setup.constants) text += "constants: " + setup.constants_file + "\n";
        break;
    }
    outputs.commit();
    for (const auto& w : p.caveats.warnings) err << "regolith predict: warning: " << w << '\n';
    out << text;
    return kExitOk;
  } catch (const InputError& e) {
    err << "regolith predict: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const BatchRowFailure& e) {
    err << "regolith predict: " << e.what() << '\n';
    return kExitInternal;
  } catch (const model::NumericalLimit& e) {
    err << "regolith predict: " << e.what()
        << "; the closed forms (--method auto, law sunday2022) are exact for every accepted input\n";
    return kExitInternal;
  }
}

}  // namespace regolith::cli
