#include "regolith/cli/invert_command.h"

#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "regolith/cli/errors.h"
#include "regolith/cli/output.h"
#include "regolith/cli/posterior_output.h"
#include "regolith/inversion/grid_posterior.h"

namespace regolith::cli {

namespace po = boost::program_options;
using Json = nlohmann::ordered_json;

namespace {

void require(const std::optional<std::string>& problem) {
  if (problem) throw InputError(*problem);
}

// "LO:HI" inside (floor, ceiling), LO < HI.
inversion::Prior parse_range(const std::string& flag, const std::string& text, double floor,
                             double ceiling, const std::string& accepted) {
  const auto colon = text.find(':');
  if (colon == std::string::npos)
    throw InputError("--" + flag + " = '" + text + "' is not LO:HI (" + accepted + ")");
  double lo = 0.0, hi = 0.0;
  try {
    lo = parse_flag_number(flag, text.substr(0, colon));
    hi = parse_flag_number(flag, text.substr(colon + 1));
  } catch (const InputError&) {
    throw InputError("--" + flag + " = '" + text + "' is not LO:HI (" + accepted + ")");
  }
  if (!(std::isfinite(lo) && std::isfinite(hi) && lo < hi && lo > floor && hi < ceiling))
    throw InputError("--" + flag + " = " + text + " is out of range: must be LO:HI with " +
                     accepted);
  return {lo, hi};
}

std::string usage() {
  return "Usage: regolith invert --mass KG --diameter M --gravity M/S2\n"
         "         (--velocity M/S [--velocity-sigma M/S] | --froude FR)\n"
         "         --depth M --depth-sigma M [--duration S --duration-sigma S]\n"
         "         --solve-for friction-angle|bulk-density\n"
         "         [--friction-angle DEG [--friction-angle-sigma DEG] | --bulk-density KG/M3\n"
         "          [--bulk-density-sigma KG/M3]]   (the property that is known)\n"
         "         [--friction-angle-range LO:HI] [--bulk-density-range LO:HI]   (uniform prior)\n"
         "         [--alpha A --eta E --z1-ratio Z] [--projectile-density KG/M3] [--area M2]\n"
         "         [--method grid] [--nuisance-points N] [--posterior FILE.csv]\n"
         "         [--format table|markdown|json|csv]\n\n"
         "Inverts a measured penetration depth (from first contact) and optionally a collision\n"
         "duration (compared with the model's t_stop_vstar) for the regolith's friction angle or\n"
         "bulk density: Sunday et al. 2022 Eq. 12, Gaussian likelihood, uniform prior, posterior\n"
         "by deterministic adaptive quadrature; uncertain speed and known property are marginalized\n"
         "by Gauss-Hermite quadrature (adaptive where one dominates). Reports median, MAP,\n"
         "equal-tailed 68 % and 95 % intervals and flags (docs/inversion.md). Not yet available:\n"
         "--solve-for both, --method mcmc|lsq, --batch.\n\n"
         "Example (the paper's 1 kg, 10 cm sphere at 0.1 +/- 0.005 m/s on Phobos, 7.4 +/- 0.5 cm\n"
         "deep, bulk density 1400 kg/m^3 known):\n"
         "  regolith invert --mass 1 --diameter 0.1 --gravity 0.006 --velocity 0.1 \\\n"
         "                  --velocity-sigma 0.005 --depth 0.074 --depth-sigma 0.005 \\\n"
         "                  --solve-for friction-angle --bulk-density 1400\n\n";
}

std::string unit_label(inversion::Target t) {
  return t == inversion::Target::friction_angle ? "deg" : "kg/m^3";
}

}  // namespace

int invert_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  po::options_description desc("Options (SI units; angles in degrees)");
  const std::vector<std::pair<std::string, std::string>> numeric{
      {"mass", "projectile mass [kg]"},
      {"diameter", "projectile diameter [m]"},
      {"gravity", "gravity [m/s^2]"},
      {"velocity", "impact speed at first contact [m/s]"},
      {"velocity-sigma", "1-sigma uncertainty of --velocity [m/s] (marginalized)"},
      {"froude", "Froude number v / sqrt(g D), instead of --velocity"},
      {"depth", "measured penetration depth from first contact [m]"},
      {"depth-sigma", "1-sigma uncertainty of --depth [m]"},
      {"duration", "measured collision duration [s] (v* < 1e-2 criterion, t_stop_vstar)"},
      {"duration-sigma", "1-sigma uncertainty of --duration [s]"},
      {"friction-angle", "known friction angle [deg] (when solving for bulk density)"},
      {"friction-angle-sigma", "1-sigma uncertainty of --friction-angle [deg] (marginalized)"},
      {"bulk-density", "known bulk density [kg/m^3] (when solving for the friction angle)"},
      {"bulk-density-sigma", "1-sigma uncertainty of --bulk-density [kg/m^3] (marginalized)"},
      {"alpha", "friction scaling constant of Eq. 10 (default 19.6)"},
      {"eta", "inertial drag scaling constant of Eq. 11 (default 3.7)"},
      {"z1-ratio", "z_1 / D (default 0.4)"},
      {"projectile-density", "projectile bulk density [kg/m^3] (default: m / sphere volume)"},
      {"area", "projectile cross-section [m^2] (default: pi D^2 / 4)"},
      {"nuisance-points", "Gauss-Hermite points per nuisance (default: chosen from the data)"}};
  desc.add_options()("help", "show this help");
  for (const auto& [flag, text] : numeric)
    desc.add_options()(flag.c_str(), po::value<std::string>(), text.c_str());
  desc.add_options()
      ("solve-for", po::value<std::string>(), "friction-angle or bulk-density")
      ("friction-angle-range", po::value<std::string>(), "prior LO:HI [deg] (default 10:60)")
      ("bulk-density-range", po::value<std::string>(), "prior LO:HI [kg/m^3] (default 300:3500)")
      ("method", po::value<std::string>()->default_value("grid"), "grid (mcmc, lsq: not yet)")
      ("posterior", po::value<std::string>(), "write the posterior density to FILE.csv")
      ("format", po::value<std::string>()->default_value("table"), "table, markdown, json or csv");

