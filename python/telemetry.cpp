// regolith.telemetry.measure: the CLI's telemetry on NumPy arrays. The samples become a trace by
// telemetry::trace_from_samples (the conversion and checks of a foreign CSV), the unit-slip
// guards and telemetry::measure are the CLI's own, so that a notebook and `regolith telemetry
// FILE.csv` measure the same samples to the same numbers.
#include <cmath>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "module.h"
#include "regolith/compose/telemetry_inversion.h"
#include "regolith/util/errors.h"
#include "regolith/telemetry/measure.h"
#include "regolith/telemetry/trace.h"

namespace py = pybind11;
using namespace pybind11::literals;

namespace regolith::python {
namespace {

// The layer's messages name the CLI's flags; here the keyword: "--time-unit" -> "time_unit".
std::string in_python_words(const std::string& message) {
  static const std::regex flag("--([a-z][a-z0-9]*(-[a-z0-9]+)*)");
  std::string out;
  auto it = std::sregex_iterator(message.begin(), message.end(), flag);
  std::size_t at = 0;
  for (; it != std::sregex_iterator(); ++it) {
    out += message.substr(at, it->position() - at);
    std::string k = (*it)[1];
    for (char& c : k)
      if (c == '-') c = '_';
    out += k;
    at = it->position() + it->length();
  }
  return out + message.substr(at);
}

std::vector<double> samples_of(const py::handle& x, const char* name) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(x);
  } catch (const py::error_already_set&) {
    a = {};
  }
  if (!a || a.ndim() != 1) throw py::value_error(std::string(name) + " must be a 1-D array of numbers");
  return std::vector<double>(a.data(), a.data() + a.size());
}

template <class E>
E choice(const std::string& keyword, const std::string& v,
         std::initializer_list<std::pair<const char*, E>> options) {
  std::string accepted;
  for (const auto& [name, e] : options) {
    if (v == name) return e;
    accepted += (accepted.empty() ? "" : ", ") + std::string(name);
  }
  throw py::value_error(keyword + " = " + v + " is not accepted: use " + accepted);
}

py::object number_or_none(const std::optional<double>& v) { return v ? py::cast(*v) : py::none(); }

