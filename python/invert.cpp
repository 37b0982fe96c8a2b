// regolith.invert: the CLI's invert from keywords. The keywords are read by the same
// inversion::read_site / read_impact as `regolith invert`'s flags (each number passed as its
// shortest round-trip text, so that it reads back to the same double) and solved by the same
// inversion::solve, so that a notebook and a shell script get the same intervals and flags.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "module.h"
#include "regolith/inversion/inputs.h"
#include "regolith/inversion/solve.h"
#include "regolith/util/errors.h"

namespace py = pybind11;
using namespace pybind11::literals;

namespace regolith::python {
namespace {

std::string underscored(std::string s) {
  for (char& c : s)
    if (c == '-') c = '_';
  return s;
}
std::string dashed(std::string s) {
  for (char& c : s)
    if (c == '_') c = '-';
  return s;
}

const inversion::InputKey* input_key(const std::string& keyword) {
  for (const auto& k : inversion::invert_input_keys())
    if (underscored(k.key) == keyword) return &k;
  return nullptr;
}

// A keyword's value as the text a flag would carry: a number in round-trip form (17
// significant digits read back to the same double), a (lo, hi) pair as "lo:hi", a string as is
// (solve_for's "friction_angle" as "friction-angle").
std::string text_of(const std::string& keyword, const py::handle& v) {
  // Anything Python reads as a float (int, float, a NumPy scalar or 0-d array); not a bool.
  auto number = [&](const py::handle& x) {
    auto refuse = [&] {
      return py::value_error(keyword + " must be a number, not " +
                             std::string(py::str(py::type::of(x).attr("__name__"))));
    };
    if (py::isinstance<py::bool_>(x) || py::isinstance<py::str>(x)) throw refuse();
    double d = 0.0;
    try {
      d = py::float_(py::reinterpret_borrow<py::object>(x)).cast<double>();
    } catch (const py::error_already_set&) {
      throw refuse();
    }
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", d);
    return std::string(buf);
  };
  if (py::isinstance<py::str>(v)) return dashed(v.cast<std::string>());
  if (keyword.size() > 6 && keyword.compare(keyword.size() - 6, 6, "_range") == 0) {
    if (!py::isinstance<py::sequence>(v) || py::len(v) != 2)
      throw py::value_error(keyword + " must be a pair (lo, hi)");
    const py::sequence s = py::reinterpret_borrow<py::sequence>(v);
    return number(s[0]) + ":" + number(s[1]);
  }
  return number(v);
}

// Keyword texts by dashed key; impact keywords may also be given per impact.
using Texts = std::vector<std::pair<std::string, std::string>>;

Texts texts_of(const py::dict& kw, bool impact_only) {
  Texts out;
  for (const auto& [k, v] : kw) {
    const std::string keyword = k.cast<std::string>();
    if (v.is_none()) continue;
    const inversion::InputKey* key = input_key(keyword);
    if (!key)
      throw py::value_error(keyword + "= is not an input of regolith.invert (see "
                            "help(regolith.invert))");
    if (impact_only && key->site_level)
      throw py::value_error(keyword + "= is shared by every impact of a site: give it to "
                            "regolith.invert, not in impacts");
    out.push_back({key->key, text_of(keyword, v)});
  }
  return out;
}

std::optional<std::string> find(const Texts& t, const std::string& key) {
  for (const auto& [k, v] : t)
    if (k == key) return v;
  return std::nullopt;
}

inversion::FieldSource source_of(const Texts& own, const Texts* shared) {
  inversion::FieldSource s;
  s.get = [&own, shared](const std::string& key) -> std::optional<std::string> {
    if (auto v = find(own, key)) return v;
    if (shared) return find(*shared, key);
    return std::nullopt;
  };
  s.name = [](const std::string& key) { return underscored(key); };
  return s;
}

py::tuple pair(double a, double b) { return py::make_tuple(a, b); }


py::dict invert(const std::string& method, std::uint64_t seed, int curve_points, int threads,
                const std::optional<std::vector<py::dict>>& impacts, const py::kwargs& kw) {
  const std::optional<inversion::Method> m = inversion::method_named(method);
  if (!m) throw py::value_error("method = " + method + " is not accepted: use grid, mcmc or lsq");
  if (curve_points < 0 || curve_points > 100000)
    throw py::value_error("curve_points = " + std::to_string(curve_points) +
                          " is out of range: must lie in [0, 100000]");
  if (threads < 0 || threads > 256)
    throw py::value_error("threads = " + std::to_string(threads) +
                          " is out of range: must lie in [0, 256] (0: the machine's cores)");
  const Texts shared = texts_of(kw, false);
  std::vector<Texts> own;
  if (impacts) {
    if (impacts->empty()) throw py::value_error("impacts is empty: give one dict per impact");
    for (const auto& d : *impacts) own.push_back(texts_of(d, true));
  } else {
    own.emplace_back();
  }
  inversion::SolveOptions opt;
  opt.method = *m;
  opt.seed = seed;
  opt.grid.grid.curve_points = curve_points;
  opt.grid.threads =
      threads > 0 ? threads : static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 64u));
  inversion::SitePosterior post;
  inversion::McmcPosterior chain;
  try {
    inversion::SiteProblem site = inversion::read_site(source_of(shared, nullptr));
    for (std::size_t i = 0; i < own.size(); ++i)
      site.impacts.push_back(inversion::read_impact(source_of(own[i], &shared),
                                                    impacts ? "impact " + std::to_string(i + 1)
                                                            : "the impact",
                                                    site.gravity_mps2.value));
    py::gil_scoped_release unlocked;
    post = inversion::solve(site, opt, &chain);
  } catch (const util::InputError& e) {
    throw py::value_error(e.what());
  } catch (const inversion::NoPosterior& e) {
    throw py::value_error(e.what());
  } catch (const inversion::GridTooLarge& e) {
    throw py::value_error(std::string("method grid: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  } catch (const inversion::ArithmeticBreakdown& e) {
    throw py::value_error(std::string("the model's arithmetic breaks down at these inputs: ") + e.what());
  }
  return invert_result(post, *m == inversion::Method::mcmc ? &chain : nullptr);
}

}  // namespace

// The result, keyed as `regolith invert --format json` (each parameter's keys prefixed with its
// name when both are free), with the density curve as arrays and the sampler's samples.
py::dict invert_result(const inversion::SitePosterior& post, const inversion::McmcPosterior* chain) {
  py::dict r;
  const bool two = post.parameters.size() == 2;
  r["solve_for"] = inversion::free_set_name(post.solve_for);
  for (const auto& ps : post.parameters) {
    const std::string pre = two ? ps.name + "_" : "";
    r[py::str(pre + "unit")] = ps.unit;
    r[py::str(pre + "median")] = ps.median;
    r[py::str(pre + "map")] = ps.map;
    r[py::str(pre + "ci68")] = pair(ps.ci68_lo, ps.ci68_hi);
    r[py::str(pre + "ci95")] = pair(ps.ci95_lo, ps.ci95_hi);
    r[py::str(pre + "prior")] = pair(ps.prior.lo, ps.prior.hi);
  }
  r["method"] = post.method;
  r["nuisance"] = post.nuisance;
  r["flags"] = post.caveats.flag_names();
  r["messages"] = post.caveats.messages();
  r["min_chi2"] = post.min_chi2 ? py::cast(*post.min_chi2) : py::none();
  r["chi2_dof"] = post.chi2_dof;
  for (const auto& d : post.diagnostics) {
    if (d.count && std::isfinite(d.value)) r[py::str(d.name)] = static_cast<long long>(d.value);
    else r[py::str(d.name)] = d.value;
  }
  r["evaluations"] = post.evaluations;
  if (!post.curve.empty()) {
    const std::size_t n = post.curve.size();
    py::array_t<double> x(n), density(n), cdf(n);
    for (std::size_t i = 0; i < n; ++i) {
      x.mutable_at(i) = post.curve[i].x;
      density.mutable_at(i) = post.curve[i].density;
      cdf.mutable_at(i) = post.curve[i].cdf;
    }
    r["curve"] = py::dict("x"_a = x, "density"_a = density, "cdf"_a = cdf);
  }
  if (chain && !chain->chain.samples.empty()) {
    const std::size_t d = static_cast<std::size_t>(chain->chain.dimension);
    const std::size_t n = chain->chain.samples.size() / d;
    py::array_t<double> s({n, d});
    std::copy(chain->chain.samples.begin(), chain->chain.samples.end(), s.mutable_data());
    std::vector<std::string> names;
    for (const auto& c : chain->coordinates) names.push_back(c.name);
    r["samples"] = s;
    r["sample_columns"] = names;
  }
  return r;
}

void add_invert(py::module_& m) {
  m.def("invert", &invert, py::kw_only(), "method"_a = "grid", "seed"_a = 1,
        "curve_points"_a = 0, "threads"_a = 0, "impacts"_a = py::none(),
        R"doc(The posterior of the friction angle, the bulk density or both from measured depths
(and durations), as `regolith invert` gives it: the same inputs, checks, methods and numbers.

Keywords are the CLI's flags with '_' for '-' (SI units, angles in degrees): mass [kg],
diameter [m] (or area [m^2]), projectile_density [kg/m^3], velocity [m/s] (or froude),
velocity_sigma, depth [m], depth_sigma [m], duration [s], duration_sigma [s], gravity [m/s^2],
solve_for ("friction_angle", "bulk_density" or "both"), the known bulk_density [kg/m^3] or
friction_angle [deg] with its _sigma, friction_angle_range=(lo, hi) [deg],
bulk_density_range=(lo, hi) [kg/m^3], alpha, eta, z1_ratio and every *_sigma the CLI takes.
A site: impacts=[dict(mass=..., velocity=..., depth=..., depth_sigma=...), ...], with the shared
keywords (gravity, solve_for, the known property, priors) given once, outside.

method: "grid" (default), "mcmc" (seed: the sampler's) or "lsq". curve_points: points of the
1-D grid density returned as result["curve"] (x, density, cdf arrays; 0: none). threads: the
workers of a two-parameter grid (0, the default: the machine's cores); the result is the same at
any count.

Returns a dict keyed as `regolith invert --format json`: median, map, ci68, ci95 (pairs), prior,
unit (prefixed friction_angle_ / bulk_density_ for both), method, nuisance, flags, messages,
min_chi2, evaluations and the method's diagnostics; with mcmc also samples (an array, one row a
kept sample) and sample_columns. Bad input raises ValueError with the CLI's message, naming the
keyword.

Example (the paper's 1 kg, 10 cm sphere on Phobos):
    regolith.invert(mass=1, diameter=0.1, gravity=0.006, velocity=0.1, velocity_sigma=0.005,
                    depth=0.074, depth_sigma=0.005, solve_for="friction_angle",
                    bulk_density=1400))doc");
}

}  // namespace regolith::python
