#include "regolith/inversion/inputs.h"

#include <cmath>
#include <limits>
#include <vector>

#include "regolith/model/input_ranges.h"
#include "regolith/model/parameters.h"
#include "regolith/util/errors.h"
#include "regolith/util/number_text.h"

namespace regolith::inversion {

using util::InputError;
using util::parse_double;

namespace {

constexpr double kPi = 3.14159265358979323846;

void require(const std::optional<std::string>& problem) {
  if (problem) throw InputError(*problem);
}

}  // namespace

// Where the inversion's arithmetic holds: the accepted range of every number it reads, checked
// after the basic ones (a number, positive, finite) so that an extreme value is named with its
// range instead of reaching the forward model's special functions as an overflow or a NaN. What
// the forward model reads takes the model's own ranges (model/input_ranges.h: an impact predict
// accepts, invert accepts); the observations and sigmas have their own. All were tried at their
// edges (tests/cli, "TheEdgesOfTheAcceptedRanges"); an input inside them that still breaks the
// arithmetic is caught and named as such (exit 2). `sigma_of_value`:
// the largest 1-sigma as a fraction of the value (a Gaussian wider than its mean is mostly
// truncated away and no longer describes a measurement).
const std::vector<AcceptedRange>& invert_accepted_ranges() {
  static const std::vector<AcceptedRange> ranges = [] {
    auto model_range = [](const char* key, const char* unit, double sigma_of_value) {
      const model::InputRange& r = model::input_range(key);
      return AcceptedRange{key, r.lo, r.hi, unit, sigma_of_value};
    };
    return std::vector<AcceptedRange>{
        model_range("mass", "kg", 1.0),
        model_range("diameter", "m", 1.0),
        model_range("area", "m^2", 0.0),
        model_range("projectile-density", "kg/m^3", 0.0),
        model_range("gravity", "m/s^2", 1.0),
        model_range("velocity", "m/s", 0.0),
        {"velocity-sigma", 0.0, 1e4, "m/s", 0.0},
        model_range("froude", "", 0.0),
        {"depth", 0.0, 1e6, "m", 0.0},
        {"duration", 0.0, 1e7, "s", 0.0},
        model_range("bulk-density", "kg/m^3", 1.0),
        {"friction-angle-sigma", 0.0, 45.0, "deg", 0.0},
        model_range("alpha", "dimensionless", 1.0),
        model_range("eta", "dimensionless", 1.0),
        model_range("z1-ratio", "dimensionless", 1.0)};
  }();
  return ranges;
}

namespace {

const AcceptedRange* accepted_range(const std::string& key) {
  for (const auto& r : invert_accepted_ranges())
    if (key == r.key) return &r;
  return nullptr;
}

std::string range_text(const AcceptedRange& r) {
  auto num = [](double v) { return model::message_number(v); };
  return "must lie in [" + num(r.lo) + ", " + num(r.hi) + "]" +
         (std::string(r.unit).empty() ? "" : std::string(" ") + r.unit);
}

class Reader {
 public:
  explicit Reader(const FieldSource& s) : s_(s) {}
  bool has(const std::string& k) const { return s_.get(k).has_value(); }
  std::string name(const std::string& k) const { return s_.name(k); }
  double number(const std::string& k) const {
    const auto text = s_.get(k);
    const auto v = parse_double(*text);
    if (!v) throw InputError(name(k) + " = '" + *text + "' is not a number");
    return *v;
  }
  double positive(const std::string& k, const std::string& unit) const {
    if (!has(k)) throw InputError(name(k) + " is required (" + unit + ")");
    const double v = number(k);
    require(model::check_positive_finite(name(k), v, unit));
    in_range(k, v);
    return v;
  }
  double non_negative(const std::string& k, const std::string& unit) const {
    const double v = number(k);
    require(model::check_non_negative_finite(name(k), v, unit));
    in_range(k, v);
    return v;
  }
  // The accepted range of key k (nothing to check when it has none).
  void in_range(const std::string& k, double v) const {
    const AcceptedRange* r = accepted_range(k);
    if (r && !(v >= r->lo && v <= r->hi))
      throw InputError(name(k) + " = " + model::message_number(v) + " is out of range: " +
                       range_text(*r));
  }
  // value and optional sigma ("k" and "k-sigma"); a sigma without its value is an error.
  Measured measured(const std::string& k, const std::string& unit) const {
    Measured m;
    m.value = positive(k, unit);
    if (has(k + "-sigma")) m.sigma = sigma(k, m.value, unit);
    return m;
  }
  // The 1-sigma of key k: positive, finite, and at most its range's fraction of the value.
  double sigma(const std::string& k, double value, const std::string& unit) const {
    const double sd = positive(k + "-sigma", unit);
    const AcceptedRange* r = accepted_range(k);
    if (r && r->sigma_of_value > 0.0 && !(sd <= r->sigma_of_value * value)) {
      const std::string most = r->sigma_of_value == 1.0
                                   ? name(k)
                                   : model::message_number(r->sigma_of_value) + " x " + name(k);
      throw InputError(name(k + "-sigma") + " = " + model::message_number(sd) +
                       " is out of range: must lie in (0, " +
                       model::message_number(r->sigma_of_value * value) + "] " + unit +
                       " (at most " + most + ")");
    }
    return sd;
  }
  // LO:HI with floor < LO < HI < ceiling (or <= with `inclusive`).
  Prior range(const std::string& k, double floor, double ceiling, bool inclusive,
                         const std::string& accepted) const {
    const std::string text = *s_.get(k);
    const auto colon = text.find(':');
    const auto lo = colon == std::string::npos ? std::nullopt : parse_double(text.substr(0, colon));
    const auto hi = colon == std::string::npos ? std::nullopt : parse_double(text.substr(colon + 1));
    if (!lo || !hi) throw InputError(name(k) + " = '" + text + "' is not LO:HI (" + accepted + ")");
    const bool inside = inclusive ? *lo >= floor && *hi <= ceiling : *lo > floor && *hi < ceiling;
    if (!(std::isfinite(*lo) && std::isfinite(*hi) && *lo < *hi && inside))
      throw InputError(name(k) + " = " + text + " is out of range: must be LO:HI with " + accepted);
    return {*lo, *hi};
  }
 private:
  const FieldSource& s_;
};

}  // namespace

const std::vector<InputKey>& invert_input_keys() {
  static const std::vector<InputKey> keys{
      {"mass", "projectile mass [kg]", false},
      {"mass-sigma", "1-sigma uncertainty of --mass [kg] (marginalized)", false},
      {"diameter", "projectile diameter [m] (effective D' for a non-sphere)", false},
      {"diameter-sigma", "1-sigma uncertainty of --diameter [m] (marginalized)", false},
      {"area", "projectile cross-section [m^2] (default: pi D^2 / 4); without --diameter, "
               "D' = 2 sqrt(A/pi)", false},
      {"projectile-density", "projectile bulk density [kg/m^3] (default: m / sphere volume)", false},
      {"velocity", "impact speed at first contact [m/s]", false},
      {"velocity-sigma", "1-sigma uncertainty of --velocity [m/s] (marginalized)", false},
      {"froude", "Froude number v / sqrt(g D), instead of --velocity", false},
      {"depth", "measured penetration depth from first contact [m]", false},
      {"depth-sigma", "1-sigma uncertainty of --depth [m]", false},
      {"duration", "measured collision duration [s] (v* < 1e-2 criterion, t_stop_vstar)", false},
      {"duration-sigma", "1-sigma uncertainty of --duration [s]", false},
      {"gravity", "gravity [m/s^2]", true},
      {"gravity-sigma", "1-sigma uncertainty of --gravity [m/s^2] (marginalized)", true},
      {"friction-angle", "known friction angle [deg] (when solving for bulk density)", true},
      {"friction-angle-sigma", "1-sigma uncertainty of --friction-angle [deg] (marginalized)", true},
      {"bulk-density", "known bulk density [kg/m^3] (when solving for the friction angle)", true},
      {"bulk-density-sigma", "1-sigma uncertainty of --bulk-density [kg/m^3] (marginalized)", true},
      {"friction-angle-range", "uniform prior LO:HI [deg] (default 10:60)", true},
      {"bulk-density-range", "uniform prior LO:HI [kg/m^3] (default 300:3500)", true},
      {"alpha", "friction scaling constant of Eq. 10 (default 19.6)", true},
      {"alpha-sigma", "1-sigma uncertainty of alpha (marginalized)", true},
      {"eta", "inertial drag scaling constant of Eq. 11 (default 3.7)", true},
      {"eta-sigma", "1-sigma uncertainty of eta (marginalized)", true},
      {"z1-ratio", "z_1 / D (default 0.4)", true},
      {"z1-ratio-sigma", "1-sigma uncertainty of z1-ratio (marginalized)", true},
      {"solve-for", "friction-angle, bulk-density or both", true}};
  return keys;
}

Impact read_impact(const FieldSource& src, const std::string& label, double gravity_mps2,
                   bool* diameter_from_area) {
  const Reader r(src);
  Impact im;
  im.label = label;
  im.mass_kg = r.measured("mass", "kg");
  if (r.has("area")) im.area_m2 = r.positive("area", "m^2");
  const bool from_area = !r.has("diameter") && im.area_m2;
  if (from_area) {
    if (r.has("diameter-sigma"))
      throw InputError(r.name("diameter-sigma") + " needs " + r.name("diameter") +
                       " (with " + r.name("area") + " alone the diameter is D' = 2 sqrt(A/pi))");
    im.diameter_m.value = 2.0 * std::sqrt(*im.area_m2 / kPi);   // effective D' (paper Sect. 4.3)
  } else if (r.has("diameter")) {
    im.diameter_m = r.measured("diameter", "m");
  } else {
    throw InputError(r.name("diameter") + " is required (m), or " + r.name("area") +
                     " (m^2) to use the effective diameter 2 sqrt(A/pi)");
  }
  if (diameter_from_area) *diameter_from_area = from_area;
  if (r.has("projectile-density")) {
    im.projectile_density_kgpm3 = r.positive("projectile-density", "kg/m^3");
  } else {
    // The sphere's density the model falls back to: an absurd one (a 1 kg sphere 1e23 m wide)
    // is a mistyped diameter, not a projectile.
    const double rho_p = im.mass_kg.value / (kPi * std::pow(im.diameter_m.value, 3) / 6.0);
    const AcceptedRange& a = *accepted_range("projectile-density");
    if (!(rho_p >= a.lo && rho_p <= a.hi))
      throw InputError("the projectile density m / (pi D^3 / 6) = " + model::message_number(rho_p) +
                       " kg/m^3 from " + r.name("mass") + " and " +
                       r.name(from_area ? "area" : "diameter") + " is out of range: " +
                       range_text(a) + " (give " + r.name("projectile-density") +
                       " for a projectile that is not a solid sphere)");
  }
  if (r.has("velocity") && r.has("froude"))
    throw InputError("give " + r.name("velocity") + " or " + r.name("froude") + ", not both");
  const double speed_scale = std::sqrt(gravity_mps2 * im.diameter_m.value);
  if (r.has("velocity")) {
    im.velocity_mps.value = r.non_negative("velocity", "m/s");
    const double fr = im.velocity_mps.value / speed_scale;
    const AcceptedRange& a = *accepted_range("froude");
    if (!(fr <= a.hi))
      throw InputError(r.name("velocity") + " = " + model::message_number(im.velocity_mps.value) +
                       " m/s is out of range: its Froude number v / sqrt(g D) = " +
                       model::message_number(fr) + " (with " + r.name("gravity") + " and " +
                       r.name(from_area ? "area" : "diameter") + ") " + range_text(a));
  } else if (r.has("froude")) {
    // A Froude number fixes the speed at the nominal gravity and diameter.
    im.velocity_mps.value = r.non_negative("froude", "") * speed_scale;
  } else {
    throw InputError(r.name("velocity") + " (m/s) or " + r.name("froude") + " is required");
  }
  if (r.has("velocity-sigma")) {
    if (!r.has("velocity"))
      throw InputError(r.name("velocity-sigma") + " needs " + r.name("velocity"));
    im.velocity_mps.sigma = r.positive("velocity-sigma", "m/s");
  }
  im.obs.depth_m = r.positive("depth", "m");
  im.obs.depth_sigma_m = r.positive("depth-sigma", "m");
  if (r.has("duration") != r.has("duration-sigma"))
    throw InputError(r.has("duration")
                         ? r.name("duration-sigma") + " is required with " + r.name("duration") + " (s)"
                         : r.name("duration-sigma") + " needs " + r.name("duration"));
  if (r.has("duration")) {
    im.obs.duration_s = r.positive("duration", "s");
    im.obs.duration_sigma_s = r.positive("duration-sigma", "s");
  }
  return im;
}

SiteProblem read_site(const FieldSource& src) {
  const Reader r(src);
  SiteProblem s;
  if (!r.has("solve-for"))
    throw InputError(r.name("solve-for") + " is required: friction-angle, bulk-density or both");
  const std::string solve = *src.get("solve-for");
  if (solve == "friction-angle") s.solve_for = FreeSet::friction_angle;
  else if (solve == "bulk-density") s.solve_for = FreeSet::bulk_density;
  else if (solve == "both") s.solve_for = FreeSet::both;
  else
    throw InputError(r.name("solve-for") + " = " + solve +
                     " is not accepted: use friction-angle, bulk-density or both");
  s.gravity_mps2 = r.measured("gravity", "m/s^2");

  const bool phi_free = s.solve_for != FreeSet::bulk_density;
  const bool rho_free = s.solve_for != FreeSet::friction_angle;
  for (const auto& [free, is_free] : {std::pair<std::string, bool>{"friction-angle", phi_free},
                                      {"bulk-density", rho_free}}) {
    if (is_free && r.has(free))
      throw InputError(r.name(free) + " cannot be given with --solve-for " + solve + ": it is " +
                       (solve == "both" ? "an" : "the") + " unknown (its prior is " +
                       r.name(free + "-range") + ")");
    if (is_free && r.has(free + "-sigma"))
      throw InputError(r.name(free + "-sigma") + " cannot be given with --solve-for " + solve);
    if (!is_free && r.has(free + "-range"))
      throw InputError(r.name(free + "-range") + " applies only with --solve-for " + free +
                       " or both");
  }
  if (!phi_free) {
    if (!r.has("friction-angle"))
      throw InputError(r.name("friction-angle") + " is required with --solve-for bulk-density "
                       "(degrees)");
    s.friction_angle_deg.value = r.number("friction-angle");
    require(model::check_friction_angle_deg(r.name("friction-angle"), s.friction_angle_deg.value));
    if (r.has("friction-angle-sigma"))
      s.friction_angle_deg.sigma = r.positive("friction-angle-sigma", "deg");
  }
  if (!rho_free) {
    if (!r.has("bulk-density"))
      throw InputError(r.name("bulk-density") + " is required with --solve-for friction-angle "
                       "(kg/m^3)");
    s.bulk_density_kgpm3 = r.measured("bulk-density", "kg/m^3");
  }
  if (phi_free && r.has("friction-angle-range"))
    s.friction_angle_prior =
        r.range("friction-angle-range", 0.0, 90.0, false, "0 < LO < HI < 90 (degrees)");
  if (rho_free && r.has("bulk-density-range")) {
    const AcceptedRange& a = *accepted_range("bulk-density");
    s.bulk_density_prior = r.range("bulk-density-range", a.lo, a.hi, true,
                                   model::message_number(a.lo) + " <= LO < HI <= " +
                                       model::message_number(a.hi) + " (kg/m^3)");
  }

  double* value[3] = {&s.constants.value.alpha, &s.constants.value.eta,
                      &s.constants.value.z1_ratio};
  const char* key[3] = {"alpha", "eta", "z1-ratio"};
  for (int a = 0; a < 3; ++a) {
    if (r.has(key[a])) *value[a] = r.positive(key[a], "dimensionless");
    if (r.has(std::string(key[a]) + "-sigma")) {
      const double sd = r.sigma(key[a], *value[a], "dimensionless");
      s.constants.covariance[a][a] = sd * sd;
    }
  }
  s.constants.source = "command line";
  return s;
}

}  // namespace regolith::inversion