py::array_t<double> array_of(const std::vector<double>& v) {
  py::array_t<double> a(v.size());
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::dict measure(const py::object& t, const py::object& a, const py::object& ax,
                 const py::object& ay, const py::object& az, const std::optional<std::string>& axis,
                 const std::string& signal, const std::string& positive,
                 const std::string& time_unit, const std::string& accel_unit, double gravity,
                 double diameter, std::optional<double> velocity,
                 std::optional<double> velocity_sigma, bool released_at_start,
                 std::optional<double> impact_time, std::optional<double> cutoff_tstar,
                 bool filter, std::optional<double> vstar_threshold, bool invert,
                 const std::optional<std::string>& solve_for, std::optional<double> mass,
                 std::optional<double> bulk_density, std::optional<double> bulk_density_sigma,
                 std::optional<double> friction_angle, std::optional<double> friction_angle_sigma,
                 bool no_duration, std::optional<double> model_sigma) {
  telemetry::ReadOptions ro;
  // The reader's own names for the choices, as the CLI reads its flags.
  auto read_choice = [&ro](const char* field, const std::string& text) {
    try {
      telemetry::set_reading_choice(ro, field, text);
    } catch (const telemetry::TraceError& e) {
      throw py::value_error(in_python_words(e.what()));
    }
  };
  read_choice("signal", signal);
  read_choice("positive", positive);
  read_choice("time-unit", time_unit);
  read_choice("accel-unit", accel_unit);
  ro.gravity_mps2 = gravity;
  std::vector<std::vector<double>> axes;
  const bool three = !ax.is_none() || !ay.is_none() || !az.is_none();
  if (three == !a.is_none())
    throw py::value_error("give a (one vertical axis) or ax, ay and az (three axes), not both or neither");
  if (three) {
    if (ax.is_none() || ay.is_none() || az.is_none())
      throw py::value_error("three axes need ax, ay and az");
    if (!axis) throw py::value_error("axis is required with ax, ay, az: x, y, z or norm");
    read_choice("axis", *axis);
    axes = {samples_of(ax, "ax"), samples_of(ay, "ay"), samples_of(az, "az")};
  } else {
    if (axis) throw py::value_error("axis needs ax, ay and az (three axes)");
    axes = {samples_of(a, "a")};
  }
  const std::vector<double> time = samples_of(t, "t");

  telemetry::MeasureOptions mo;
  mo.gravity_mps2 = gravity;
  mo.diameter_m = diameter;
  mo.filter = filter;
  if (cutoff_tstar) {
    if (!filter) throw py::value_error("cutoff_tstar cannot be given with filter=False");
    mo.cutoff_tstar = *cutoff_tstar;
  }
  if (vstar_threshold) mo.vstar_threshold = *vstar_threshold;
  mo.impact_time_s = impact_time;
  mo.velocity_mps = velocity;
  mo.velocity_sigma_mps = velocity_sigma.value_or(0.0);
  mo.released_at_start = released_at_start;
  if (const std::string e = mo.check(); !e.empty()) throw py::value_error(in_python_words(e));

  // The inversion's inputs, checked before any work, as `regolith telemetry --invert` checks
  // them (the composition and its check() are the command's).
  compose::TelemetryInversionInput inv;
  if (invert) {
    if (!solve_for) throw py::value_error("solve_for is required with invert=True: friction_angle or bulk_density");
    inv.target = choice<inversion::Target>("solve_for", *solve_for,
                                           {{"friction_angle", inversion::Target::friction_angle},
                                            {"bulk_density", inversion::Target::bulk_density}});
    const bool phi_free = inv.target == inversion::Target::friction_angle;
    const std::optional<double>& fixed = phi_free ? bulk_density : friction_angle;
    const std::optional<double>& fixed_sigma = phi_free ? bulk_density_sigma : friction_angle_sigma;
    const std::string free_name = phi_free ? "friction_angle" : "bulk_density";
    const std::string fixed_name = phi_free ? "bulk_density" : "friction_angle";
    if ((phi_free ? friction_angle : bulk_density) || (phi_free ? friction_angle_sigma : bulk_density_sigma))
      throw py::value_error(free_name + " cannot be given with solve_for=" + free_name + ": it is the unknown");
    if (!fixed) throw py::value_error(fixed_name + " is required with solve_for=" + free_name);
    if (!mass) throw py::value_error("mass is required with invert=True (kg)");
    inv.property = *fixed;
    inv.property_sigma = fixed_sigma.value_or(0.0);
    inv.projectile.mass_kg = *mass;
    inv.projectile.diameter_m = diameter;
    inv.gravity_mps2 = gravity;
    inv.use_duration = !no_duration;
    inv.model_sigma_rel = model_sigma.value_or(0.0);
    if (const std::string e = inv.check(); !e.empty()) throw py::value_error(in_python_words(e));
  } else if (solve_for || mass || bulk_density || bulk_density_sigma || friction_angle ||
             friction_angle_sigma || no_duration || model_sigma) {
    throw py::value_error("solve_for, mass, the known property, no_duration and model_sigma need invert=True");
  }

  telemetry::Measurement m;
  try {
    const telemetry::Trace tr = telemetry::trace_from_samples(time, axes, ro, "the samples");
    telemetry::check_unit_slips(tr, ro, gravity, diameter);
    py::gil_scoped_release unlocked;
    m = telemetry::measure(tr, mo);
  } catch (const telemetry::TraceError& e) {
    throw py::value_error(in_python_words(e.what()));
  }
  std::optional<inversion::SitePosterior> post;
  if (invert) {
    try {
      py::gil_scoped_release unlocked;
      post = compose::telemetry_posterior(m, inv);
    } catch (const util::InputError& e) {
      throw py::value_error(in_python_words(e.what()));
    }
  }
  py::dict r;
  for (const auto& o : telemetry::observables(m)) {
    r[o.key] = number_or_none(o.value);
    r[py::str(std::string(o.key) + "_sigma")] = number_or_none(o.sigma);
  }
  r["flags"] = m.caveats.flag_names();
  py::dict method;
  for (const auto& [key, sentence] : telemetry::method_sentences(m)) method[key] = sentence;
  r["method"] = method;
  r["froude"] = m.v_c_mps / std::sqrt(gravity * diameter);
  r["t_arrest"] = number_or_none(m.t_arrest_s);
  r["t_arrest_sigma"] = number_or_none(m.t_arrest_sigma_s);
  // As the JSON: nested lists (rows and columns z_stop, t_stop, v_c), and a list of dicts.
  auto finite_or_none = [](double x) { return std::isfinite(x) ? py::cast(x) : py::none(); };
  py::list covariance;
  for (const auto& row : m.covariance) {
    py::list l;
    for (double c : row) l.append(finite_or_none(c));
    covariance.append(l);
  }
  r["covariance"] = covariance;
  py::list uniform;
  for (const auto& u : m.uniform_timing) {
    py::dict d;
    d["what"] = u.what;
    d["half_width_s"] = finite_or_none(u.half_width_s);
    for (int k = 0; k < 3; ++k) d[telemetry::kErrorKeys[k]] = finite_or_none(u.coefficients[k]);
    uniform.append(d);
  }
  r["uniform_timing"] = uniform;
  r["sample_rate_hz"] = m.sample_rate_hz;
  r["cutoff_hz"] = m.cutoff_hz;
  r["noise_mps2"] = m.noise_mps2;
  r["bias_mps2"] = m.bias_mps2;
  r["messages"] = m.caveats.messages();
  r["warnings"] = m.caveats.warnings;
  // The measured history (what --output writes): time, filtered acceleration, v and z.
  r["trace"] = py::dict("t"_a = array_of(m.t_s), "a"_a = array_of(m.a_mps2),
                        "v"_a = array_of(m.v_mps), "z"_a = array_of(m.z_m));
  if (post) r["inversion"] = invert_result(*post);
  return r;
}

}  // namespace

