// regolith.predict: the CLI's predict on NumPy arrays. Each element goes through the same
// model::prepare_case and model::predict_prepared as `regolith predict` does, so that a notebook
// and a shell script agree to the last bit; the loop runs without the GIL on every core.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "module.h"
#include "regolith/model/predict_inputs.h"

namespace py = pybind11;
using namespace pybind11::literals;

namespace regolith::python {
namespace {

using model::PredictInput;

// The keyword arguments that are numbers, named as the CLI's batch columns, with their field.
struct NumberInput {
  const char* keyword;
  std::optional<double> PredictInput::*field;
};
const NumberInput kNumberInputs[] = {
    {"mass", &PredictInput::mass},
    {"diameter", &PredictInput::diameter},
    {"gravity", &PredictInput::gravity},
    {"velocity", &PredictInput::velocity},
    {"froude", &PredictInput::froude},
    {"friction_angle", &PredictInput::friction_angle},
    {"bulk_density", &PredictInput::bulk_density},
    {"alpha", &PredictInput::alpha},
    {"eta", &PredictInput::eta},
    {"z1_ratio", &PredictInput::z1_ratio},
    {"f0_prime", &PredictInput::f0_prime},
    {"h_prime", &PredictInput::h_prime},
    {"projectile_density", &PredictInput::projectile_density},
    {"area", &PredictInput::area}};

// Result keys, as `regolith predict --format json` writes them.
const char* const kNumberKeys[] = {"froude", "z_stop", "t_stop", "t_stop_vstar", "z_stop_over_d",
                                   "t_stop_scaled", "a_peak", "z_h", "d_eff", "rho_p"};
const char* const kOptionalKeys[] = {"fr_transition", "f_o", "h", "z_1"};
const char* const kStringKeys[] = {"regime", "method", "law", "path", "d_eff_source", "rho_p_source"};
// What the depth alone needs: no duration, peak or crossover.
const char* const kDepthOnlyKeys[] = {"z_stop", "froude", "d_eff", "rho_p", "d_eff_source",
                                      "rho_p_source", "law", "path"};

template <class Array>
bool contains(const Array& a, const std::string& k) {
  return std::find_if(std::begin(a), std::end(a), [&](const char* s) { return k == s; }) != std::end(a);
}

// A few distinct strings of a column, coded per element (regime, method, ...).
struct StringColumn {
  std::vector<std::string> names;
  std::vector<std::uint8_t> codes;
  void put(std::size_t i, const std::string& s) {
    auto it = std::find(names.begin(), names.end(), s);
    if (it == names.end()) {
      names.push_back(s);
      it = names.end() - 1;
    }
    codes[i] = static_cast<std::uint8_t>(it - names.begin());
  }
};

// What one thread computes over its contiguous range of elements.
struct Chunk {
  std::size_t begin = 0, end = 0;
  std::vector<StringColumn> strings;   // in kStringKeys order, codes indexed from begin
  std::optional<std::size_t> error_at;
  std::string error;
  bool value_error = true;             // bad input (ValueError) or numerical limit (RuntimeError)
  std::vector<std::string> warnings;   // the first distinct ones, in element order
  std::size_t warned = 0;              // elements with a warning
};

// Where the results go: the NumPy arrays' buffers, allocated before the loop for the keys
// asked for only (nullptr: not asked for).
struct Columns {
  std::vector<double*> numbers;     // kNumberKeys
  std::vector<double*> optionals;   // kOptionalKeys (value where defined, else 0)
  std::vector<bool*> masked;        // kOptionalKeys: true where the law does not define it
  std::vector<bool> strings;        // kStringKeys asked for
};

constexpr std::size_t kMaxWarnings = 3;

void add_distinct(std::vector<std::string>& to, const std::string& s) {
  if (to.size() < kMaxWarnings && std::find(to.begin(), to.end(), s) == to.end()) to.push_back(s);
}

void note_warnings(Chunk& c, const std::vector<std::string>& w) {
  if (w.empty()) return;
  ++c.warned;
  for (const auto& s : w) add_distinct(c.warnings, s);
}

// The fit path's depth alone takes whole columns (model::depth_fit_columns) when the inputs are
// exactly the fit path's and only z_stop and froude are asked for: no warning is possible then,
// and the numbers are the same doubles as case by case.
bool fit_depth_by_columns(const std::vector<std::optional<double> PredictInput::*>& fields,
                          const std::vector<std::string>& outputs, const model::PredictSetup& setup) {
  if (setup.law != "sunday2022" || setup.options.method == model::Method::ode || setup.constants ||
      outputs.empty())
    return false;
  for (const auto& o : outputs)
    if (o != "z_stop" && o != "froude") return false;
  std::optional<double> PredictInput::* const fit[] = {&PredictInput::mass, &PredictInput::diameter,
                                                      &PredictInput::gravity, &PredictInput::f0_prime,
                                                      &PredictInput::h_prime, &PredictInput::z1_ratio};
  auto given = [&](std::optional<double> PredictInput::*f) {
    return std::find(fields.begin(), fields.end(), f) != fields.end();
  };
  const bool speed = given(&PredictInput::velocity) != given(&PredictInput::froude);
  return speed && fields.size() == std::size(fit) + 1 && std::all_of(std::begin(fit), std::end(fit), given);
}

// depth_fit_columns on a chunk; false (nothing written that counts) where an input is out of
// range, for the case-by-case loop to name it.
bool run_fit_columns(Chunk& c, const std::vector<const double*>& inputs,
                     const std::vector<std::optional<double> PredictInput::*>& fields, Columns& out) {
  model::FitColumns cols;
  const std::pair<std::optional<double> PredictInput::*, const double** > to[] = {
      {&PredictInput::mass, &cols.mass},         {&PredictInput::diameter, &cols.diameter},
      {&PredictInput::gravity, &cols.gravity},   {&PredictInput::velocity, &cols.velocity},
      {&PredictInput::froude, &cols.froude},     {&PredictInput::f0_prime, &cols.f0_prime},
      {&PredictInput::h_prime, &cols.h_prime},   {&PredictInput::z1_ratio, &cols.z1_ratio}};
  for (std::size_t k = 0; k < fields.size(); ++k)
    for (const auto& [field, column] : to)
      if (fields[k] == field) *column = inputs[k] + c.begin;
  double* froude = out.numbers[0] ? out.numbers[0] + c.begin : nullptr;   // kNumberKeys[0]
  const std::size_t n = c.end - c.begin;
  const std::unique_ptr<unsigned char[]> beyond(new unsigned char[n]);   // every one written
  if (!model::depth_fit_columns(cols, n, out.numbers[1] + c.begin, froude, beyond.get())) return false;
  // The calibration warnings predict gives (these cases have no others), built for the first
  // distinct ones only: the rest are counted.
  std::size_t i = 0;
  for (; i < n && c.warnings.size() < kMaxWarnings; ++i) {
    if (!beyond[i]) continue;
    model::Projectile p;
    p.mass_kg = cols.mass[i];
    p.diameter_m = cols.diameter[i];
    const double fr = cols.froude ? cols.froude[i]
                                  : model::froude_number(cols.velocity[i], cols.gravity[i], p.diameter_m);
    note_warnings(c, model::calibration_warnings(p, std::nullopt, fr));
  }
  for (; i < n; ++i) c.warned += beyond[i];   // what note_warnings would do: count them
  return true;
}

void run_chunk(Chunk& c, const std::vector<const double*>& inputs,
               const std::vector<std::optional<double> PredictInput::*>& fields,
               const model::PredictSetup& setup, bool depth_only, bool by_columns, Columns& out) {
  if (by_columns && run_fit_columns(c, inputs, fields, out)) return;
  const model::FieldNamer name{nullptr, 0, false};   // friction_angle, as the keyword
  const std::size_t n = c.end - c.begin;
  c.strings.assign(std::size(kStringKeys), StringColumn{});
  for (std::size_t k = 0; k < c.strings.size(); ++k)
    if (out.strings[k]) c.strings[k].codes.resize(n);
  for (std::size_t i = c.begin; i < c.end; ++i) {
    PredictInput in;
    for (std::size_t k = 0; k < inputs.size(); ++k) in.*fields[k] = inputs[k][i];
    try {
      const model::PreparedCase pc = model::prepare_case(in, setup, name);
      model::Prediction p;
      if (depth_only) {
        p.froude = pc.froude;
        p.z_stop_m = model::depth_prepared(pc, setup);
        p.law = setup.law;
        p.path = pc.path;
        // As predict_prepared's: the inputs' warnings, then the calibration's.
        std::vector<std::string> w = pc.warnings;
        for (auto& s : model::calibration_warnings(pc.context.projectile, pc.context.material, pc.froude))
          w.push_back(std::move(s));
        note_warnings(c, w);
      } else {
        p = model::predict_prepared(pc, setup);
        note_warnings(c, p.caveats.warnings);
      }
      const double nums[] = {p.froude, p.z_stop_m, p.t_stop_s, p.t_stop_vstar_s, p.z_stop_over_d,
                             p.t_stop_scaled, p.a_peak_mps2, p.z_h_m, pc.derived.diameter_m,
                             pc.derived.projectile_density_kgpm3};
      for (std::size_t k = 0; k < std::size(nums); ++k)
        if (out.numbers[k]) out.numbers[k][i] = nums[k];
      const std::optional<double>* opts[] = {&p.fr_transition, &p.f_o_N, &p.h_kgpm, &p.z_1_m};
      for (std::size_t k = 0; k < std::size(opts); ++k)
        if (out.optionals[k]) {
          out.masked[k][i] = !opts[k]->has_value();
          out.optionals[k][i] = opts[k]->value_or(0.0);
        }
      const std::string regime = model::regime_name(p.regime);
      const std::string* strs[] = {&regime, &p.method, &p.law, &p.path};
      for (std::size_t k = 0; k < 4; ++k)
        if (out.strings[k]) c.strings[k].put(i - c.begin, *strs[k]);
      if (out.strings[4]) c.strings[4].put(i - c.begin, pc.derived.diameter_derived ? "derived" : "given");
      if (out.strings[5]) c.strings[5].put(i - c.begin, pc.derived.density_derived ? "derived" : "given");
    } catch (const util::InputError& e) {
      c.error_at = i;
      c.error = e.what();
      return;
    } catch (const model::NumericalLimit& e) {
      c.error_at = i;
      c.error = e.what();
      c.value_error = false;
      return;
    }
  }
}

model::Method method_of(const std::string& m) {
  if (m == "auto") return model::Method::automatic;
  if (m == "closed") return model::Method::closed;
  if (m == "ode") return model::Method::ode;
  throw py::value_error("method = " + m + " is not accepted: use auto, closed or ode");
}

py::dict predict(const py::kwargs& kw) {
  py::module_ np = py::module_::import("numpy");
  model::PredictSetup setup;
  std::vector<std::string> outputs;
  py::list given;   // the number inputs, in kNumberInputs order
  std::vector<std::optional<double> PredictInput::*> fields;
  for (const auto& [key, value] : kw) {
    const std::string k = py::str(key);
    if (k == "law") {
      setup.law = py::str(value);
    } else if (k == "law_params") {
      for (const auto& [pk, pv] : py::dict(py::reinterpret_borrow<py::object>(value)))
        setup.law_params[py::str(pk)] = py::float_(py::reinterpret_borrow<py::object>(pv));
    } else if (k == "method") {
      setup.options.method = method_of(py::str(value));
    } else if (k == "outputs") {
      if (!value.is_none())
        for (const auto& o : value) outputs.push_back(py::str(o));
    } else {
      auto it = std::find_if(std::begin(kNumberInputs), std::end(kNumberInputs),
                             [&](const NumberInput& f) { return k == f.keyword; });
      if (it == std::end(kNumberInputs))
        throw py::type_error("predict() got an unexpected keyword argument '" + k + "'");
      if (value.is_none()) continue;
      given.append(np.attr("asarray")(value, "dtype"_a = "float64"));
      fields.push_back(it->field);
    }
  }
  for (const auto& o : outputs)
    if (!contains(kNumberKeys, o) && !contains(kOptionalKeys, o) && !contains(kStringKeys, o))
      throw py::value_error("outputs: " + o + " is not a result key (see help(regolith.predict))");
  const bool depth_only =
      !outputs.empty() && std::all_of(outputs.begin(), outputs.end(),
                                      [](const std::string& o) { return contains(kDepthOnlyKeys, o); });
  const bool by_columns = fit_depth_by_columns(fields, outputs, setup);
  auto wanted = [&](const char* k) {
    return outputs.empty() || std::find(outputs.begin(), outputs.end(), k) != outputs.end();
  };

  // NumPy's broadcasting, then contiguous doubles to read without the GIL.
  py::tuple shape;
  std::vector<py::array_t<double>> arrays;
  if (given.empty()) {
    shape = py::tuple();
  } else {
    py::list b = np.attr("broadcast_arrays")(*given);
    shape = b[0].attr("shape");   // before ascontiguousarray, which makes a 0-d array 1-d
    for (auto a : b) arrays.push_back(np.attr("ascontiguousarray")(a, "dtype"_a = "float64"));
  }
  std::size_t n = 1;
  for (auto s : shape) n *= s.cast<std::size_t>();
  std::vector<const double*> inputs;
  for (const auto& a : arrays) inputs.push_back(a.data());

  py::dict result;
  Columns out;
  std::vector<py::array_t<double>> number_arrays, optional_arrays;
  std::vector<py::array_t<bool>> mask_arrays;
  for (const char* k : kNumberKeys) {
    number_arrays.emplace_back(wanted(k) ? n : 0);
    out.numbers.push_back(wanted(k) ? number_arrays.back().mutable_data() : nullptr);
  }
  for (const char* k : kOptionalKeys) {
    const bool w = wanted(k) && !depth_only;
    optional_arrays.emplace_back(w ? n : 0);
    mask_arrays.emplace_back(w ? n : 0);
    out.optionals.push_back(w ? optional_arrays.back().mutable_data() : nullptr);
    out.masked.push_back(w ? mask_arrays.back().mutable_data() : nullptr);
  }
  for (std::size_t k = 0; k < std::size(kStringKeys); ++k)
    out.strings.push_back(wanted(kStringKeys[k]) && !(depth_only && k < 2));
  // Contiguous chunks, one a thread: each element is computed alone, so the results do not
  // depend on the number of threads.
  const std::size_t min_chunk = 4096;
  const std::size_t threads = std::max<std::size_t>(
      1, std::min<std::size_t>(std::thread::hardware_concurrency(), (n + min_chunk - 1) / min_chunk));
  std::vector<Chunk> chunks(threads);
  for (std::size_t t = 0; t < threads; ++t) {
    chunks[t].begin = n * t / threads;
    chunks[t].end = n * (t + 1) / threads;
  }
  {
    py::gil_scoped_release release;
    std::vector<std::thread> pool;
    for (std::size_t t = 1; t < threads; ++t)
      pool.emplace_back([&, t] { run_chunk(chunks[t], inputs, fields, setup, depth_only, by_columns, out); });
    run_chunk(chunks[0], inputs, fields, setup, depth_only, by_columns, out);
    for (auto& th : pool) th.join();
  }
  for (const auto& c : chunks)   // the first bad element, whatever the threads
    if (c.error_at) {
      const std::string where =
          n > 1 ? " (element " + std::to_string(*c.error_at) + " of the broadcast inputs)" : "";
      if (c.value_error) throw py::value_error(c.error + where);
      throw std::runtime_error(c.error + where);
    }

  for (std::size_t k = 0; k < std::size(kNumberKeys); ++k)
    if (out.numbers[k]) result[kNumberKeys[k]] = number_arrays[k].attr("reshape")(shape);
  for (std::size_t k = 0; k < std::size(kOptionalKeys); ++k)
    if (out.optionals[k])
      result[kOptionalKeys[k]] = np.attr("ma").attr("masked_array")(
          optional_arrays[k].attr("reshape")(shape), "mask"_a = mask_arrays[k].attr("reshape")(shape));
  for (std::size_t k = 0; k < std::size(kStringKeys); ++k) {
    if (!out.strings[k]) continue;
    // One table of names for all chunks; each element's code into it.
    std::vector<std::string> names;
    py::array_t<std::uint16_t> codes(n);
    for (const auto& c : chunks) {
      const StringColumn& col = c.strings[k];
      std::vector<std::uint16_t> remap;
      for (const auto& s : col.names) {
        auto it = std::find(names.begin(), names.end(), s);
        if (it == names.end()) it = names.insert(names.end(), s);
        remap.push_back(static_cast<std::uint16_t>(it - names.begin()));
      }
      for (std::size_t i = c.begin; i < c.end; ++i)
        codes.mutable_data()[i] = remap[col.codes[i - c.begin]];
    }
    py::object table = np.attr("array")(names, "dtype"_a = "str");
    result[kStringKeys[k]] = table.attr("__getitem__")(codes).attr("reshape")(shape);
  }

  // The first distinct warnings in element order, whatever the chunks.
  std::vector<std::string> warnings;
  std::size_t warned = 0;
  for (const auto& c : chunks) {
    warned += c.warned;
    for (const auto& w : c.warnings) add_distinct(warnings, w);
  }
  py::object warn = py::module_::import("warnings").attr("warn");
  for (const auto& w : warnings)
    warn(w + (n > 1 ? " (" + std::to_string(warned) + " of " + std::to_string(n) + " elements warned)" : ""),
         py::module_::import("builtins").attr("UserWarning"), 2);
  return result;
}

const char* const kPredictDoc = R"(predict(*, mass, diameter=None, gravity, velocity=None, froude=None,
        friction_angle=None, bulk_density=None, alpha=None, eta=None, z1_ratio=None,
        f0_prime=None, h_prime=None, projectile_density=None, area=None,
        law="sunday2022", law_params=None, method="auto", outputs=None)

Forward prediction of slow impacts, element by element over NumPy arrays (the inputs
broadcast like NumPy's arithmetic), by the same code as `regolith predict`.

Inputs (SI units; numbers or arrays):
  mass [kg], diameter [m] (or area [m^2]: the effective diameter 2 sqrt(A/pi)),
  gravity [m/s^2], velocity [m/s] at first contact or froude = v / sqrt(g D),
  physical path: friction_angle [deg] and bulk_density [kg/m^3], optionally alpha, eta,
  z1_ratio (default 19.6, 3.7, 0.4); fit path: f0_prime [kg], h_prime [kg], z1_ratio;
  projectile_density [kg/m^3] (default m / (pi D^3 / 6));
  law: "sunday2022" or a Table 1 law with its constants in law_params (dict, SI);
  method: "auto", "closed" or "ode".
  outputs: the result keys wanted (default all). Keys among z_stop, froude, d_eff, rho_p,
  d_eff_source, rho_p_source, law, path alone take the closed form of the depth only.

Returns a dict of arrays of the broadcast shape, keyed as the CLI's JSON:
  froude, z_stop [m], t_stop [s] (to v = 0), t_stop_vstar [s] (to v* < 1e-2),
  z_stop_over_d, t_stop_scaled (t_stop / sqrt(D/g)), a_peak [m/s^2], z_h [m],
  d_eff [m], rho_p [kg/m^3]; fr_transition, f_o [N], h [kg/m], z_1 [m] as masked
  arrays (masked where the law does not define them: the CLI's null); regime, method,
  law, path, d_eff_source, rho_p_source as string arrays.
Unbounded quantities (no arrest) are inf. A bad input raises ValueError naming the
keyword, its value and the accepted range (and the element, for arrays); a case the
ODE cannot finish raises RuntimeError. Warnings (inputs unused by the law, outside
the calibrated range) are issued as UserWarning: the first three distinct ones.
The loop releases the GIL and runs on every core; results do not depend on the
number of threads.)";

}  // namespace

void add_predict(py::module_& m) {
  using namespace pybind11::literals;
  m.def("predict", &predict, kPredictDoc);
}

}  // namespace regolith::python
