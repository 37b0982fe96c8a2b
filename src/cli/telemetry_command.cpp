#include "regolith/cli/telemetry_command.h"

#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <ostream>
#include <sstream>

#include "regolith/cli/caveats_output.h"
#include "regolith/cli/errors.h"
#include "regolith/cli/gnuplot.h"
#include "regolith/cli/output.h"
#include "regolith/cli/invert_report.h"
#include "regolith/compose/telemetry_inversion.h"
#include "regolith/model/prediction.h"
#include "regolith/telemetry/measure.h"
#include "regolith/telemetry/trace.h"
#include "regolith/util/output_transaction.h"

namespace regolith::cli {

namespace po = boost::program_options;
using Json = nlohmann::ordered_json;

namespace {

std::string usage() {
  return "Usage: regolith telemetry TRACE.csv [--gravity M/S2 --diameter M]\n"
         "         [--columns TIME,ACCEL | --columns TIME,AX,AY,AZ --axis x|y|z|norm]\n"
         "         [--time-unit s|ms --accel-unit m/s2|g --signal kinematic|specific-force\n"
         "          --positive down|up]                  (required for a foreign CSV)\n"
         "         [--impact-time S] [--velocity M/S [--velocity-sigma M/S] | --released-at-start]\n"
         "         [--cutoff-tstar F | --no-filter] [--vstar-threshold V]\n"
         "         [--output FILE.csv] [--plot FILE.png] [--format table|markdown|json|csv]\n"
         "         [--invert --solve-for friction-angle|bulk-density --mass KG\n"
         "          (--bulk-density KG/M3 [--bulk-density-sigma KG/M3] |\n"
         "           --friction-angle DEG [--friction-angle-sigma DEG]) [--no-duration]\n"
         "          [--model-sigma REL]]\n\n"
         "Reads an accelerometer trace and measures the impact (Sunday et al. 2022, Appendix B):\n"
         "onset, impact speed v_c, peak deceleration a_peak (filtered: second-order Butterworth,\n"
         "zero phase, cut-off fixed in normalized time t* = t sqrt(g/D); default 50.49/t*, the\n"
         "paper's 500 Hz at 1 g for a 10 cm sphere), depth z_stop at the arrest and duration t_stop\n"
         "to the first v/sqrt(gD) < 1e-2 after the speed peak, each with a 1-sigma uncertainty\n"
         "(docs/telemetry.md). A regolith trace v1 file (predict --trajectory, dem impact --trace)\n"
         "is read with no flags; any other CSV needs its columns, units, signal and sign.\n"
         "Flags in the result: truncated, clipped, rebound, oblique, speed_inconsistent,\n"
         "beyond_10_diameters, shallow_for_diameter. A time column in ms read as s, or an\n"
         "acceleration in g read as m/s2, is refused naming the likely unit. With --invert the\n"
         "measured depth, duration and speed, with the covariance of their errors, go into the\n"
         "joint inversion (the speed's error counted once; --model-sigma adds the model's own;\n"
         "beyond the tested Fr <= 10 the flag beyond_tested_froude).\n\n"
         "Example (a 10 kHz accelerometer on an up-pointing axis, in g, of the paper's sphere at\n"
         "1 g, then the friction angle with Ryugu's bulk density):\n"
         "  regolith telemetry drop.csv --columns time,acc --time-unit s --accel-unit g \\\n"
         "      --signal specific-force --positive up --gravity 9.81 --diameter 0.1 \\\n"
         "      --plot drop.png --invert --solve-for friction-angle --mass 1 \\\n"
         "      --bulk-density 1190 --bulk-density-sigma 100\n\n";
}

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::size_t b = 0;
  while (true) {
    const auto c = s.find(',', b);
    out.push_back(s.substr(b, c == std::string::npos ? std::string::npos : c - b));
    if (c == std::string::npos) return out;
    b = c + 1;
  }
}

Json number_or_null(const std::optional<double>& x) { return x ? Json(*x) : Json(nullptr); }

// A number, or null where it is not finite (no NaN in any output).
Json finite_or_null(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

// The errors' covariance, rows and columns z_stop, t_stop, v_c (SI units: m^2, m s, m^2/s, ...).
Json covariance_json(const telemetry::Measurement& m) {
  Json rows = Json::array();
  for (const auto& r : m.covariance) {
    Json row = Json::array();
    for (double c : r) row.push_back(finite_or_null(c));
    rows.push_back(row);
  }
  return rows;
}

// The uniform part of the timing errors: each timing's half-width [s] and its coefficients in
// z_stop [m/s], t_stop [s/s] and v_c [m/s^2].
Json uniform_timing_json(const telemetry::Measurement& m) {
  Json list = Json::array();
  for (const auto& u : m.uniform_timing) {
    Json o;
    o["what"] = u.what;
    o["half_width_s"] = finite_or_null(u.half_width_s);
    for (int k = 0; k < 3; ++k) o[telemetry::kErrorKeys[k]] = finite_or_null(u.coefficients[k]);
    list.push_back(o);
  }
  return list;
}

// The same as CSV cells: the covariance's rows "; "-joined, entries space-separated; each uniform
// timing as "onset half_width_s=H z_stop=A t_stop=B v_c=C", "; "-joined.
std::string covariance_cell(const telemetry::Measurement& m) {
  std::string s;
  for (const auto& r : m.covariance) {
    if (!s.empty()) s += "; ";
    for (std::size_t c = 0; c < r.size(); ++c)
      s += (c ? " " : "") + (std::isfinite(r[c]) ? exact_number(r[c]) : std::string("null"));
  }
  return s;
}
std::string uniform_timing_cell(const telemetry::Measurement& m) {
  std::string s;
  for (const auto& u : m.uniform_timing) {
    s += (s.empty() ? "" : "; ") + u.what + " half_width_s=" + exact_number(u.half_width_s);
    for (int k = 0; k < 3; ++k) s += std::string(" ") + telemetry::kErrorKeys[k] + "=" + exact_number(u.coefficients[k]);
  }
  return s;
}

// Table and markdown: the correlations the covariance implies, and the uniform part, in words.
std::string error_shape_notes(const telemetry::Measurement& m) {
  const auto& c = m.covariance;
  std::string s;
  const int pairs[3][2] = {{telemetry::kDepth, telemetry::kDuration}, {telemetry::kDepth, telemetry::kSpeed},
                           {telemetry::kDuration, telemetry::kSpeed}};
  std::string corr;
  for (const auto& [a, b] : pairs) {
    if (c[a][b] == 0.0 || !(c[a][a] > 0.0) || !(c[b][b] > 0.0)) continue;
    corr += std::string(corr.empty() ? "" : ", ") + telemetry::kErrorKeys[a] + "-" + telemetry::kErrorKeys[b] +
            " " + rounded_number(c[a][b] / std::sqrt(c[a][a] * c[b][b]), 2);
  }
  if (!corr.empty()) s += "error correlations: " + corr + " (the covariance: --format json)\n";
  std::string uni;
  for (const auto& u : m.uniform_timing)
    uni += (uni.empty() ? "" : ", ") + u.what + " within +-" + rounded_number(u.half_width_s * 1e3, 3) + " ms";
  if (!uni.empty()) s += "uniform timing errors: " + uni + " (a step inside its sample interval)\n";
  return s;
}

Json method_json(const telemetry::Measurement& m) {
  Json j;
  for (const auto& [key, sentence] : telemetry::method_sentences(m)) j[key] = sentence;
  return j;
}

std::string trace_output(const telemetry::Measurement& m, double g, double D, const std::string& source) {
  std::string s = "# regolith trace v1\n# source = regolith telemetry " + source +
                  " (filtered acceleration; v and z integrated from the raw samples)\n";
  s += "# gravity_mps2 = " + exact_number(g) + "\n# diameter_m = " + exact_number(D) + "\n";
  s += "# froude = " + exact_number(m.v_c_mps / std::sqrt(g * D)) + "\n";
  s += "# signal = kinematic; z, v, a positive downward; z from first contact\n";
  s += "t,z,v,a,t_star\n";
  const double inv_tau = std::sqrt(g / D);
  for (std::size_t i = 0; i < m.t_s.size(); ++i)
    append_csv_row(s, {m.t_s[i], m.z_m[i], m.v_mps[i], m.a_mps2[i], (m.t_s[i] - m.t_impact_s) * inv_tau});
  return s;
}

// Paper Fig. 9 style: a/g, v/sqrt(gD) and z/D against t*, one panel each, from first contact.
void write_plot(util::OutputTransaction& files, const telemetry::Measurement& m, double g, double D,
                const std::string& path) {
  std::string d;
  const double inv_tau = std::sqrt(g / D), U = std::sqrt(g * D);
  const double t_end = m.t_arrest_s ? *m.t_arrest_s : m.t_s.back();
  const double span = t_end - m.t_impact_s;
  const std::size_t step = std::max<std::size_t>(1, m.t_s.size() / 20000);   // at most ~20k points
  for (std::size_t i = 0; i < m.t_s.size(); i += step) {
    if (m.t_s[i] < m.t_impact_s - 0.1 * span || m.t_s[i] > t_end + 0.2 * span) continue;
    const double t_star = (m.t_s[i] - m.t_impact_s) * inv_tau;
    d += exact_number(t_star) + " " + exact_number(m.a_mps2[i] / g) + " " + exact_number(m.v_mps[i] / U) +
         " " + exact_number(m.z_m[i] / D) + "\n";
  }
  std::ostringstream s;
  s << "set multiplot layout 3,1 title 'Fr = " << rounded_number(m.v_c_mps / U, 3) << ", g = "
    << rounded_number(g, 4) << " m/s^2, D = " << rounded_number(D, 4)
    << " m'\nset grid\nunset key\nset xlabel 't* = (t - t_{impact}) (g/D)^{1/2}'\n";
  if (m.t_stop_s)
    s << "set arrow from " << *m.t_stop_s * inv_tau << ", graph 0 to " << *m.t_stop_s * inv_tau
      << ", graph 1 nohead dt 2 lc rgb 'gray40'\n";
  s << "set ylabel 'a / g'\nplot $trace using 1:2 with lines lw 1.5 lc rgb '#1f77b4'\n"
    << "set ylabel 'v / (gD)^{1/2}'\nplot $trace using 1:3 with lines lw 1.5 lc rgb '#d62728'\n"
    << "set ylabel 'z / D'\nplot $trace using 1:4 with lines lw 1.5 lc rgb '#2ca02c'\n"
    << "unset multiplot";
  render_png(files, path, "--plot", 900, 1000, {{"trace", d}}, s.str());
}

}  // namespace

int telemetry_command(const std::vector<std::string>& args_in, std::ostream& out, std::ostream& err) {
  std::vector<std::string> args = args_in;
  std::optional<std::string> input;
  if (!args.empty() && !args[0].empty() && args[0][0] != '-') {
    input = args[0];
    args.erase(args.begin());
  }
  po::options_description desc("Options (SI units; angles in degrees)");
  const std::vector<std::pair<std::string, std::string>> numeric{
      {"gravity", "the body's gravity [m/s^2] (a trace v1 file gives it)"},
      {"diameter", "projectile diameter [m] (a trace v1 file gives it)"},
      {"mass", "projectile mass [kg] (for --invert; a trace v1 file gives it)"},
      {"impact-time", "time of first contact on the trace's clock [s] (default: detected)"},
      {"velocity", "impact speed [m/s] (default: from the trace)"},
      {"velocity-sigma", "1-sigma uncertainty of --velocity [m/s] (default 0: exact)"},
      {"cutoff-tstar", "filter cut-off in cycles per unit t* (default 50.49: 500 Hz at 1 g, D = 0.1 m)"},
      {"vstar-threshold", "end of collision: v / sqrt(g D) below this (default 0.01)"},
      {"bulk-density", "known bulk density [kg/m^3] (--invert --solve-for friction-angle)"},
      {"bulk-density-sigma", "1-sigma uncertainty of --bulk-density [kg/m^3]"},
      {"friction-angle", "known friction angle [deg] (--invert --solve-for bulk-density)"},
      {"friction-angle-sigma", "1-sigma uncertainty of --friction-angle [deg]"},
      {"model-sigma", "with --invert: the model's own relative 1-sigma error on depth and duration "
                      "(default 0; on a grainy bed 0.06 with --no-duration, 0.085 with the "
                      "duration: docs/telemetry.md)"}};
  desc.add_options()("help", "show this help")("input", po::value<std::string>(), "the trace file (or as the first argument)");
  for (const auto& [flag, text] : numeric) desc.add_options()(flag.c_str(), po::value<std::string>(), text.c_str());
  desc.add_options()
      ("columns", po::value<std::string>(), "TIME,ACCEL or TIME,AX,AY,AZ: header names (foreign CSV)")
      ("axis", po::value<std::string>(), "with four columns: the vertical axis x, y, z, or norm (loses the sign)")
      ("time-unit", po::value<std::string>(), "s or ms (foreign CSV)")
      ("accel-unit", po::value<std::string>(), "m/s2 or g (g = 9.80665 m/s^2, not the body's) (foreign CSV)")
      ("signal", po::value<std::string>(), "kinematic (d2z/dt2) or specific-force (an accelerometer's reading)")
      ("positive", po::value<std::string>(), "down or up: where the column's positive sign points")
      ("no-filter", "integrate and measure the raw samples (a_peak unfiltered)")
      ("released-at-start", "the trace begins at release from rest: v_c from the free fall before the impact")
      ("output", po::value<std::string>(), "write the filtered and integrated trace to FILE.csv (trace v1 + t_star)")
      ("plot", po::value<std::string>(), "draw a, v, z against t* to FILE.png (gnuplot)")
      ("format", po::value<std::string>()->default_value("table"), "table, markdown, json or csv")
      ("invert", "invert the measured depth, duration and speed (grid posterior)")
      ("solve-for", po::value<std::string>(), "friction-angle or bulk-density (with --invert)")
      ("no-duration", "with --invert: use the depth only, not the duration");

  po::variables_map vm;
  if (!parse_command_line("telemetry", args, desc, vm, err)) return kExitBadInput;
  if (vm.count("help")) {
    out << usage() << desc << "\n";
    return kExitOk;
  }
  try {
    const Format fmt = parse_format(vm["format"].as<std::string>());
    if (vm.count("input")) {
      if (input) throw InputError("give the trace once: as the first argument or with --input");
      input = vm["input"].as<std::string>();
    }
    if (!input) throw InputError("a trace file is required: regolith telemetry TRACE.csv (see --help)");
    // --output and --plot checked before any work: never over the trace, never one file twice.
    util::OutputTransaction files;
    files.add_input("TRACE", *input);
    for (const char* f : {"output", "plot"})
      if (vm.count(f)) files.declare(std::string("--") + f, vm[f].as<std::string>());
    std::map<std::string, double> v;
    for (const auto& [flag, text] : numeric)
      if (vm.count(flag)) v[flag] = parse_flag_number(flag, vm[flag].as<std::string>());
    auto has = [&](const std::string& f) { return v.count(f) > 0; };
    auto positive = [&](const std::string& f, const std::string& unit) {
      if (auto e = model::check_positive_finite("--" + f, v[f], unit)) throw InputError(*e);
      return v[f];
    };

    telemetry::ReadOptions ro;
    if (vm.count("columns")) ro.columns = split_commas(vm["columns"].as<std::string>());
    if (vm.count("columns") && ro.columns.size() != 2 && ro.columns.size() != 4)
      throw InputError("--columns = " + vm["columns"].as<std::string>() + " is not accepted: give TIME,ACCEL or TIME,AX,AY,AZ");
    try {
      for (const char* f : {"axis", "time-unit", "accel-unit", "signal", "positive"})
        if (vm.count(f)) telemetry::set_reading_choice(ro, f, vm[f].as<std::string>());
    } catch (const telemetry::TraceError& e) {
      throw InputError(e.what());
    }
    if (has("gravity")) ro.gravity_mps2 = positive("gravity", "m/s^2");

    telemetry::Trace tr;
    try {
      tr = telemetry::read_trace_file(*input, ro);
    } catch (const telemetry::TraceError& e) {
      throw InputError(e.what());
    }

    // Gravity, diameter and mass: from the trace v1 metadata or the flags, never both disagreeing.
    auto pick = [&](const std::string& flag, const std::optional<double>& meta, const std::string& unit,
                    bool required) -> std::optional<double> {
      try {
        return telemetry::given_or_stated("--" + flag, has(flag) ? std::optional<double>(v[flag]) : std::nullopt,
                                          meta, unit, required);
      } catch (const telemetry::TraceError& e) {
        throw InputError(e.what());
      }
    };
    const double g = *pick("gravity", tr.gravity_mps2, "m/s^2", true);
    const double D = *pick("diameter", tr.diameter_m, "m", true);
    try {
      telemetry::check_unit_slips(tr, ro, g, D);
    } catch (const telemetry::TraceError& e) {
      throw InputError(e.what());
    }
    const bool invert = vm.count("invert") > 0;
    const std::optional<double> mass = pick("mass", tr.mass_kg, "kg", invert);

    telemetry::MeasureOptions mo;
    mo.gravity_mps2 = g;
    mo.diameter_m = D;
    mo.filter = vm.count("no-filter") == 0;
    if (has("cutoff-tstar")) {
      if (!mo.filter) throw InputError("--cutoff-tstar cannot be given with --no-filter");
      mo.cutoff_tstar = positive("cutoff-tstar", "1/t*");
    }
    if (has("vstar-threshold")) mo.vstar_threshold = v["vstar-threshold"];
    if (has("impact-time")) mo.impact_time_s = v["impact-time"];
    if (has("velocity")) mo.velocity_mps = v["velocity"];
    mo.released_at_start = vm.count("released-at-start") > 0;   // with --velocity: mo.check()
    if (has("velocity-sigma")) {
      if (!has("velocity")) throw InputError("--velocity-sigma needs --velocity");
      mo.velocity_sigma_mps = v["velocity-sigma"];
    }
    if (const std::string e = mo.check(); !e.empty()) throw InputError(e);

    // Inversion inputs are checked before any work is done.
    compose::TelemetryInversionInput inv;
    if (invert) {
      if (!vm.count("solve-for")) throw InputError("--solve-for is required with --invert: friction-angle or bulk-density");
      const std::string sf = vm["solve-for"].as<std::string>();
      if (sf == "friction-angle") inv.target = inversion::Target::friction_angle;
      else if (sf == "bulk-density") inv.target = inversion::Target::bulk_density;
      else throw InputError("--solve-for = " + sf + " is not accepted: use friction-angle or bulk-density");
      const bool phi_free = inv.target == inversion::Target::friction_angle;
      const std::string fixed = phi_free ? "bulk-density" : "friction-angle";
      const std::string free = phi_free ? "friction-angle" : "bulk-density";
      if (has(free) || has(free + "-sigma"))
        throw InputError("--" + free + " cannot be given with --solve-for " + free + ": it is the unknown");
      if (!has(fixed)) throw InputError("--" + fixed + " is required with --solve-for " + free);
      if (phi_free) inv.property = positive("bulk-density", "kg/m^3");
      else {
        if (auto e = model::check_friction_angle_deg("--friction-angle", v["friction-angle"])) throw InputError(*e);
        inv.property = v["friction-angle"];
      }
      if (has(fixed + "-sigma")) inv.property_sigma = positive(fixed + "-sigma", phi_free ? "kg/m^3" : "deg");
      inv.projectile.mass_kg = *mass;
      inv.projectile.diameter_m = D;
      inv.gravity_mps2 = g;
      inv.use_duration = vm.count("no-duration") == 0;
      if (has("model-sigma")) inv.model_sigma_rel = v["model-sigma"];
      if (const std::string bad = inv.check(); !bad.empty()) throw InputError(bad);
    } else {
      for (const char* f : {"solve-for", "no-duration"})
        if (vm.count(f)) throw InputError(std::string("--") + f + " needs --invert");
      for (const char* f : {"bulk-density", "bulk-density-sigma", "friction-angle", "friction-angle-sigma",
                            "model-sigma"})
        if (has(f)) throw InputError(std::string("--") + f + " needs --invert");
    }

    telemetry::Measurement m;
    try {
      m = telemetry::measure(tr, mo);
    } catch (const telemetry::TraceError& e) {
      throw InputError(e.what());
    }

    inversion::SitePosterior post;
    if (invert) {
      post = compose::telemetry_posterior(m, inv);   // beyond_tested_froude included
    }

    // Files: everything computed first, then all put in place together, or none.
    if (vm.count("output")) files.stage(vm["output"].as<std::string>(), trace_output(m, g, D, *input));
    if (vm.count("plot")) write_plot(files, m, g, D, vm["plot"].as<std::string>());
    files.commit();

    const double froude = m.v_c_mps / std::sqrt(g * D);
    switch (fmt) {
      case Format::json: {
        Json j;
        for (const auto& r : telemetry::observables(m)) {
          j[r.key] = number_or_null(r.value);
          j[std::string(r.key) + "_sigma"] = number_or_null(r.sigma);
        }
        j["flags"] = m.caveats.flag_names();
        j["method"] = method_json(m);
        j["froude"] = froude;
        j["t_arrest"] = number_or_null(m.t_arrest_s);
        j["t_arrest_sigma"] = number_or_null(m.t_arrest_sigma_s);
        j["covariance"] = covariance_json(m);
        j["uniform_timing"] = uniform_timing_json(m);
        j["sample_rate_hz"] = m.sample_rate_hz;
        j["cutoff_hz"] = m.cutoff_hz;
        j["noise_mps2"] = m.noise_mps2;
        j["bias_mps2"] = m.bias_mps2;
        j["messages"] = m.caveats.messages();
        j["warnings"] = m.caveats.warnings;
        if (invert) {
          // The inversion's own JSON report (as regolith invert prints it), as one object.
          std::ostringstream inv_out;
          print_posterior(post, Format::json, inv_out);
          j["inversion"] = Json::parse(inv_out.str());
        }
        out << j.dump(2) << '\n';
        break;
      }
      case Format::csv: {
        std::string head, row;
        auto cell = [&](const std::string& k, const std::string& x) {
          head += (head.empty() ? "" : ",") + k;
          row += (row.empty() ? "" : ",") + x;
        };
        for (const auto& r : telemetry::observables(m)) {
          cell(r.key, r.value ? exact_number(*r.value) : "");
          cell(std::string(r.key) + "_sigma", r.sigma ? exact_number(*r.sigma) : "");
        }
        // The JSON keys in the JSON order, one column each (the method object as one sentence,
        // the messages and warnings "; "-joined).
        cell("flags", csv_field(m.caveats.joined_flags(";")));
        cell("method", csv_field("filter: " + m.filter_method + "; onset: " + m.onset_method + "; v_c: " +
                                 m.v_c_method + "; end: " + m.end_method));
        cell("froude", exact_number(froude));
        cell("t_arrest", m.t_arrest_s ? exact_number(*m.t_arrest_s) : "");
        cell("t_arrest_sigma", m.t_arrest_sigma_s ? exact_number(*m.t_arrest_sigma_s) : "");
        cell("covariance", csv_field(covariance_cell(m)));
        cell("uniform_timing", csv_field(uniform_timing_cell(m)));
        cell("sample_rate_hz", exact_number(m.sample_rate_hz));
        cell("cutoff_hz", exact_number(m.cutoff_hz));
        cell("noise_mps2", exact_number(m.noise_mps2));
        cell("bias_mps2", exact_number(m.bias_mps2));
        cell("messages", csv_field(messages_cell(m.caveats)));
        cell("warnings", csv_field(warnings_cell(m.caveats)));
        out << head;
        if (invert) {
          // The inversion's CSV columns (as regolith invert prints them), prefixed.
          std::ostringstream inv_out;
          print_posterior(post, Format::csv, inv_out);
          const std::string text = inv_out.str();
          const std::string inv_head = text.substr(0, text.find('\n'));
          std::string inv_row = text.substr(text.find('\n') + 1);
          while (!inv_row.empty() && inv_row.back() == '\n') inv_row.pop_back();
          std::string prefixed;
          for (const auto& k : split_commas(inv_head)) prefixed += ",inversion_" + k;
          out << prefixed;
          row += "," + inv_row;
        }
        out << '\n' << row << '\n';
        break;
      }
      case Format::table:
      case Format::markdown: {
        const bool md = fmt == Format::markdown;
        std::ostringstream os;
        os << "Telemetry of " << *input << ": " << tr.signal_text << ", " << m.t_s.size() << " samples at "
           << rounded_number(m.sample_rate_hz, 4) << " Hz; Fr = " << rounded_number(froude, 4) << "\n";
        std::vector<std::vector<std::string>> rows;
        for (const auto& r : telemetry::observables(m))
          rows.push_back({r.key, r.value ? rounded_number(*r.value, 5) : "not reached",
                          r.sigma ? rounded_number(*r.sigma, 2) : "-", r.unit});
        rows.push_back({"flags", flags_cell(m.caveats), "", ""});
        os << render_table({"quantity", "value", "sigma", "unit"}, rows, md);
        os << "method: filter " << m.filter_method << "; onset " << m.onset_method << "; v_c "
           << m.v_c_method << "; end " << m.end_method << "; bias " << m.bias_method << "\n";
        os << "sigma: " << m.sigma_method << "\n";
        os << error_shape_notes(m);
        os << caveat_notes(m.caveats);
        out << os.str();
        if (invert) {
          out << "\n";
          print_posterior(post, fmt, out);
        }
        break;
      }
    }
    return kExitOk;
  } catch (const InputError& e) {
    err << "regolith telemetry: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const ToolError& e) {
    err << "regolith telemetry: " << e.what() << '\n';
    return kExitInternal;
  }
}

}  // namespace regolith::cli
