#include "regolith/cli/invert_command.h"

#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "regolith/cases/constants_file.h"
#include "regolith/cli/csv.h"
#include "regolith/cli/errors.h"
#include "regolith/cli/gnuplot.h"
#include "regolith/util/output_transaction.h"
#include "regolith/inversion/inputs.h"
#include "regolith/cli/invert_report.h"
#include "regolith/cli/output.h"
#include "regolith/cli/progress.h"
#include "regolith/inversion/site_grid.h"
#include "regolith/inversion/solve.h"
#include "regolith/model/parameters.h"

namespace regolith::cli {

namespace po = boost::program_options;
using Json = nlohmann::ordered_json;

namespace {

std::string usage() {
  return "Usage: regolith invert --mass KG (--diameter M | --area M2) --gravity M/S2\n"
         "         (--velocity M/S [--velocity-sigma M/S] | --froude FR)\n"
         "         --depth M --depth-sigma M [--duration S --duration-sigma S]\n"
         "         --solve-for friction-angle|bulk-density|both\n"
         "         [--friction-angle DEG [--friction-angle-sigma DEG] | --bulk-density KG/M3\n"
         "          [--bulk-density-sigma KG/M3]]   (the property that is known)\n"
         "         [--friction-angle-range LO:HI] [--bulk-density-range LO:HI]   (uniform prior)\n"
         "         [--mass-sigma KG] [--diameter-sigma M] [--gravity-sigma M/S2]\n"
         "         [--alpha A [--alpha-sigma S]] [--eta E [--eta-sigma S]]\n"
         "         [--z1-ratio Z [--z1-ratio-sigma S]] [--constants FILE.toml]\n"
         "         [--projectile-density KG/M3] [--area M2]\n"
         "         [--method grid|mcmc|lsq] [--nuisance-points N]\n"
         "         [--seed S] [--walkers W] [--steps N] [--max-steps N] [--samples FILE.csv]\n"
         "         [--posterior FILE.csv] [--plot FILE.png]\n"
         "         [--batch OBS.csv [--keep-going]] [--threads N] [--format table|markdown|json|csv] [--quiet]\n\n"
         "Inverts a measured penetration depth (from first contact) and optionally a collision\n"
         "duration (compared with the model's t_stop_vstar) for the regolith's friction angle, its\n"
         "bulk density, or both: Sunday et al. 2022 Eq. 12, Gaussian likelihood, uniform prior,\n"
         "posterior by deterministic adaptive quadrature; every uncertain input (a --*-sigma) is a\n"
         "nuisance marginalized by Gauss-Hermite quadrature, stated in the output. Reports median,\n"
         "MAP, equal-tailed 68 % and 95 % intervals and flags (docs/inversion.md).\n"
         "`both` needs a second observable (a duration, or several impacts of one --batch site):\n"
         "from one depth alone it is flagged degenerate. Every format shows the derived inputs\n"
         "(projectile density, D' from --area alone, Fr, regime at the median) and the caveats\n"
         "(e.g. Fr > 10, beyond the tested range: flag beyond_tested_froude).\n\n"
         "Batch: one impact a row, columns named like the flags with '_' (mass, diameter,\n"
         "velocity|froude, depth, depth_sigma, ..., solve_for, friction_angle|bulk_density);\n"
         "flags given on the command line fill columns a file lacks (a flag and a column for\n"
         "the same field is an error). Without a `site` column each row is inverted alone and\n"
         "its output row repeats the input with median, map, ci68_lo, ci68_hi, ci95_lo,\n"
         "ci95_hi, method, flags, the derived inputs and warnings appended (for both: prefixed\n"
         "friction_angle_ and bulk_density_). Rows sharing a `site` are one surface: one\n"
         "posterior and one output row per site (site, impacts, lines, then the results); their\n"
         "gravity, known property, priors and constants must agree. Every --format applies.\n"
         "On a terminal, long runs (both, mcmc, --batch) show a progress counter on stderr.\n\n"
         "Example (the paper's 1 kg, 10 cm sphere at 0.1 +/- 0.005 m/s on Phobos, 7.4 +/- 0.5 cm\n"
         "deep, bulk density 1400 kg/m^3 known):\n"
         "  regolith invert --mass 1 --diameter 0.1 --gravity 0.006 --velocity 0.1 \\\n"
         "                  --velocity-sigma 0.005 --depth 0.074 --depth-sigma 0.005 \\\n"
         "                  --solve-for friction-angle --bulk-density 1400\n\n";
}

struct Settings {
  inversion::SolveOptions solve;
  std::string samples_path;          // --samples FILE.csv (mcmc)
  std::string* samples_text = nullptr;   // where mcmc leaves that file's text, written last
};

// The samples file of --method mcmc: one row per kept sample (step-major), every coordinate and
// its log density.
std::string samples_csv(const inversion::McmcPosterior& m) {
  std::string s = "# regolith samples v1\n# method = mcmc (affine-invariant ensemble, stretch move); " +
                  std::to_string(m.chain.walkers) + " walkers, " +
                  std::to_string(m.chain.kept_steps) + " kept steps after " +
                  std::to_string(m.chain.burn_in_steps) +
                  " burn-in; free parameters in deg or kg/m^3, nuisances standardized (u = (value - mean) / sigma)\n";
  for (const auto& c : m.coordinates) s += c.name + ",";
  s += "log_density\n";
  const int d = m.chain.dimension;
  const std::size_t n = m.chain.log_density.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < d; ++k) {
      append_exact_number(s, m.chain.samples[i * d + k]);
      s += ',';
    }
    const double ld = m.chain.log_density[i];
    append_exact_number(s, ld);
    s += '\n';
  }
  return s;
}

