// Validation of one predict case and the call into the model layer.
#include <cmath>
#include <stdexcept>

#include "regolith/cli/errors.h"
#include "regolith/cli/output.h"
#include "regolith/cli/predict_command.h"
#include "regolith/model/input_ranges.h"

namespace regolith::cli {

namespace {
constexpr double kPi = 3.14159265358979323846;

// The value of a field in its accepted range (model/input_ranges.h names the ranges like the
// flags), or an InputError naming field, value and range.
double in_range(double v, const std::string& dashed, const FieldNamer& name) {
  if (auto problem = model::range_problem(dashed, v, name(dashed)))
    throw InputError(name.prefix() + *problem);
  return v;
}

double required(const std::optional<double>& v, const std::string& dashed, const std::string& unit,
                const FieldNamer& name) {
  if (!v) throw InputError(name.prefix() + name(dashed) + " is required (" + unit + ")");
  return in_range(*v, dashed, name);
}

// "--friction-angle and --bulk-density": the given inputs among `dashed`, joined.
std::string given_names(const std::vector<std::pair<std::string, bool>>& dashed,
                        const FieldNamer& name) {
  std::vector<std::string> given;
  for (const auto& [d, present] : dashed)
    if (present) given.push_back(name(d));
  std::string s;
  for (std::size_t i = 0; i < given.size(); ++i)
    s += (i == 0 ? "" : i + 1 == given.size() ? " and " : ", ") + given[i];
  return s;
}

// Warnings for projectile and material inputs the chosen law (or path) does not use: never
// ignored silently.
void warn_unused(const PredictInput& in, const PredictSetup& setup, bool fit_path,
                 const FieldNamer& name, std::vector<std::string>& warnings) {
  const model::LawInfo* law = model::find_law(setup.law);
  const bool eq12 = setup.law == "sunday2022";
  const bool uses_material = eq12 ? !fit_path : law && law->needs_material;
  const bool uses_area = eq12 ? !fit_path : law && law->uses_area;
  const bool uses_density = eq12 ? !fit_path : law && law->uses_projectile_density;
  const std::string by = eq12 ? "the fit path of law sunday2022" : "law " + setup.law;
  auto warn = [&](const std::string& names, bool plural) {
    warnings.push_back(names + (plural ? " are" : " is") + " not used by " + by +
                       " and had no effect");
  };
  if (!uses_material && (in.friction_angle || in.bulk_density))
    warn(given_names({{"friction-angle", bool(in.friction_angle)},
                      {"bulk-density", bool(in.bulk_density)}}, name),
         in.friction_angle && in.bulk_density);
  // With --area alone the area gives the effective diameter, which every law uses.
  if (!uses_area && in.area && in.diameter) warn(name("area"), false);
  if (!uses_density && in.projectile_density) warn(name("projectile-density"), false);
}
}  // namespace

std::string FieldNamer::prefix() const {
  return source ? *source + " line " + std::to_string(line) + ": " : std::string();
}

std::string FieldNamer::operator()(const std::string& dashed) const {
  if (flag_style) return "--" + dashed;
  std::string s = dashed;
  for (char& c : s)
    if (c == '-') c = '_';
  return s;
}

PreparedCase prepare_case(const PredictInput& in, const PredictSetup& setup,
                          const FieldNamer& name) {
  auto fail = [&](const std::string& msg) { throw InputError(name.prefix() + msg); };

  PreparedCase c;
  model::Projectile proj;
  proj.mass_kg = required(in.mass, "mass", "kg", name);
  if (in.area) proj.area_m2 = in_range(*in.area, "area", name);
  if (in.diameter) {
    proj.diameter_m = in_range(*in.diameter, "diameter", name);
  } else if (in.area) {
    proj.diameter_m = 2.0 * std::sqrt(*in.area / kPi);   // effective diameter D' (paper Sect. 4.3)
    c.derived.diameter_derived = true;
  } else {
    fail(name("diameter") + " is required (m), or " + name("area") +
         " (m^2) to use the effective diameter 2 sqrt(A/pi)");
  }
  if (in.projectile_density)
    proj.density_kgpm3 = in_range(*in.projectile_density, "projectile-density", name);
  c.derived.diameter_m = proj.diameter_m;
  c.derived.projectile_density_kgpm3 = proj.density();
  c.derived.density_derived = !in.projectile_density;
  const double g = required(in.gravity, "gravity", "m/s^2", name);

  if (in.velocity && in.froude)
    fail("give " + name("velocity") + " or " + name("froude") + ", not both");
  if (!in.velocity && !in.froude)
    fail(name("velocity") + " (m/s) or " + name("froude") + " is required");
  const double froude = in.velocity
                            ? model::froude_number(in_range(*in.velocity, "velocity", name), g,
                                                   proj.diameter_m)
                            : in_range(*in.froude, "froude", name);
  c.froude = froude;

  const model::LawInfo* law = model::find_law(setup.law);
  const bool eq12 = setup.law == "sunday2022";
  const bool fit = eq12 && (in.f0_prime || in.h_prime);
  const bool law_needs_material = eq12 ? !fit : law && law->needs_material;
  std::optional<model::Material> material;
  if (in.friction_angle) in_range(*in.friction_angle, "friction-angle", name);
  if (in.bulk_density) in_range(*in.bulk_density, "bulk-density", name);
  if (in.friction_angle && in.bulk_density)
    material = model::Material{*in.friction_angle * kPi / 180.0, *in.bulk_density};
  else if (law_needs_material && in.bulk_density)
    fail(name("friction-angle") + " is required with " + name("bulk-density") + " (degrees)");
  else if (law_needs_material && in.friction_angle)
    fail(name("bulk-density") + " is required with " + name("friction-angle") + " (kg/m^3)");

  warn_unused(in, setup, fit, name, c.warnings);
  const bool law_uses_density = eq12 ? !fit : law && law->uses_projectile_density;
  if (in.area && !in.projectile_density && law_uses_density)
    c.warnings.push_back(
        "projectile density " + rounded_number(c.derived.projectile_density_kgpm3, 4) +
        " kg/m^3 is derived as m / (pi D^3 / 6), a sphere's, while " + name("area") +
        " describes a lander's face, whose mean density is usually far lower: give " +
        name("projectile-density"));

  c.context = model::LawContext{proj, law_needs_material ? material : std::nullopt, g};
  if (eq12) {
    if (fit && (in.friction_angle || in.bulk_density || in.alpha || in.eta))
      fail("give either " + name("friction-angle") + " and " + name("bulk-density") +
           " (physical path) or " + name("f0-prime") + ", " + name("h-prime") + " and " +
           name("z1-ratio") + " (fit path), not both");
    if (fit && setup.constants)
      fail("--constants gives the physical path's alpha, eta and z1'; it cannot be combined with " +
           name("f0-prime") + " and " + name("h-prime"));
    if (!fit && !material)
      fail(name("friction-angle") + " and " + name("bulk-density") + " (physical path) or " +
           name("f0-prime") + ", " + name("h-prime") + " and " + name("z1-ratio") +
           " (fit path) are required");
    model::Eq12Drag drag;
    if (fit) {
      model::FitConstants k;
      k.f0_prime_kg = required(in.f0_prime, "f0-prime", "kg", name);
      k.h_prime_kg = required(in.h_prime, "h-prime", "kg", name);
      k.z1_ratio = required(in.z1_ratio, "z1-ratio", "dimensionless", name);
      drag = model::fit_drag(proj, g, k);
    } else if (setup.constants) {
      if (in.alpha || in.eta || in.z1_ratio)
        fail("give --constants or " + name("alpha") + ", " + name("eta") + " and " +
             name("z1-ratio") + ", not both");
      drag = model::physical_drag(proj, *material, g, *setup.constants);
    } else {
      model::ScalingConstants k;
      if (in.alpha) k.alpha = in_range(*in.alpha, "alpha", name);
      if (in.eta) k.eta = in_range(*in.eta, "eta", name);
      if (in.z1_ratio) k.z1_ratio = in_range(*in.z1_ratio, "z1-ratio", name);
      drag = model::physical_drag(proj, *material, g, k);
    }
    c.eq12 = drag;
    c.path = fit ? "fit" : "physical";
  } else {
    if (in.f0_prime || in.h_prime || in.alpha || in.eta || in.z1_ratio)
      fail("law = " + setup.law + " takes its constants as --law-param KEY=VALUE, not " +
           name(in.f0_prime ? "f0-prime" : in.h_prime ? "h-prime" : in.alpha ? "alpha"
                : in.eta ? "eta" : "z1-ratio"));
    if (setup.options.method == model::Method::closed)
      fail("--method = closed is only available for law sunday2022 (the other laws have no "
           "closed-form duration); use auto or ode");
    try {
      c.law = model::make_law(setup.law, setup.law_params, c.context);
    } catch (const std::invalid_argument& e) {
      fail(e.what());
    }
    c.path = "law_params";
  }
  return c;
}

model::Prediction predict_prepared(const PreparedCase& c, const PredictSetup& setup) {
  model::Prediction p = c.eq12 ? model::predict_eq12(*c.eq12, c.froude, setup.options)
                               : model::predict_law(*c.law, c.context, c.froude, setup.options);
  p.path = c.path;
  for (const auto& w : c.warnings) p.warnings.push_back(w);
  for (auto& w : model::calibration_warnings(c.context.projectile, c.context.material, c.froude))
    p.warnings.push_back(w);
  return p;
}

model::Trajectory trajectory_prepared(const PreparedCase& c, const PredictSetup& setup,
                                      int samples) {
  return c.eq12 ? model::trajectory_eq12(*c.eq12, c.froude, samples, setup.options)
                : model::trajectory_law(*c.law, c.context, c.froude, samples, setup.options);
}

model::Prediction predict_case(const PredictInput& in, const PredictSetup& setup,
                               const FieldNamer& name) {
  return predict_prepared(prepare_case(in, setup, name), setup);
}

}  // namespace regolith::cli