  po::variables_map vm;
  if (!parse_command_line("invert", args, desc, vm, err)) return kExitBadInput;
  if (vm.count("help")) {
    out << usage() << desc << "\n";
    return kExitOk;
  }

  try {
    const Format fmt = parse_format(vm["format"].as<std::string>());
    const std::string method = vm["method"].as<std::string>();
    if (method == "mcmc" || method == "lsq")
      throw InputError("--method = " + method + " is not available yet in this version: use grid");
    if (method != "grid") throw InputError("--method = " + method + " is not accepted: use grid");

    if (!vm.count("solve-for"))
      throw InputError("--solve-for is required: friction-angle or bulk-density");
    const std::string solve = vm["solve-for"].as<std::string>();
    inversion::Target target;
    if (solve == "friction-angle") target = inversion::Target::friction_angle;
    else if (solve == "bulk-density") target = inversion::Target::bulk_density;
    else if (solve == "both")
      throw InputError("--solve-for = both is not available yet in this version: use "
                       "friction-angle or bulk-density");
    else
      throw InputError("--solve-for = " + solve + " is not accepted: use friction-angle or "
                       "bulk-density");

    std::map<std::string, double> v;
    for (const auto& [flag, text] : numeric)
      if (vm.count(flag)) v[flag] = parse_flag_number(flag, vm[flag].as<std::string>());
    auto has = [&](const std::string& f) { return v.count(f) > 0; };
    auto positive = [&](const std::string& f, const std::string& unit) {
      if (!has(f)) throw InputError("--" + f + " is required (" + unit + ")");
      require(model::check_positive_finite("--" + f, v[f], unit));
      return v[f];
    };

    inversion::Problem p;
    p.target = target;
    p.known.projectile.mass_kg = positive("mass", "kg");
    p.known.projectile.diameter_m = positive("diameter", "m");
    if (has("area")) p.known.projectile.area_m2 = positive("area", "m^2");
    if (has("projectile-density"))
      p.known.projectile.density_kgpm3 = positive("projectile-density", "kg/m^3");
    p.known.gravity_mps2 = positive("gravity", "m/s^2");
    const double speed_scale = std::sqrt(p.known.gravity_mps2 * p.known.projectile.diameter_m);
    if (has("velocity") && has("froude")) throw InputError("give --velocity or --froude, not both");
    if (has("velocity")) {
      require(model::check_non_negative_finite("--velocity", v["velocity"], "m/s"));
      p.known.froude = v["velocity"] / speed_scale;
    } else if (has("froude")) {
      require(model::check_non_negative_finite("--froude", v["froude"], ""));
      p.known.froude = v["froude"];
    } else {
      throw InputError("--velocity (m/s) or --froude is required");
    }
    if (has("velocity-sigma")) {
      if (!has("velocity")) throw InputError("--velocity-sigma needs --velocity");
      p.known.froude_sigma = positive("velocity-sigma", "m/s") / speed_scale;
    }

    p.obs.depth_m = positive("depth", "m");
    p.obs.depth_sigma_m = positive("depth-sigma", "m");
    if (has("duration") != has("duration-sigma"))
      throw InputError(has("duration") ? "--duration-sigma is required with --duration (s)"
                                       : "--duration-sigma needs --duration");
    if (has("duration")) {
      p.obs.duration_s = positive("duration", "s");
      p.obs.duration_sigma_s = positive("duration-sigma", "s");
    }

    const bool phi_free = target == inversion::Target::friction_angle;
    const std::string free = phi_free ? "friction-angle" : "bulk-density";
    const std::string fixed = phi_free ? "bulk-density" : "friction-angle";
    if (has(free))
      throw InputError("--" + free + " cannot be given with --solve-for " + free +
                       ": it is the unknown (its prior is --" + free + "-range)");
    if (has(free + "-sigma"))
      throw InputError("--" + free + "-sigma cannot be given with --solve-for " + free);
    if (vm.count(fixed + "-range"))
      throw InputError("--" + fixed + "-range applies only with --solve-for " + fixed);
    if (!has(fixed))
      throw InputError("--" + fixed + " is required with --solve-for " + free + " (" +
                       (phi_free ? "kg/m^3" : "degrees") + ")");
    if (phi_free) {
      p.known.property = positive("bulk-density", "kg/m^3");
    } else {
      require(model::check_friction_angle_deg("--friction-angle", v["friction-angle"]));
      p.known.property = v["friction-angle"];
    }
    if (has(fixed + "-sigma"))
      p.known.property_sigma = positive(fixed + "-sigma", phi_free ? "kg/m^3" : "deg");

    p.prior = inversion::default_prior(target);
    if (phi_free && vm.count("friction-angle-range"))
      p.prior = parse_range("friction-angle-range", vm["friction-angle-range"].as<std::string>(),
                            0.0, 90.0, "0 < LO < HI < 90 (degrees)");
    if (!phi_free && vm.count("bulk-density-range"))
      p.prior = parse_range("bulk-density-range", vm["bulk-density-range"].as<std::string>(), 0.0,
                            std::numeric_limits<double>::infinity(),
                            "0 < LO < HI, finite (kg/m^3)");

    if (has("alpha")) p.known.constants.alpha = positive("alpha", "dimensionless");
    if (has("eta")) p.known.constants.eta = positive("eta", "dimensionless");
    if (has("z1-ratio")) p.known.constants.z1_ratio = positive("z1-ratio", "dimensionless");

    inversion::GridOptions opt;
    if (has("nuisance-points")) {
      const double n = v["nuisance-points"];
      if (!(n >= 1 && n <= 64 && n == std::floor(n)))
        throw InputError("--nuisance-points = " + vm["nuisance-points"].as<std::string>() +
                         " is out of range: must be an integer in [1, 64]");
      opt.nuisance_points = static_cast<int>(n);
    }

    inversion::Posterior post;
    try {
      post = inversion::grid_posterior(p, opt);
    } catch (const inversion::NoPosterior& e) {
      throw InputError(e.what());
    }

    const std::string unit = unit_label(target);
    if (vm.count("posterior")) {
      const auto curve = inversion::posterior_curve(p, post, 401, opt);
      std::string s = "# regolith posterior v1\n# solve_for = " + free + "\n# unit = " + unit +
                      "\n# method = grid; nuisance: " + post.nuisance +
                      "\n# density in 1/" + unit + " over the support of the posterior; zero outside\n";
      const std::string col = phi_free ? "friction_angle" : "bulk_density";
      s += col + ",density,cdf\n";
      for (const auto& x : curve) append_csv_row(s, {x.x, x.density, x.cdf});
      write_file_atomically(vm["posterior"].as<std::string>(), s, "--posterior");
    }

    write_posterior(p, post, fmt, out);
    return kExitOk;
  } catch (const InputError& e) {
    err << "regolith invert: " << e.what() << '\n';
    return kExitBadInput;
  }
}

}  // namespace regolith::cli
