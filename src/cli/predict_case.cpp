// Validation of one predict case and the call into the model layer.
#include <cmath>
#include <stdexcept>

#include "regolith/cli/errors.h"
#include "regolith/cli/output.h"
#include "regolith/cli/predict_command.h"

namespace regolith::cli {

namespace {
constexpr double kPi = 3.14159265358979323846;

void require(const std::optional<std::string>& problem, const FieldNamer& name) {
  if (problem) throw InputError(name.prefix() + *problem);
}

double positive(const std::optional<double>& v, const std::string& field, const std::string& unit,
                const FieldNamer& name) {
  if (!v) throw InputError(name.prefix() + name(field) + " is required (" + unit + ")");
  require(model::check_positive_finite(name(field), *v, unit), name);
  return *v;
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
  auto check = [&](const std::optional<std::string>& problem) {
    if (problem) fail(*problem);
  };

  model::Projectile proj;
  proj.mass_kg = positive(in.mass, "mass", "kg", name);
  if (in.area) {
    check(model::check_positive_finite(name("area"), *in.area, "m^2"));
    proj.area_m2 = *in.area;
  }
  if (in.diameter) {
    check(model::check_positive_finite(name("diameter"), *in.diameter, "m"));
    proj.diameter_m = *in.diameter;
  } else if (in.area) {
    proj.diameter_m = 2.0 * std::sqrt(*in.area / kPi);   // effective diameter D' (paper Sect. 4.3)
  } else {
    fail(name("diameter") + " is required (m), or " + name("area") +
         " (m^2) to use the effective diameter 2 sqrt(A/pi)");
  }
  if (in.projectile_density) {
    check(model::check_positive_finite(name("projectile-density"), *in.projectile_density,
                                       "kg/m^3"));
    proj.density_kgpm3 = *in.projectile_density;
  }
  const double g = positive(in.gravity, "gravity", "m/s^2", name);

  if (in.velocity && in.froude)
    fail("give " + name("velocity") + " or " + name("froude") + ", not both");
  if (!in.velocity && !in.froude)
    fail(name("velocity") + " (m/s) or " + name("froude") + " is required");
  double froude = 0.0;
  if (in.velocity) {
    check(model::check_non_negative_finite(name("velocity"), *in.velocity, "m/s"));
    froude = model::froude_number(*in.velocity, g, proj.diameter_m);
  } else {
    check(model::check_non_negative_finite(name("froude"), *in.froude, ""));
    froude = *in.froude;
  }

  std::optional<model::Material> material;
  if (in.friction_angle || in.bulk_density) {
    model::Material m;
    if (in.friction_angle) {
      check(model::check_friction_angle_deg(name("friction-angle"), *in.friction_angle));
      m.friction_angle_rad = *in.friction_angle * kPi / 180.0;
    }
    if (in.bulk_density) {
      check(model::check_positive_finite(name("bulk-density"), *in.bulk_density, "kg/m^3"));
      m.bulk_density_kgpm3 = *in.bulk_density;
    }
    if (in.friction_angle && in.bulk_density) material = m;
    else if (!in.friction_angle) fail(name("friction-angle") + " is required with " + name("bulk-density") + " (degrees)");
    else fail(name("bulk-density") + " is required with " + name("friction-angle") + " (kg/m^3)");
  }

  PreparedCase c;
  c.froude = froude;
  c.context = model::LawContext{proj, material, g};
  if (setup.law == "sunday2022") {
    const bool fit = in.f0_prime || in.h_prime;
    const bool physical = material || in.alpha || in.eta;
    if (fit && physical)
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
      model::FitConstants c;
      c.f0_prime_kg = positive(in.f0_prime, "f0-prime", "kg", name);
      c.h_prime_kg = positive(in.h_prime, "h-prime", "kg", name);
      c.z1_ratio = positive(in.z1_ratio, "z1-ratio", "dimensionless", name);
      drag = model::fit_drag(proj, g, c);
    } else if (setup.constants) {
      if (in.alpha || in.eta || in.z1_ratio)
        fail("give --constants or " + name("alpha") + ", " + name("eta") + " and " +
             name("z1-ratio") + ", not both");
      drag = model::physical_drag(proj, *material, g, *setup.constants);
    } else {
      model::ScalingConstants c;
      if (in.alpha) c.alpha = positive(in.alpha, "alpha", "dimensionless", name);
      if (in.eta) c.eta = positive(in.eta, "eta", "dimensionless", name);
      if (in.z1_ratio) c.z1_ratio = positive(in.z1_ratio, "z1-ratio", "dimensionless", name);
      drag = model::physical_drag(proj, *material, g, c);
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