void add_telemetry(py::module_& m) {
  py::module_ t = m.def_submodule("telemetry", "Accelerometer traces measured as `regolith telemetry` measures them.");
  t.def("measure", &measure, "t"_a, "a"_a = py::none(), py::kw_only(), "ax"_a = py::none(),
        "ay"_a = py::none(), "az"_a = py::none(), "axis"_a = py::none(), "signal"_a,
        "positive"_a, "time_unit"_a = "s", "accel_unit"_a = "m/s2", "gravity"_a, "diameter"_a,
        "velocity"_a = py::none(), "velocity_sigma"_a = py::none(),
        "released_at_start"_a = false, "impact_time"_a = py::none(),
        "cutoff_tstar"_a = py::none(), "filter"_a = true, "vstar_threshold"_a = py::none(),
        "invert"_a = false, "solve_for"_a = py::none(), "mass"_a = py::none(),
        "bulk_density"_a = py::none(), "bulk_density_sigma"_a = py::none(),
        "friction_angle"_a = py::none(), "friction_angle_sigma"_a = py::none(),
        "no_duration"_a = false, "model_sigma"_a = py::none(),
        R"doc(The impact measured from an accelerometer trace, as `regolith telemetry` measures a
foreign CSV of the same samples (Sunday et al. 2022, Appendix B; docs/telemetry.md).

t: sample times (time_unit "s" or "ms"), strictly increasing. a: the vertical axis; or ax, ay,
az with axis="x", "y", "z" or "norm". Units accel_unit "m/s2" or "g"; signal "kinematic"
(d2z/dt2) or "specific_force" (what an accelerometer reads); positive "down" or "up" (where the
axis' positive sign points). gravity [m/s^2] and diameter [m] set the scaled time sqrt(D/g).
velocity [m/s] (with velocity_sigma) or released_at_start=True gives the impact speed; else it
is integrated from the trace. impact_time [s] instead of the detected onset; cutoff_tstar
(default 50.49 / t*) or filter=False; vstar_threshold (default 1e-2).

invert=True also inverts the measurement, as `regolith telemetry --invert` does: the depth,
duration and speed with the covariance of their errors into the joint likelihood (the speed's
error counted once, the depth-speed correlation kept: docs/telemetry.md, "Inversion"), which
inverting the returned numbers by hand with regolith.invert would not do. It needs solve_for
("friction_angle" or "bulk_density"), mass [kg] and the known property (bulk_density [kg/m^3] or
friction_angle [deg], with its _sigma); no_duration=True leaves the duration out; model_sigma
(relative, default 0) adds the model's own error (on a grainy bed 0.06 with no_duration=True,
0.085 with the duration: docs/telemetry.md). The posterior is result["inversion"], keyed
as regolith.invert returns it.

Returns a dict keyed as `regolith telemetry --format json`: v_c, a_peak, z_stop, t_stop,
t_impact, each with its _sigma (None where the trace does not reach it, e.g. truncated),
flags, messages, warnings, method, froude, t_arrest, covariance (the errors' covariance, nested
lists, rows and columns z_stop, t_stop, v_c, SI units), uniform_timing (dicts of what,
half_width_s [s] and the coefficients z_stop [m/s], t_stop [s/s], v_c [m/s^2] of each timing's
uniform error), sample_rate_hz, cutoff_hz, noise_mps2, bias_mps2, and trace (arrays t, a
filtered, v, z). Bad input raises ValueError with the CLI's
message, naming the keyword.)doc");
}

}  // namespace regolith::python