// "line 3: " for a batch row, "" for the command line.
std::string site_label(const inversion::SiteProblem& site) {
  if (site.impacts.empty() || site.impacts[0].label.rfind("line", 0) != 0) return "";
  std::string s;
  for (const auto& im : site.impacts) s += (s.empty() ? "" : ", ") + im.label;
  return s + ": ";
}

std::string breakdown(const inversion::SiteProblem& site) {
  return site_label(site) + "the model's arithmetic breaks down at these inputs (a non-finite "
         "value inside the forward model or a quadrature): they lie far outside the tested range "
         "(docs/inversion.md, \"Accepted ranges\")";
}

// One site's posterior by the chosen method (the library's front door), its failures as
// InputError (exit 2) in the command's words.
inversion::SitePosterior solve_checked(const inversion::SiteProblem& site, const Settings& s) {
  try {
    if (!s.samples_text) return inversion::solve(site, s.solve);
    inversion::McmcPosterior chain;
    inversion::SitePosterior post = inversion::solve(site, s.solve, &chain);
    if (s.solve.method == inversion::Method::mcmc) *s.samples_text = samples_csv(chain);
    return post;
  } catch (const inversion::NoPosterior& e) {
    throw InputError(e.what());
  } catch (const inversion::GridTooLarge& e) {
    throw InputError(std::string("--method grid: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  } catch (const inversion::ArithmeticBreakdown&) {
    // Inputs the accepted ranges let through but the arithmetic does not hold for: named as
    // such, exit 2, never an internal error.
    throw InputError(breakdown(site));
  }
}

// --constants FILE: the scaling constants and their covariance from a calibration, instead of
// the paper's values; not combined with --alpha, --eta, --z1-ratio or their sigmas.
void apply_constants_file(const po::variables_map& vm, inversion::SiteProblem& site) {
  if (!vm.count("constants")) return;
  for (const char* f : {"alpha", "eta", "z1-ratio", "alpha-sigma", "eta-sigma", "z1-ratio-sigma"})
    if (vm.count(f))
      throw InputError(std::string("--") + f + " cannot be combined with --constants (the file "
                       "carries alpha, eta, z1' and their covariance)");
  try {
    site.constants = cases::read_constants_file(vm["constants"].as<std::string>()).scaling;
  } catch (const cases::CaseFileError& e) {
    throw InputError(std::string("--constants: ") + e.what());
  }
}

std::string underscored(std::string s) {
  std::replace(s.begin(), s.end(), '-', '_');
  return s;
}

// Label columns: passed through to the output, never read as inputs.
bool is_label_column(const std::string& h) {
  return h == "site" || h == "id" || h == "label" || h == "name" || h == "note";
}

// One output row of a batch: its leading cells (the input row, or site, impacts, lines), then
// either a report or an error.
struct BatchRow {
  std::vector<std::string> lead;
  std::string lines;                     // the file lines it came from, ';'-joined
  std::optional<InvertReport> report;
  std::string error;
};

// A JSON value for an input cell: a number where it reads as one, else its text.
Json cell_json(const std::string& cell) {
  const auto v = parse_double(cell);
  if (v && std::isfinite(*v)) return Json(*v);
  return Json(cell);
}

void write_batch(const std::vector<BatchRow>& rows, const std::vector<std::string>& lead_header,
                 bool sites, inversion::FreeSet free_set, bool keep_going, Format fmt,
                 std::ostream& out) {
  switch (fmt) {
    case Format::json: {
      Json arr = Json::array();
      for (const auto& r : rows) {
        Json j;
        if (sites) {
          j["site"] = r.lead[0];
          j["impacts"] = std::stol(r.lead[1]);
        } else {
          for (std::size_t c = 0; c < lead_header.size(); ++c)
            j[lead_header[c]] = is_label_column(lead_header[c]) ? Json(r.lead[c])
                                                                : cell_json(r.lead[c]);
        }
        j["lines"] = r.lines;
        if (r.report) {
          // Named: items() of a temporary would walk a destroyed object.
          const Json result = report_json(*r.report);
          for (const auto& el : result.items()) j[el.key()] = el.value();
        } else {
          j["error"] = r.error;
        }
        arr.push_back(std::move(j));
      }
      // Labels may hold invalid UTF-8: replaced by U+FFFD, so the output is valid JSON.
      out << arr.dump(2, ' ', false, Json::error_handler_t::replace) << '\n';
      return;
    }
    case Format::csv: {
      std::string text;
      for (std::size_t c = 0; c < lead_header.size(); ++c)
        text += (c ? "," : "") + csv_field(lead_header[c]);
      const auto columns = batch_result_columns(free_set);
      for (const auto& c : columns) text += "," + c;
      if (keep_going) text += ",error";
      text += '\n';
      for (const auto& r : rows) {
        std::string row;
        for (std::size_t c = 0; c < r.lead.size(); ++c) {
          if (c) row += ',';
          append_csv_field(row, r.lead[c]);
        }
        if (r.report) {
          append_batch_result(row, *r.report);
          if (keep_going) row += ',';
        } else {
          row.append(columns.size(), ',');
          row += "," + csv_field(r.error);
        }
        text += row + '\n';
      }
      out << text;
      return;
    }
    case Format::table:
    case Format::markdown: {
      const bool md = fmt == Format::markdown;
      // Markdown cells cannot hold a bare '|': escaped, so that every row has one column count.
      auto cell = [md](std::string c) {
        if (!md) return c;
        std::string e;
        for (char ch : c) {
          if (ch == '|') e += '\\';
          e += ch;
        }
        return e;
      };
      std::vector<std::string> header;
      std::vector<std::size_t> lead_cols;   // which lead cells a table shows
      if (sites) {
        header = {"site", "impacts", "lines"};
        lead_cols = {0, 1};
      } else {
        header = {"line"};
        for (std::size_t c = 0; c < lead_header.size(); ++c)
          if (is_label_column(lead_header[c])) {
            header.push_back(lead_header[c]);
            lead_cols.push_back(c);
          }
      }
      for (const auto& h : batch_table_header(free_set)) header.push_back(h);
      if (keep_going) header.push_back("error");
      std::vector<std::vector<std::string>> cells;
      for (const auto& r : rows) {
        std::vector<std::string> c;
        for (std::size_t k : lead_cols) c.push_back(cell(r.lead[k]));
        if (sites) c.push_back(r.lines);
        else c.insert(c.begin(), r.lines);
        if (r.report) {
          for (auto& x : batch_table_cells(*r.report)) c.push_back(cell(x));
          if (keep_going) c.push_back("");
        } else {
          c.resize(header.size() - 1);
          c.push_back(cell(r.error));
        }
        cells.push_back(std::move(c));
      }
      out << render_table(header, cells, md);
      return;
    }
  }
}

int run_batch(const std::string& path, const po::variables_map& vm, const Settings& batch_settings,
              bool keep_going, Format fmt, std::ostream& out, std::ostream& err, bool quiet,
              int threads) {
  Settings settings = batch_settings;
  const CsvTable t = read_csv_file(path);
  std::map<std::string, int> col;
  for (std::size_t c = 0; c < t.header.size(); ++c) {
    const std::string& h = t.header[c];
    bool known = is_label_column(h);
    for (const auto& k : inversion::invert_input_keys()) known = known || h == underscored(k.key);
    if (!known)
      throw InputError(path + ": column '" + h + "' is not an input of regolith invert (see "
                       "regolith invert --help)");
    col[h] = static_cast<int>(c);
  }
  // A flag fills a column the file lacks; a flag and a column for the same field would leave
  // one of them silently unused.
  for (const auto& k : inversion::invert_input_keys())
    if (vm.count(k.key) && col.count(underscored(k.key)))
      throw InputError(std::string("--") + k.key + " cannot be combined with the " +
                       underscored(k.key) + " column of " + path +
                       ": give it once (a flag fills only a column the file lacks)");
  const int site_col = col.count("site") ? col["site"] : -1;
  std::vector<std::string_view> cells;
  std::vector<std::string> scratch;
  // The sources of one row: its cell when present and non-empty, else the flag.
  auto row_source = [&](std::size_t r, std::vector<std::string>& values) {
    t.cells(r, cells, scratch);
    values.assign(cells.begin(), cells.end());
    const int line = t.lines[r].number;
    inversion::FieldSource src;
    src.get = [&](const std::string& key) -> std::optional<std::string> {
      const auto it = col.find(underscored(key));
      if (it != col.end() && !values[it->second].empty()) return values[it->second];
      if (vm.count(key)) return vm[key].as<std::string>();
      return std::nullopt;
    };
    src.name = [&, line](const std::string& key) {
      return col.count(underscored(key)) ? path + " line " + std::to_string(line) + ": " +
                                               underscored(key)
                                         : "--" + key;
    };
    return src;
  };

  // Group rows into sites (each row its own without a site column), keeping file order.
  std::vector<std::string> order;
  std::map<std::string, std::vector<std::size_t>> groups;
  for (std::size_t r = 0; r < t.lines.size(); ++r) {
    std::string key = "#" + std::to_string(r);
    if (site_col >= 0) {
      t.cells(r, cells, scratch);
      key = std::string(cells[site_col]);
      if (key.empty())
        throw InputError(path + " line " + std::to_string(t.lines[r].number) +
                         ": site is empty (every row of a file with a site column names its site)");
    }
    if (!groups.count(key)) order.push_back(key);
    groups[key].push_back(r);
  }

  // Read every row (or site) first, in file order, then solve them on `threads` workers: each
  // result lands in its own slot, so the output is the same at any thread count. Without
  // --keep-going the first bad row in file order is the error, as with one thread; workers skip
  // rows after a known error.
  std::vector<BatchRow> out_rows(order.size());
  std::vector<std::optional<inversion::SiteProblem>> problems(order.size());
  std::vector<std::vector<bool>> from_areas(order.size());
  std::optional<inversion::FreeSet> free_set;
  for (std::size_t g = 0; g < order.size(); ++g) {
    const std::string& key = order[g];
    const auto& rows = groups[key];
    BatchRow& row = out_rows[g];
    for (std::size_t r : rows)
      row.lines += (row.lines.empty() ? "" : ";") + std::to_string(t.lines[r].number);
    if (site_col >= 0) {
      row.lead = {key, std::to_string(rows.size()), row.lines};
    } else {
      t.cells(rows[0], cells, scratch);
      row.lead.assign(cells.begin(), cells.end());
    }
    try {
      inversion::SiteProblem site;
      std::vector<bool> from_area;
      std::vector<std::string> values, first_values;
      for (std::size_t n = 0; n < rows.size(); ++n) {
        const inversion::FieldSource src = row_source(rows[n], values);
        if (n == 0) {
          site = inversion::read_site(src);
          apply_constants_file(vm, site);
          first_values = values;
        } else {
          // Site-level fields must agree with the site's first row.
          for (const auto& k : inversion::invert_input_keys()) {
            if (!k.site_level) continue;
            const auto it = col.find(underscored(k.key));
            if (it == col.end() || values[it->second] == first_values[it->second]) continue;
            throw InputError(src.name(k.key) + " = '" + values[it->second] + "' differs from '" +
                             first_values[it->second] + "' on line " +
                             std::to_string(t.lines[rows[0]].number) + " of site " + key +
                             " (a site shares gravity, known property, priors and constants)");
          }
        }
        bool area_only = false;
        site.impacts.push_back(inversion::read_impact(src, "line " + std::to_string(t.lines[rows[n]].number),
                                           site.gravity_mps2.value, &area_only));
        from_area.push_back(area_only);
      }
      if (free_set && *free_set != site.solve_for)
        throw InputError(path + " line " + std::to_string(t.lines[rows[0]].number) +
                         ": solve_for differs from earlier rows (one batch solves for one set)");
      free_set = site.solve_for;
      problems[g] = std::move(site);
      from_areas[g] = std::move(from_area);
    } catch (const InputError& e) {
      if (!keep_going) throw;
      row.error = e.what();
    }
  }

  // Rows run on one thread each; a batch of one row or site gives its grid the threads instead.
  settings.solve.grid.threads = order.size() == 1 ? threads : 1;
  Progress progress(err, std::string("regolith invert: ") + (site_col >= 0 ? "sites" : "rows"),
                    static_cast<long>(order.size()), progress_wanted(err, quiet));
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> first_error{order.size()};   // file order of the first failed solve
  std::vector<std::exception_ptr> failures(order.size());
  auto work = [&] {
    for (std::size_t g; (g = next++) < order.size();) {
      if (problems[g] && g < first_error.load()) {
        try {
          out_rows[g].report = make_report(*problems[g], from_areas[g], solve_checked(*problems[g], settings));
        } catch (const InputError& e) {
          // A solve's refusal names no row: say which one it was.
          const std::string where = site_col >= 0 ? path + " site " + order[g] + " (lines " + out_rows[g].lines + ")"
                                                  : path + " line " + out_rows[g].lines;
          const std::string text = where + ": " + e.what();
          if (keep_going) {
            out_rows[g].error = text;
          } else {
            failures[g] = std::make_exception_ptr(InputError(text));
            for (std::size_t f = first_error.load(); g < f && !first_error.compare_exchange_weak(f, g);) {
            }
          }
        } catch (...) {   // an internal error: reported as such by the caller, first in file order
          failures[g] = std::current_exception();
          for (std::size_t f = first_error.load(); g < f && !first_error.compare_exchange_weak(f, g);) {
          }
        }
      }
      progress.step();
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < std::min<int>(threads, static_cast<int>(order.size())); ++i) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  for (const auto& f : failures)
    if (f) std::rethrow_exception(f);
  progress.finish();
  std::vector<std::string> lead_header;
  if (site_col >= 0) lead_header = {"site", "impacts", "lines"};
  else lead_header = t.header;
  write_batch(out_rows, lead_header, site_col >= 0,
              free_set.value_or(inversion::FreeSet::friction_angle), keep_going, fmt, out);
  return kExitOk;
}

}  // namespace

int invert_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  po::options_description desc("Options (SI units; angles in degrees)");
  desc.add_options()("help", "show this help");
  for (const auto& k : inversion::invert_input_keys())
    desc.add_options()(k.key, po::value<std::string>(), k.help);
  desc.add_options()
      ("method", po::value<std::string>()->default_value("grid"),
       "grid (deterministic quadrature), mcmc (ensemble sampler) or lsq (MAP + Laplace band)")
      ("seed", po::value<std::string>(), "mcmc: random seed (default 1); same seed, same chain")
      ("walkers", po::value<std::string>(), "mcmc: walkers (even; default 32)")
      ("steps", po::value<std::string>(), "mcmc: first run, steps per walker (default 2000)")
      ("max-steps", po::value<std::string>(),
       "mcmc: cap on steps per walker, extensions to 50 autocorrelation times included (40000)")
      ("samples", po::value<std::string>(), "mcmc: write the kept samples to FILE.csv")
      ("constants", po::value<std::string>(),
       "constants file (TOML, regolith calibrate --out): alpha, eta, z1' and their covariance, "
       "marginalized")
      ("nuisance-points", po::value<std::string>(),
       "Gauss-Hermite points per nuisance (default: chosen from the data)")
      ("posterior", po::value<std::string>(), "write the posterior density to FILE.csv")
      ("plot", po::value<std::string>(), "draw the posterior with its bands to FILE.png")
      ("batch", po::value<std::string>(), "invert every row (or site) of OBS.csv")
      ("keep-going", "with --batch: report a bad row in an error column and go on")
      ("threads", po::value<std::string>(),
       "worker threads, 1-64 (default: the machine's cores): the rows of a --batch, or the grid "
       "of one --solve-for both inversion or of a batch's only site; the output is the same at "
       "any count")
      ("format", po::value<std::string>()->default_value("table"), "table, markdown, json or csv")
      ("quiet", "no progress counter on the terminal (nothing else changes)");

  po::variables_map vm;
  if (!parse_command_line("invert", args, desc, vm, err)) return kExitBadInput;
  if (vm.count("help")) {
    out << usage() << desc << "\n";
    return kExitOk;
  }

  try {
    const Format fmt = parse_format(vm["format"].as<std::string>());
    Settings settings;
    const std::string method = vm["method"].as<std::string>();
    const std::optional<inversion::Method> m = inversion::method_named(method);
    if (!m) throw InputError("--method = " + method + " is not accepted: use grid, mcmc or lsq");
    inversion::SolveOptions& so = settings.solve;
    so.method = *m;
    const bool mcmc = so.method == inversion::Method::mcmc;
    auto integer = [&](const char* flag, double lo, double hi) {
      const std::string text = vm[flag].as<std::string>();
      const double v = parse_flag_number(flag, text);
      if (!(v >= lo && v <= hi && v == std::floor(v)))
        throw InputError(std::string("--") + flag + " = " + text +
                         " is out of range: must be an integer in [" + exact_number(lo) + ", " +
                         exact_number(hi) + "]");
      return static_cast<long long>(v);
    };
    for (const char* f : {"seed", "walkers", "steps", "max-steps", "samples"})
      if (vm.count(f) && !mcmc)
        throw InputError(std::string("--") + f + " applies only with --method mcmc");
    if (vm.count("seed")) so.seed = static_cast<std::uint64_t>(integer("seed", 0, 9e15));
    if (vm.count("walkers")) so.mcmc.walkers = static_cast<int>(integer("walkers", 4, 4096));
    if (vm.count("steps")) so.mcmc.steps = integer("steps", 100, 1e8);
    if (vm.count("max-steps")) so.mcmc.max_steps = integer("max-steps", 100, 1e8);
    if (vm.count("samples")) settings.samples_path = vm["samples"].as<std::string>();
    {
      const std::string bad = so.mcmc.check();
      if (!bad.empty()) throw InputError(bad);
    }
    if (vm.count("nuisance-points")) {
      const double n = parse_flag_number("nuisance-points", vm["nuisance-points"].as<std::string>());
      if (!(n >= 1 && n <= 64 && n == std::floor(n)))
        throw InputError("--nuisance-points = " + vm["nuisance-points"].as<std::string>() +
                         " is out of range: must be an integer in [1, 64]");
      so.grid.nuisance_points = static_cast<int>(n);
    }

    const bool quiet = vm.count("quiet") > 0;
    const int threads =
        vm.count("threads") ? static_cast<int>(integer("threads", 1, 64))
                            : static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 64u));
    // A batch runs its rows on the threads (run_batch); one inversion gives them to its grid.
    so.grid.threads = threads;
    // Every file the command reads or writes, checked before any work (two outputs on one
    // file, an output over an input, a missing folder: exit 2 naming the flags).
    util::OutputTransaction files;
    for (const char* f : {"batch", "constants"})
      if (vm.count(f)) files.add_input(std::string("--") + f, vm[f].as<std::string>());
    if (!vm.count("batch"))
      for (const char* f : {"posterior", "plot", "samples"})
        if (vm.count(f)) files.declare(std::string("--") + f, vm[f].as<std::string>());

    // The 1-D density curve only for the outputs that draw or list it: it costs several times
    // the summary itself (docs/performance.md, "Batch inversions").
    so.grid.grid.curve_points =
        !vm.count("batch") && (vm.count("plot") || vm.count("posterior")) ? 401 : 0;
    if (vm.count("batch")) {
      for (const char* f : {"posterior", "plot", "samples"})
        if (vm.count(f))
          throw InputError(std::string("--") + f + " applies to one inversion, not to --batch");
      std::ostringstream os;
      run_batch(vm["batch"].as<std::string>(), vm, settings, vm.count("keep-going") > 0, fmt, os,
                err, quiet, threads);
      out << os.str();
      return kExitOk;
    }
    if (vm.count("keep-going")) throw InputError("--keep-going applies only with --batch");

    inversion::FieldSource flags;
    flags.get = [&](const std::string& key) -> std::optional<std::string> {
      if (!vm.count(key)) return std::nullopt;
      return vm[key].as<std::string>();
    };
    flags.name = [](const std::string& key) { return "--" + key; };
    inversion::SiteProblem site = inversion::read_site(flags);
    apply_constants_file(vm, site);
    bool area_only = false;
    site.impacts.push_back(inversion::read_impact(flags, "the impact", site.gravity_mps2.value, &area_only));
    if ((vm.count("plot") || vm.count("posterior")) && so.method != inversion::Method::grid &&
        site.solve_for == inversion::FreeSet::both)
      throw InputError("--plot and --posterior with --solve-for both need --method grid (for "
                       "mcmc, --samples FILE.csv has the joint samples)");
    std::string samples;
    if (!settings.samples_path.empty()) settings.samples_text = &samples;
    // Progress for the runs that take seconds: the 2-D grid and the sampler.
    // The grid and the sampler report; the counter shows only once a run passes half a
    // second, so a quick one stays silent. lsq has no count to show.
    Progress progress(err, mcmc ? "regolith invert: mcmc steps" : "regolith invert: grid", 0,
                      so.method != inversion::Method::lsq && progress_wanted(err, quiet));
    so.progress = progress.callback();
    const InvertReport report = make_report(site, {area_only}, solve_checked(site, settings));
    progress.finish();
    const inversion::SitePosterior& post = report.post;

    std::ostringstream os;
    print_report(report, fmt, os);
    // Staged while the command runs and put in place together, or none of them.
    if (vm.count("plot")) plot_report(files, report, vm["plot"].as<std::string>(), "--plot");
    if (vm.count("posterior")) files.stage(vm["posterior"].as<std::string>(), posterior_csv(post));
    if (!settings.samples_path.empty()) files.stage(settings.samples_path, samples);
    files.commit();
    out << os.str();
    return kExitOk;
  } catch (const InputError& e) {
    err << "regolith invert: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const ToolError& e) {
    err << "regolith invert: " << e.what() << '\n';
    return kExitInternal;
  }
}

}  // namespace regolith::cli
