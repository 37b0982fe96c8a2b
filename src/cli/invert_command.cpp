#include "regolith/cli/invert_command.h"

#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include "regolith/cli/csv.h"
#include "regolith/cli/errors.h"
#include "regolith/cli/invert_inputs.h"
#include "regolith/cli/invert_report.h"
#include "regolith/cli/output.h"
#include "regolith/inversion/grid_posterior.h"
#include "regolith/inversion/site_grid.h"

namespace regolith::cli {

namespace po = boost::program_options;
using Json = nlohmann::ordered_json;

namespace {

std::string usage() {
  return "Usage: regolith invert --mass KG --diameter M --gravity M/S2\n"
         "         (--velocity M/S [--velocity-sigma M/S] | --froude FR)\n"
         "         --depth M --depth-sigma M [--duration S --duration-sigma S]\n"
         "         --solve-for friction-angle|bulk-density|both\n"
         "         [--friction-angle DEG [--friction-angle-sigma DEG] | --bulk-density KG/M3\n"
         "          [--bulk-density-sigma KG/M3]]   (the property that is known)\n"
         "         [--friction-angle-range LO:HI] [--bulk-density-range LO:HI]   (uniform prior)\n"
         "         [--mass-sigma KG] [--diameter-sigma M] [--gravity-sigma M/S2]\n"
         "         [--alpha A [--alpha-sigma S]] [--eta E [--eta-sigma S]]\n"
         "         [--z1-ratio Z [--z1-ratio-sigma S]] [--projectile-density KG/M3] [--area M2]\n"
         "         [--method grid] [--nuisance-points N] [--posterior FILE.csv] [--plot FILE.png]\n"
         "         [--batch OBS.csv [--keep-going]] [--format table|markdown|json|csv]\n\n"
         "Inverts a measured penetration depth (from first contact) and optionally a collision\n"
         "duration (compared with the model's t_stop_vstar) for the regolith's friction angle, its\n"
         "bulk density, or both: Sunday et al. 2022 Eq. 12, Gaussian likelihood, uniform prior,\n"
         "posterior by deterministic adaptive quadrature; every uncertain input (a --*-sigma) is a\n"
         "nuisance marginalized by Gauss-Hermite quadrature, stated in the output. Reports median,\n"
         "MAP, equal-tailed 68 % and 95 % intervals and flags (docs/inversion.md).\n"
         "`both` needs a second observable (a duration, or several impacts of one --batch site):\n"
         "from one depth alone it is flagged degenerate.\n\n"
         "Batch: one impact a row, columns named like the flags with '_' (mass, diameter,\n"
         "velocity|froude, depth, depth_sigma, ..., solve_for, friction_angle|bulk_density);\n"
         "flags given on the command line fill columns a file lacks. Without a `site` column each\n"
         "row is inverted alone and its output row repeats the input with median, map, ci68_lo,\n"
         "ci68_hi, ci95_lo, ci95_hi, method, flags appended (for both: prefixed friction_angle_ and\n"
         "bulk_density_). Rows sharing a `site` are one surface: one posterior and one output row\n"
         "per site (site, impacts, lines, then the results); their gravity, known property, priors\n"
         "and constants must agree.\n\n"
         "Example (the paper's 1 kg, 10 cm sphere at 0.1 +/- 0.005 m/s on Phobos, 7.4 +/- 0.5 cm\n"
         "deep, bulk density 1400 kg/m^3 known):\n"
         "  regolith invert --mass 1 --diameter 0.1 --gravity 0.006 --velocity 0.1 \\\n"
         "                  --velocity-sigma 0.005 --depth 0.074 --depth-sigma 0.005 \\\n"
         "                  --solve-for friction-angle --bulk-density 1400\n\n";
}

struct Settings {
  std::string method = "grid";
  inversion::SiteGridOptions grid;
};

// One site's posterior by the chosen method. Throws InputError for a problem no parameter value
// explains (message from the method).
inversion::SitePosterior solve(const inversion::SiteProblem& site, const Settings& s) {
  try {
    if (s.method == "grid") {
      if (is_single_impact_problem(site)) {
        const inversion::Problem p = single_impact_problem(site);
        inversion::GridOptions opt = s.grid.grid;
        opt.nuisance_points = s.grid.nuisance_points;
        return from_single_impact(p, inversion::grid_posterior(p, opt));
      }
      return inversion::site_grid_posterior(inversion::JointModel(site), s.grid);
    }
  } catch (const inversion::NoPosterior& e) {
    throw InputError(e.what());
  } catch (const inversion::GridTooLarge& e) {
    throw InputError(std::string("--method grid: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  throw InputError("--method = " + s.method + " is not accepted: use grid");
}

std::string underscored(std::string s) {
  std::replace(s.begin(), s.end(), '-', '_');
  return s;
}

int run_batch(const std::string& path, const po::variables_map& vm, const Settings& settings,
              bool keep_going, Format fmt, std::ostream& out) {
  const CsvTable t = read_csv_file(path);
  std::map<std::string, int> col;
  for (std::size_t c = 0; c < t.header.size(); ++c) {
    const std::string& h = t.header[c];
    bool known = h == "site" || h == "id" || h == "label" || h == "name" || h == "note";
    for (const auto& k : invert_input_keys()) known = known || h == underscored(k.key);
    if (!known)
      throw InputError(path + ": column '" + h + "' is not an input of regolith invert (see "
                       "regolith invert --help)");
    col[h] = static_cast<int>(c);
  }
  const int site_col = col.count("site") ? col["site"] : -1;
  std::vector<std::string_view> cells;
  std::vector<std::string> scratch;
  // The sources of one row: its cell when present and non-empty, else the flag.
  auto row_source = [&](std::size_t r, std::vector<std::string>& values) {
    t.cells(r, cells, scratch);
    values.assign(cells.begin(), cells.end());
    const int line = t.lines[r].number;
    FieldSource src;
    src.get = [&, line](const std::string& key) -> std::optional<std::string> {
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

  std::string csv;
  Json arr = Json::array();
  std::optional<inversion::FreeSet> free_set;
  for (const auto& key : order) {
    const auto& rows = groups[key];
    std::vector<std::string> first_values;
    std::string lines;
    for (std::size_t r : rows) lines += (lines.empty() ? "" : ";") + std::to_string(t.lines[r].number);
    try {
      inversion::SiteProblem site;
      std::vector<std::string> values;
      for (std::size_t n = 0; n < rows.size(); ++n) {
        const FieldSource src = row_source(rows[n], values);
        if (n == 0) {
          site = read_site(src);
          first_values = values;
        } else {
          // Site-level fields must agree with the site's first row.
          for (const auto& k : invert_input_keys()) {
            if (!k.site_level) continue;
            const auto it = col.find(underscored(k.key));
            if (it == col.end() || values[it->second] == first_values[it->second]) continue;
            throw InputError(src.name(k.key) + " = '" + values[it->second] + "' differs from '" +
                             first_values[it->second] + "' on line " +
                             std::to_string(t.lines[rows[0]].number) + " of site " + key +
                             " (a site shares gravity, known property, priors and constants)");
          }
        }
        site.impacts.push_back(read_impact(src, "line " + std::to_string(t.lines[rows[n]].number),
                                           site.gravity_mps2.value));
      }
      if (free_set && *free_set != site.solve_for)
        throw InputError(path + " line " + std::to_string(t.lines[rows[0]].number) +
                         ": solve_for differs from earlier rows (one batch solves for one set)");
      free_set = site.solve_for;
      const inversion::SitePosterior post = solve(site, settings);
      if (fmt == Format::json) {
        Json j;
        if (site_col >= 0) j["site"] = key;
        j["lines"] = lines;
        std::ostringstream os;
        print_posterior(post, Format::json, os);
        for (auto& [k, v] : Json::parse(os.str()).items()) j[k] = v;
        arr.push_back(j);
      } else {
        std::string row;
        if (site_col >= 0) {
          append_csv_field(row, key);
          row += "," + std::to_string(rows.size()) + ",";
          append_csv_field(row, lines);
        } else {
          const auto& line = t.lines[rows[0]];
          row.append(t.text, line.begin, line.end - line.begin);
        }
        append_batch_result(row, post);
        if (keep_going) row += ",";
        csv += row + '\n';
      }
    } catch (const InputError& e) {
      if (!keep_going) throw;
      if (fmt == Format::json) {
        arr.push_back(Json{{"site", key}, {"lines", lines}, {"error", e.what()}});
      } else {
        std::string row;
        if (site_col >= 0) {
          append_csv_field(row, key);
          row += "," + std::to_string(rows.size()) + ",";
          append_csv_field(row, lines);
        } else {
          const auto& line = t.lines[rows[0]];
          row.append(t.text, line.begin, line.end - line.begin);
        }
        for (std::size_t k = 0; k < batch_result_columns(free_set.value_or(
                                        inversion::FreeSet::friction_angle)).size(); ++k)
          row += ',';
        csv += row + "," + csv_field(e.what()) + '\n';
      }
    }
  }
  if (fmt == Format::json) {
    out << arr.dump(2) << '\n';
    return kExitOk;
  }
  std::string header;
  if (site_col >= 0) {
    header = "site,impacts,lines";
  } else {
    for (std::size_t c = 0; c < t.header.size(); ++c) header += (c ? "," : "") + csv_field(t.header[c]);
  }
  for (const auto& c : batch_result_columns(free_set.value_or(inversion::FreeSet::friction_angle)))
    header += "," + c;
  if (keep_going) header += ",error";
  out << header << '\n' << csv;
  return kExitOk;
}

}  // namespace

int invert_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  po::options_description desc("Options (SI units; angles in degrees)");
  desc.add_options()("help", "show this help");
  for (const auto& k : invert_input_keys())
    desc.add_options()(k.key, po::value<std::string>(), k.help);
  desc.add_options()
      ("method", po::value<std::string>()->default_value("grid"), "grid")
      ("nuisance-points", po::value<std::string>(),
       "Gauss-Hermite points per nuisance (default: chosen from the data)")
      ("posterior", po::value<std::string>(), "write the posterior density to FILE.csv")
      ("plot", po::value<std::string>(), "draw the posterior with its bands to FILE.png")
      ("batch", po::value<std::string>(), "invert every row (or site) of OBS.csv")
      ("keep-going", "with --batch: report a bad row in an error column and go on")
      ("format", po::value<std::string>()->default_value("table"), "table, markdown, json or csv");

  po::variables_map vm;
  if (!parse_command_line("invert", args, desc, vm, err)) return kExitBadInput;
  if (vm.count("help")) {
    out << usage() << desc << "\n";
    return kExitOk;
  }

  try {
    const Format fmt = parse_format(vm["format"].as<std::string>());
    Settings settings;
    settings.method = vm["method"].as<std::string>();
    if (settings.method != "grid")
      throw InputError("--method = " + settings.method + " is not accepted: use grid");
    if (vm.count("nuisance-points")) {
      const double n = parse_flag_number("nuisance-points", vm["nuisance-points"].as<std::string>());
      if (!(n >= 1 && n <= 64 && n == std::floor(n)))
        throw InputError("--nuisance-points = " + vm["nuisance-points"].as<std::string>() +
                         " is out of range: must be an integer in [1, 64]");
      settings.grid.nuisance_points = static_cast<int>(n);
    }

    if (vm.count("batch")) {
      for (const char* f : {"posterior", "plot"})
        if (vm.count(f))
          throw InputError(std::string("--") + f + " applies to one inversion, not to --batch");
      std::ostringstream os;
      run_batch(vm["batch"].as<std::string>(), vm, settings, vm.count("keep-going") > 0, fmt, os);
      out << os.str();
      return kExitOk;
    }
    if (vm.count("keep-going")) throw InputError("--keep-going applies only with --batch");

    FieldSource flags;
    flags.get = [&](const std::string& key) -> std::optional<std::string> {
      if (!vm.count(key)) return std::nullopt;
      return vm[key].as<std::string>();
    };
    flags.name = [](const std::string& key) { return "--" + key; };
    inversion::SiteProblem site = read_site(flags);
    site.impacts.push_back(read_impact(flags, "the impact", site.gravity_mps2.value));
    const inversion::SitePosterior post = solve(site, settings);

    std::ostringstream os;
    print_posterior(post, fmt, os);
    // The figure first: if the posterior file then cannot be written, the figure goes too, so
    // that a failed command leaves no output behind.
    if (vm.count("plot")) plot_posterior(post, vm["plot"].as<std::string>(), "--plot");
    if (vm.count("posterior")) {
      try {
        write_file_atomically(vm["posterior"].as<std::string>(), posterior_csv(post),
                              "--posterior");
      } catch (const InputError&) {
        if (vm.count("plot")) std::remove(vm["plot"].as<std::string>().c_str());
        throw;
      }
    }
    out << os.str();
    return kExitOk;
  } catch (const InputError& e) {
    err << "regolith invert: " << e.what() << '\n';
    return kExitBadInput;
  }
}

}  // namespace regolith::cli
