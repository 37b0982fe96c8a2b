// Validation of one predict case and the call into the closed forms or the ODE (the inputs of
// model/predict_inputs.h).
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "regolith/model/predict_inputs.h"

#include "regolith/model/eq12_closed_form.h"
#include "regolith/model/input_ranges.h"

namespace regolith::model {

using util::InputError;

namespace {
constexpr double kPi = 3.14159265358979323846;

// The ranges prepare_case checks, looked up by name once (input_range searches the table by
// name, which cost more than the prediction itself in a batch of closed forms).
struct Ranges {
  const InputRange& mass = input_range("mass");
  const InputRange& diameter = input_range("diameter");
  const InputRange& area = input_range("area");
  const InputRange& gravity = input_range("gravity");
  const InputRange& velocity = input_range("velocity");
  const InputRange& froude = input_range("froude");
  const InputRange& friction_angle = input_range("friction-angle");
  const InputRange& bulk_density = input_range("bulk-density");
  const InputRange& projectile_density = input_range("projectile-density");
  const InputRange& alpha = input_range("alpha");
  const InputRange& eta = input_range("eta");
  const InputRange& z1_ratio = input_range("z1-ratio");
  const InputRange& f0_prime = input_range("f0-prime");
  const InputRange& h_prime = input_range("h-prime");
};
const Ranges& ranges() {
  static const Ranges r;
  return r;
}

// The value of a field in its accepted range (model/input_ranges.h names the ranges like the
// flags), or an InputError naming field, value and range. The label and the message are built
// only for a value out of range: a batch or an array checks millions of good values.
double in_range(double v, const InputRange& r, const FieldNamer& name) {
  if (v >= r.lo && v <= r.hi) return v;   // false for NaN
  if (auto problem = range_problem(r.name, v, name(r.name)))
    throw InputError(name.prefix() + *problem);
  return v;
}

double required(const std::optional<double>& v, const InputRange& r, const char* unit,
                const FieldNamer& name) {
  if (!v) throw InputError(name.prefix() + name(r.name) + " is required (" + unit + ")");
  return in_range(*v, r, name);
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
  const bool eq12 = setup.law == "sunday2022";
  const LawInfo* law = eq12 ? nullptr : find_law(setup.law);   // eq12's flags are its paths
  const bool uses_material = eq12 ? !fit_path : law && law->needs_material;
  const bool uses_area = eq12 ? !fit_path : law && law->uses_area;
  const bool uses_density = eq12 ? !fit_path : law && law->uses_projectile_density;
  auto warn = [&](const std::string& names, bool plural) {   // builds text only for a warning
    const std::string by = eq12 ? "the fit path of law sunday2022" : "law " + setup.law;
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
  const Ranges& R = ranges();

  PreparedCase c;
  Projectile proj;
  proj.mass_kg = required(in.mass, R.mass, "kg", name);
  if (in.area) proj.area_m2 = in_range(*in.area, R.area, name);
  if (in.diameter) {
    proj.diameter_m = in_range(*in.diameter, R.diameter, name);
  } else if (in.area) {
    proj.diameter_m = 2.0 * std::sqrt(*in.area / kPi);   // effective diameter D' (paper Sect. 4.3)
    c.derived.diameter_derived = true;
  } else {
    fail(name("diameter") + " is required (m), or " + name("area") +
         " (m^2) to use the effective diameter 2 sqrt(A/pi)");
  }
  if (in.projectile_density)
    proj.density_kgpm3 = in_range(*in.projectile_density, R.projectile_density, name);
  c.derived.diameter_m = proj.diameter_m;
  c.derived.projectile_density_kgpm3 = proj.density();
  c.derived.density_derived = !in.projectile_density;
  const double g = required(in.gravity, R.gravity, "m/s^2", name);

  if (in.velocity && in.froude)
    fail("give " + name("velocity") + " or " + name("froude") + ", not both");
  if (!in.velocity && !in.froude)
    fail(name("velocity") + " (m/s) or " + name("froude") + " is required");
  const double froude = in.velocity
                            ? froude_number(in_range(*in.velocity, R.velocity, name), g,
                                                   proj.diameter_m)
                            : in_range(*in.froude, R.froude, name);
  c.froude = froude;

  const bool eq12 = setup.law == "sunday2022";
  const LawInfo* law = eq12 ? nullptr : find_law(setup.law);   // eq12's flags are its paths
  const bool fit = eq12 && (in.f0_prime || in.h_prime);
  const bool law_needs_material = eq12 ? !fit : law && law->needs_material;
  std::optional<Material> material;
  if (in.friction_angle) in_range(*in.friction_angle, R.friction_angle, name);
  if (in.bulk_density) in_range(*in.bulk_density, R.bulk_density, name);
  if (in.friction_angle && in.bulk_density)
    material = Material{*in.friction_angle * kPi / 180.0, *in.bulk_density};
  else if (law_needs_material && in.bulk_density)
    fail(name("friction-angle") + " is required with " + name("bulk-density") + " (degrees)");
  else if (law_needs_material && in.friction_angle)
    fail(name("bulk-density") + " is required with " + name("friction-angle") + " (kg/m^3)");

  warn_unused(in, setup, fit, name, c.warnings);
  const bool law_uses_density = eq12 ? !fit : law && law->uses_projectile_density;
  if (in.area && !in.projectile_density && law_uses_density)
    c.warnings.push_back(
        "projectile density " + message_number(c.derived.projectile_density_kgpm3, 4) +
        " kg/m^3 is derived as m / (pi D^3 / 6), a sphere's, while " + name("area") +
        " describes a lander's face, whose mean density is usually far lower: give " +
        name("projectile-density"));

  c.context = LawContext{proj, law_needs_material ? material : std::nullopt, g};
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
    Eq12Drag drag;
    if (fit) {
      FitConstants k;
      k.f0_prime_kg = required(in.f0_prime, R.f0_prime, "kg", name);
      k.h_prime_kg = required(in.h_prime, R.h_prime, "kg", name);
      k.z1_ratio = required(in.z1_ratio, R.z1_ratio, "dimensionless", name);
      drag = fit_drag(proj, g, k);
    } else if (setup.constants) {
      if (in.alpha || in.eta || in.z1_ratio)
        fail("give --constants or " + name("alpha") + ", " + name("eta") + " and " +
             name("z1-ratio") + ", not both");
      drag = physical_drag(proj, *material, g, *setup.constants);
    } else {
      ScalingConstants k;
      if (in.alpha) k.alpha = in_range(*in.alpha, R.alpha, name);
      if (in.eta) k.eta = in_range(*in.eta, R.eta, name);
      if (in.z1_ratio) k.z1_ratio = in_range(*in.z1_ratio, R.z1_ratio, name);
      drag = physical_drag(proj, *material, g, k);
    }
    c.eq12 = drag;
    c.path = fit ? "fit" : "physical";
  } else {
    if (in.f0_prime || in.h_prime || in.alpha || in.eta || in.z1_ratio)
      fail("law = " + setup.law + " takes its constants as --law-param KEY=VALUE, not " +
           name(in.f0_prime ? "f0-prime" : in.h_prime ? "h-prime" : in.alpha ? "alpha"
                : in.eta ? "eta" : "z1-ratio"));
    if (setup.options.method == Method::closed)
      fail("--method = closed is only available for law sunday2022 (the other laws have no "
           "closed-form duration); use auto or ode");
    try {
      c.law = make_law(setup.law, setup.law_params, c.context);
    } catch (const std::invalid_argument& e) {
      fail(e.what());
    }
    c.path = "law_params";
  }
  return c;
}

Prediction predict_prepared(const PreparedCase& c, const PredictSetup& setup) {
  Prediction p = c.eq12 ? predict_eq12(*c.eq12, c.froude, setup.options)
                               : predict_law(*c.law, c.context, c.froude, setup.options);
  p.path = c.path;
  for (const auto& w : c.warnings) p.caveats.warnings.push_back(w);
  for (auto& w : calibration_warnings(c.context.projectile, c.context.material, c.froude))
    p.caveats.warnings.push_back(w);
  return p;
}

Trajectory trajectory_prepared(const PreparedCase& c, const PredictSetup& setup,
                                      int samples) {
  return c.eq12 ? trajectory_eq12(*c.eq12, c.froude, samples, setup.options)
                : trajectory_law(*c.law, c.context, c.froude, samples, setup.options);
}

double depth_prepared(const PreparedCase& c, const PredictSetup& setup) {
  if (c.eq12 && setup.options.method != Method::ode)
    return depth_scaled_lanes(scaled(*c.eq12), c.froude) * c.eq12->diameter_m;   // as predict_eq12
  return predict_prepared(c, setup).z_stop_m;
}

bool depth_fit_columns(const FitColumns& in, std::size_t n, double* z_stop_m, double* froude_out,
                       unsigned char* beyond) {
  const Ranges& R = ranges();
  auto ok = [](double v, const InputRange& r) { return v >= r.lo && v <= r.hi; };   // as in_range
  constexpr std::size_t kChunk = 2048;   // the scaled columns of a chunk stay in L2
  std::vector<double> F(kChunk), H(kChunk), Z1(kChunk), fr(kChunk), z(kChunk);
  for (std::size_t at = 0; at < n; at += kChunk) {
    const std::size_t m = std::min(kChunk, n - at);
    bool good = true;
    for (std::size_t j = 0; j < m; ++j) {   // prepare_case's checks and derivations, fit path
      const std::size_t i = at + j;
      good &= ok(in.mass[i], R.mass) & ok(in.diameter[i], R.diameter) & ok(in.gravity[i], R.gravity) &
              ok(in.f0_prime[i], R.f0_prime) & ok(in.h_prime[i], R.h_prime) & ok(in.z1_ratio[i], R.z1_ratio) &
              (in.velocity ? ok(in.velocity[i], R.velocity) : ok(in.froude[i], R.froude));
      Projectile proj;
      proj.mass_kg = in.mass[i];
      proj.diameter_m = in.diameter[i];
      const ScaledDrag s = scaled(fit_drag(proj, in.gravity[i], {in.f0_prime[i], in.h_prime[i], in.z1_ratio[i]}));
      F[j] = s.F, H[j] = s.H, Z1[j] = s.Z1;
      fr[j] = in.velocity ? froude_number(in.velocity[i], in.gravity[i], in.diameter[i]) : in.froude[i];
    }
    if (!good) return false;
    if (beyond)   // a pass of its own: in the loop above it cost six times as much
      for (std::size_t j = 0; j < m; ++j) {
        Projectile proj;
        proj.mass_kg = in.mass[at + j];
        proj.diameter_m = in.diameter[at + j];
        beyond[at + j] = beyond_calibration(proj, std::nullopt, fr[j]);
      }
    depth_scaled_lanes(F.data(), H.data(), Z1.data(), fr.data(), z.data(), m);
    for (std::size_t j = 0; j < m; ++j) z_stop_m[at + j] = z[j] * in.diameter[at + j];
    if (froude_out) std::copy(fr.begin(), fr.begin() + m, froude_out + at);
  }
  return true;
}

Prediction predict_case(const PredictInput& in, const PredictSetup& setup,
                               const FieldNamer& name) {
  return predict_prepared(prepare_case(in, setup, name), setup);
}

}  // namespace regolith::model
