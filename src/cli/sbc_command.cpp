#include "regolith/cli/sbc_command.h"

#include <boost/math/distributions/binomial.hpp>
#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <ostream>
#include <sstream>

#include "regolith/cli/errors.h"
#include "regolith/cli/output.h"
#include "regolith/cli/progress.h"
#include "regolith/cli/sbc_trace.h"
#include "regolith/inversion/coverage.h"

namespace regolith::cli {

namespace po = boost::program_options;

namespace {

const char* kUsage =
    "Usage: regolith sbc [--draws N] [--seed S] [--threads T] [--format table|markdown|json|csv]\n"
    "                    [--quiet]\n\n"
    "Simulation-based calibration of `regolith invert --method grid`: for each standard setting\n"
    "(the paper's 1 kg, 10 cm sphere; friction angle at Fr 0.5, 3, 10 and g 9.81, 0.006 m/s^2,\n"
    "depth alone and with duration; bulk density from depth; a 5 % speed nuisance) draws the\n"
    "truth from the prior, simulates an observation with 5 % Gaussian noise, inverts it and counts\n"
    "how often the 68 % and 95 % intervals hold the truth. `pass` compares the coverage with\n"
    "68 +/- 3 % and 95 +/- 2 % at 2,000 draws or more, else with 3.5 binomial standard errors.\n"
    "Deterministic for a seed, whatever the thread count. On a terminal, stderr shows the draws\n"
    "done so far (--quiet: not).\n\n"
    "Example (the table in docs/inversion.md, about 20 s on two cores):\n"
    "  regolith sbc --draws 2000 --seed 100 --format markdown\n\n";

}  // namespace

int sbc_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  // End to end from synthesized traces: its own command (src/cli/sbc_trace.cpp).
  if (std::find(args.begin(), args.end(), "--from-trace") != args.end()) {
    std::vector<std::string> rest;
    for (const auto& a : args)
      if (a != "--from-trace") rest.push_back(a);
    return sbc_trace_command(rest, out, err);
  }
  po::options_description desc("Options");
  desc.add_options()("help", "show this help")
      ("draws", po::value<std::string>()->default_value("2000"), "draws per setting (>= 10)")
      ("seed", po::value<std::string>()->default_value("100"), "seed of the first setting")
      ("threads", po::value<std::string>()->default_value("2"), "worker threads (1-64)")
      ("format", po::value<std::string>()->default_value("table"), "table, markdown, json or csv")
      ("quiet", "no progress counter on the terminal (nothing else changes)");
  po::variables_map vm;
  if (!parse_command_line("sbc", args, desc, vm, err)) return kExitBadInput;
  if (vm.count("help")) {
    out << kUsage << desc << "\n";
    return kExitOk;
  }
  try {
    const Format fmt = parse_format(vm["format"].as<std::string>());
    auto integer = [&](const char* flag, double lo, double hi) {
      return parse_flag_integer(flag, vm[flag].as<std::string>(), lo, hi);
    };
    const int draws = static_cast<int>(integer("draws", 10, 1e6));
    const auto seed = static_cast<std::uint64_t>(integer("seed", 0, 9e15));
    const int threads = static_cast<int>(integer("threads", 1, 64));

    nlohmann::ordered_json arr = nlohmann::ordered_json::array();
    std::vector<std::vector<std::string>> rows;
    std::string csv = "setting,draws,coverage68,coverage95,band68,band95,inconsistent,pass,wall_s\n";
    std::uint64_t s = seed;
    bool all = true;
    const auto settings = inversion::standard_coverage_settings();
    Progress progress(err, "regolith sbc: draws", static_cast<long>(settings.size()) * draws,
                      progress_wanted(err, vm.count("quiet") > 0));
    const std::function<void()> on_draw = [&progress] { progress.step(); };
    for (const auto& setting : settings) {
      const auto t0 = std::chrono::steady_clock::now();
      const inversion::CoverageResult r =
          inversion::coverage_check(setting, draws, ++s, threads, on_draw);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      // Project bounds at full count; below it 3.5 binomial standard errors.
      const bool full = draws >= 2000;
      const double b68 = full ? 0.03 : 3.5 * std::sqrt(0.6827 * 0.3173 / draws);
      const double b95 = full ? 0.02 : 3.5 * std::sqrt(0.95 * 0.05 / draws);
      // False inconsistency flags of a p = 0.001 test: pass below the binomial 0.999 quantile.
      const double max_flags = boost::math::quantile(boost::math::binomial(draws, 0.001), 0.999);
      const bool pass = std::abs(r.coverage68() - 0.6827) <= b68 &&
                        std::abs(r.coverage95() - 0.95) <= b95 && r.inconsistent <= max_flags;
      all = all && pass;
      const std::string name = inversion::describe(setting);
      rows.push_back({name, std::to_string(draws), rounded_number(100 * r.coverage68(), 3) + " %",
                      rounded_number(100 * r.coverage95(), 3) + " %",
                      std::to_string(r.inconsistent), pass ? "pass" : "FAIL",
                      rounded_number(wall, 3)});
      arr.push_back({{"setting", name}, {"draws", draws}, {"coverage68", r.coverage68()},
                     {"coverage95", r.coverage95()}, {"band68", b68}, {"band95", b95},
                     {"inconsistent", r.inconsistent}, {"pass", pass}, {"wall_s", wall}});
      csv += csv_field(name) + "," + std::to_string(draws) + "," + exact_number(r.coverage68()) +
             "," + exact_number(r.coverage95()) + "," + exact_number(b68) + "," +
             exact_number(b95) + "," + std::to_string(r.inconsistent) + "," +
             (pass ? "pass" : "fail") + "," + exact_number(wall) + "\n";
    }
    progress.finish();
    switch (fmt) {
      case Format::json: out << arr.dump(2) << '\n'; break;
      case Format::csv: out << csv; break;
      default:
        out << "Simulation-based calibration of the grid posterior, seed " << seed << "\n"
            << render_table({"setting", "draws", "68 % covers", "95 % covers", "inconsistent",
                             "check", "wall [s]"},
                            rows, fmt == Format::markdown);
    }
    // A failed calibration is a result the table shows, not an input error: exit 0 either way.
    (void)all;
    return kExitOk;
  } catch (const InputError& e) {
    err << "regolith sbc: " << e.what() << '\n';
    return kExitBadInput;
  }
}

}  // namespace regolith::cli
