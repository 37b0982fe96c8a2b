#include "regolith/inversion/forecast.h"

#include <boost/math/tools/roots.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <thread>

#include "regolith/inversion/posterior_1d.h"
#include "regolith/model/eq12_closed_form.h"
#include "regolith/model/eq12_duration.h"

namespace regolith::inversion {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kLn2 = 0.69314718055994531;
// Rows of the two-parameter grid, and cells per row.
constexpr int kCells2d = 40;
// Speed nodes of the two-parameter grid when the speed is uncertain.
constexpr int kSpeedNodes2d = 7;
// Panel tolerance of the one-parameter draws: the full inversion's 1e-7 refines the tails for
// quantiles to 1e-9 of the prior, which a forecast's spread over draws does not need.
constexpr double kForecastPanelTolerance = 1e-5;

struct Reading {
  bool arrest = false;
  double depth_m = 0.0, duration_s = 0.0;
};

// The forward model straight from the model layer, as coverage.cpp does: the simulated reading
// does not come from the inversion's own likelihood.
Reading observe(const ForecastSetting& s, double phi_deg, double rho, double speed_mps,
                bool with_duration) {
  model::Material m;
  m.friction_angle_rad = phi_deg * kPi / 180.0;
  m.bulk_density_kgpm3 = rho;
  const auto d = model::physical_drag(s.projectile, m, s.gravity_mps2, s.constants);
  const auto sc = model::scaled(d);
  const double fr = speed_mps / std::sqrt(d.gravity_mps2 * d.diameter_m);
  const double z = model::depth_scaled(sc, fr);
  if (!std::isfinite(z)) return {};
  Reading r{true, z * d.diameter_m, 0.0};
  if (with_duration)
    r.duration_s = model::duration_vstar_scaled(sc, fr) * std::sqrt(d.diameter_m / d.gravity_mps2);
  return r;
}

struct Draw {
  double phi_deg = 0.0, rho_kgpm3 = 0.0, speed_mps = 0.0;
  bool arrest = false;
  Observation obs;
};

// Gaussian draw truncated to [lo, hi] by rejection (the priors' truncations are mild: the
// physical range lies many sigmas wide of the value for every accepted input).
double truncated_normal(std::mt19937_64& rng, const Measured& m, double lo, double hi) {
  std::normal_distribution<double> n(0.0, 1.0);
  for (;;) {
    const double x = m.value + m.sigma * n(rng);
    if (x >= lo && x <= hi) return x;
  }
}

bool phi_free(FreeSet f) { return f != FreeSet::bulk_density; }
bool rho_free(FreeSet f) { return f != FreeSet::friction_angle; }

std::vector<Draw> make_draws(const ForecastSetting& s, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const bool dur = s.duration_sigma.has_value();
  std::vector<Draw> out(n);
  for (Draw& d : out) {
    d.phi_deg = phi_free(s.solve_for)
                    ? std::uniform_real_distribution<double>(s.friction_angle_range.lo,
                                                             s.friction_angle_range.hi)(rng)
                    : truncated_normal(rng, s.friction_angle_deg, 1e-9, 90.0 - 1e-9);
    d.rho_kgpm3 = rho_free(s.solve_for)
                      ? std::uniform_real_distribution<double>(s.bulk_density_range.lo,
                                                               s.bulk_density_range.hi)(rng)
                      : truncated_normal(rng, s.bulk_density_kgpm3, 1e-9, kInf);
    d.speed_mps = truncated_normal(rng, s.speed_mps, 0.0, kInf);
    const Reading r = observe(s, d.phi_deg, d.rho_kgpm3, d.speed_mps, dur);
    // The noise is drawn whatever the outcome, so that one draw's outcome does not shift the
    // random numbers of the next.
    const double nz = normal(rng), nt = normal(rng);
    d.arrest = r.arrest;
    if (!r.arrest) continue;
    d.obs.depth_sigma_m = s.depth_sigma.of(r.depth_m);
    d.obs.depth_m = r.depth_m + d.obs.depth_sigma_m * nz;
    if (dur) {
      d.obs.duration_sigma_s = s.duration_sigma->of(r.duration_s);
      d.obs.duration_s = r.duration_s + *d.obs.duration_sigma_s * nt;
    }
  }
  return out;
}

Problem one_parameter_problem(const ForecastSetting& s, const Observation& obs, double froude) {
  Problem p;
  const bool phi = s.solve_for == FreeSet::friction_angle;
  p.target = phi ? Target::friction_angle : Target::bulk_density;
  p.known.projectile = s.projectile;
  p.known.gravity_mps2 = s.gravity_mps2;
  const double unit_speed = std::sqrt(s.gravity_mps2 * s.projectile.diameter_m);
  p.known.froude = froude;
  p.known.froude_sigma = s.speed_mps.sigma / unit_speed;
  const Measured& known = phi ? s.bulk_density_kgpm3 : s.friction_angle_deg;
  p.known.property = known.value;
  p.known.property_sigma = known.sigma;
  p.known.constants = s.constants;
  p.obs = obs;
  p.prior = phi ? s.friction_angle_range : s.bulk_density_range;
  return p;
}

GridOptions forecast_grid_options() {
  GridOptions g;
  g.curve_points = 0;
  g.panel_tolerance = kForecastPanelTolerance;
  return g;
}

// One draw's result, whichever method made it.
struct Outcome {
  bool used = false, no_posterior = false;
  std::vector<Summary> summaries;   // one per free parameter
  double kl_nats = 0.0;
  bool no_arrest_region = false, degenerate = false, outside = false, at_bound = false;
};

Outcome invert_one(const ForecastSetting& s, const Draw& d) {
  Outcome o;
  const Problem p = one_parameter_problem(
      s, d.obs, s.speed_mps.value / std::sqrt(s.gravity_mps2 * s.projectile.diameter_m));
  Posterior post;
  try {
    post = grid_posterior(p, forecast_grid_options());
  } catch (const NoPosterior&) {
    o.no_posterior = true;
    return o;
  }
  o.used = true;
  o.summaries.push_back(post);
  o.kl_nats = std::log(p.prior.hi - p.prior.lo) - post.entropy_nats;
  o.no_arrest_region = post.caveats.has(util::Flag::no_arrest_region);
  o.outside = post.caveats.has(util::Flag::observation_outside_model_range);
  o.at_bound = post.caveats.has(util::Flag::at_prior_bound);
  return o;
}

// Quantile `prob` of a marginal given as masses on equal cells of [a, b], the CDF linear within
// a cell.
double cell_quantile(const std::vector<double>& mass, double a, double b, double prob) {
  const int n = static_cast<int>(mass.size());
  const double h = (b - a) / n;
  double cum = 0.0;
  for (int i = 0; i < n; ++i) {
    if (cum + mass[i] >= prob && mass[i] > 0.0) return a + h * (i + (prob - cum) / mass[i]);
    cum += mass[i];
  }
  return b;
}

// Both parameters (docs/forecast.md, "How each draw is inverted"): rows of fixed friction
// angle, each with cells laid over the bulk densities where that row's conditional posterior
// lies. A measured depth confines the pair to a thin curve; a tensor grid of the prior box would
// need thousands of cells a side to resolve it, but along each row the curve is one point, which
// a root of the depth finds.
class Grid2d {
 public:
  Grid2d(const ForecastSetting& s, const Draw& d) : s_(s), obs_(d.obs) {
    if (s.speed_mps.sigma > 0.0) {
      gauss_hermite(kSpeedNodes2d, nodes_, weights_);
    } else {
      nodes_ = {0.0};
      weights_ = {std::sqrt(kPi)};
    }
  }

  Outcome run() const {
    Outcome o;
    const Prior px = s_.friction_angle_range, py = s_.bulk_density_range;
    const int n = kCells2d;
    double a = px.lo, b = px.hi;
    std::vector<Row> rows;
    // Rows over the angles, then again over the rows that hold the mass (log mass within 23 of
    // the largest, e^-23 = 1e-10, one row wider each side) while that is under a third of them.
    for (int stage = 0; stage < 4; ++stage) {
      rows.clear();
      for (int i = 0; i < n; ++i) rows.push_back(row(a + (b - a) * (i + 0.5) / n, py.lo, py.hi));
      double top = -kInf;
      for (const Row& r : rows) top = std::max(top, r.log_mass);
      if (top == -kInf) {
        o.no_posterior = true;
        return o;
      }
      int i0 = n, i1 = -1;
      for (int i = 0; i < n; ++i)
        if (rows[i].log_mass > top - 23.0) i0 = std::min(i0, i), i1 = std::max(i1, i);
      if (i1 - i0 + 1 >= n / 3 || stage == 3) break;
      const double h = (b - a) / n;
      const double na = a + std::max(0, i0 - 1) * h, nb = a + std::min(n, i1 + 2) * h;
      a = na;
      b = nb;
    }
    // Masses of the cells; the angle's marginal by row; the density's on a common set of bins
    // over the densities the rows' cells span.
    double top = -kInf;
    for (const Row& r : rows) top = std::max(top, r.lmax);
    const double h_phi = (b - a) / n;
    double Z = 0.0, y_lo = py.hi, y_hi = py.lo;
    std::vector<double> mx(n, 0.0);
    for (int i = 0; i < n; ++i) {
      const Row& r = rows[i];
      const double h = (r.hi - r.lo) / n;
      for (int j = 0; j < n; ++j) {
        const double m = std::exp(r.L[j] - top) * h;
        mx[i] += m;
        Z += m;
      }
      if (mx[i] > 0.0) y_lo = std::min(y_lo, r.lo), y_hi = std::max(y_hi, r.hi);
    }
    constexpr int kBins = 400;
    std::vector<double> my(kBins, 0.0);
    const double prior_area = (px.hi - px.lo) * (py.hi - py.lo);
    const double hb = (y_hi - y_lo) / kBins;
    double kl = 0.0;
    for (int i = 0; i < n; ++i) {
      const Row& r = rows[i];
      const double h = (r.hi - r.lo) / n;
      for (int j = 0; j < n; ++j) {
        const double p = std::exp(r.L[j] - top) * h / Z;
        if (!(p > 0.0)) continue;
        kl += p * std::log(p * prior_area / (h_phi * h));
        // The cell's mass spread over the bins it overlaps.
        const double c0 = r.lo + j * h, c1 = c0 + h;
        const int b0 = std::clamp(static_cast<int>((c0 - y_lo) / hb), 0, kBins - 1);
        const int b1 = std::clamp(static_cast<int>((c1 - y_lo) / hb), 0, kBins - 1);
        for (int k = b0; k <= b1; ++k) {
          const double lo = std::max(c0, y_lo + k * hb), hi = std::min(c1, y_lo + (k + 1) * hb);
          if (hi > lo) my[k] += p * (hi - lo) / h;
        }
      }
    }
    for (double& m : mx) m /= Z;
    o.used = true;
    o.kl_nats = kl;
    o.summaries.push_back(summary(mx, a, b));
    o.summaries.push_back(summary(my, y_lo, y_hi));
    // Cut by a prior bound: the marginal's edge cell at the bound above e^-2 of its peak.
    auto cut = [](const std::vector<double>& m, bool at_lo, bool at_hi) {
      const double peak = *std::max_element(m.begin(), m.end());
      return (at_lo && m.front() > std::exp(-2.0) * peak) ||
             (at_hi && m.back() > std::exp(-2.0) * peak);
    };
    o.at_bound = cut(mx, a <= px.lo, b >= px.hi) || cut(my, y_lo <= py.lo, y_hi >= py.hi);
    o.degenerate = !obs_.duration_s.has_value();
    // The depth falls with both parameters: the prior box reaches the depths between its
    // strongest and its weakest corner (nominal speed).
    const Reading weak = observe(s_, px.lo, py.lo, s_.speed_mps.value, false);
    const Reading strong = observe(s_, px.hi, py.hi, s_.speed_mps.value, false);
    o.no_arrest_region = !weak.arrest;
    const double sz = obs_.depth_sigma_m;
    o.outside = (strong.arrest && obs_.depth_m < strong.depth_m - 3.0 * sz) ||
                (weak.arrest && obs_.depth_m > weak.depth_m + 3.0 * sz);
    return o;
  }

 private:
  struct Row {
    double lo = 0.0, hi = 0.0;      // the densities its cells cover
    std::vector<double> L;          // log likelihood at the cells' midpoints
    double lmax = -kInf, log_mass = -kInf;
  };

  double depth_at(double phi, double rho) const {
    return observe(s_, phi, rho, s_.speed_mps.value, false).depth_m;   // 0 for no arrest
  }

  // The row at angle phi: cells over the densities within 10 widths of the one that gives the
  // observed depth at the nominal speed (the width from the depth's and the speed's sigmas
  // through the depth's slopes), or over [lo, hi] when that is narrower.
  Row row(double phi, double lo, double hi) const {
    // The depth falls with the density (no arrest, read as infinitely deep, at the light end):
    // bisect for the density whose depth is the reading.
    auto deeper = [&](double rho) {
      const Reading r = observe(s_, phi, rho, s_.speed_mps.value, false);
      return !r.arrest || r.depth_m > obs_.depth_m;
    };
    double root;
    if (!deeper(lo)) {
      root = lo;
    } else if (deeper(hi)) {
      root = hi;
    } else {
      double l = lo, r = hi;
      for (int it = 0; it < 40; ++it) {   // 2^-40 of the range: far below any cell
        const double m = 0.5 * (l + r);
        (deeper(m) ? l : r) = m;
      }
      root = 0.5 * (l + r);
    }
    const double step = 1e-4 * (hi - lo);
    const double ra = std::max(lo, root - step), rb = std::min(hi, root + step);
    const double za = depth_at(phi, ra), zb = depth_at(phi, rb);
    double width = hi - lo;
    if (za > 0.0 && zb > 0.0 && za != zb) {
      const double dz_drho = (zb - za) / (rb - ra);
      const double v = s_.speed_mps.value, dv = std::max(1e-6 * v, 1e-12);
      double dz_dv = 0.0;
      if (s_.speed_mps.sigma > 0.0) {
        const Reading up = observe(s_, phi, root, v + dv, false);
        const Reading at = observe(s_, phi, root, v, false);
        if (up.arrest && at.arrest) dz_dv = (up.depth_m - at.depth_m) / dv;
      }
      const double sz = std::hypot(obs_.depth_sigma_m, dz_dv * s_.speed_mps.sigma);
      width = std::min(hi - lo, 10.0 * sz / std::abs(dz_drho));
    }
    Row out;
    out.lo = std::max(lo, root - width);
    out.hi = std::min(hi, root + width);
    if (!(out.hi > out.lo)) out.lo = lo, out.hi = hi;
    const int n = kCells2d;
    out.L.resize(n);
    model::Material m;
    m.friction_angle_rad = phi * kPi / 180.0;
    double sum = 0.0;
    for (int j = 0; j < n; ++j) {
      m.bulk_density_kgpm3 = out.lo + (out.hi - out.lo) * (j + 0.5) / n;
      out.L[j] = log_likelihood(m);
      out.lmax = std::max(out.lmax, out.L[j]);
    }
    if (out.lmax == -kInf) return out;
    for (double l : out.L) sum += std::exp(l - out.lmax);
    out.log_mass = out.lmax + std::log(sum * (out.hi - out.lo) / n);
    return out;
  }

  // log sum_k w_k exp(-chi2_k / 2) over the speed's nodes (up to a constant), by its largest
  // term, so that a reading far from every cell (chi2 beyond exp's range) stays finite.
  double log_likelihood(const model::Material& m) const {
    const auto d = model::physical_drag(s_.projectile, m, s_.gravity_mps2, s_.constants);
    const auto sc = model::scaled(d);
    const double unit_speed = std::sqrt(d.gravity_mps2 * d.diameter_m);
    const double unit_time = std::sqrt(d.diameter_m / d.gravity_mps2);
    double terms[kSpeedNodes2d];
    int count = 0;
    double top = -kInf;
    for (std::size_t k = 0; k < nodes_.size(); ++k) {
      const double v = s_.speed_mps.value + std::sqrt(2.0) * s_.speed_mps.sigma * nodes_[k];
      if (v < 0.0) continue;
      const double z = model::depth_scaled(sc, v / unit_speed);
      if (!std::isfinite(z)) continue;   // no arrest at this speed: no such reading
      const double rz = (z * d.diameter_m - obs_.depth_m) / obs_.depth_sigma_m;
      double chi2 = rz * rz;
      if (obs_.duration_s) {
        const double t = model::duration_vstar_scaled(sc, v / unit_speed) * unit_time;
        const double rt = (t - *obs_.duration_s) / *obs_.duration_sigma_s;
        chi2 += rt * rt;
      }
      terms[count] = std::log(weights_[k]) - 0.5 * chi2;
      top = std::max(top, terms[count++]);
    }
    if (count == 0) return -kInf;
    double sum = 0.0;
    for (int k = 0; k < count; ++k) sum += std::exp(terms[k] - top);
    return top + std::log(sum);
  }

  static Summary summary(const std::vector<double>& m, double a, double b) {
    Summary s;
    s.median = cell_quantile(m, a, b, 0.5);
    s.ci68_lo = cell_quantile(m, a, b, 0.15865525393145705);
    s.ci68_hi = cell_quantile(m, a, b, 0.84134474606854295);
    s.ci95_lo = cell_quantile(m, a, b, 0.025);
    s.ci95_hi = cell_quantile(m, a, b, 0.975);
    const auto top = std::max_element(m.begin(), m.end()) - m.begin();
    s.map = a + (b - a) * (top + 0.5) / m.size();
    return s;
  }

  const ForecastSetting& s_;
  Observation obs_;
  std::vector<double> nodes_, weights_;
};

// Quantile of sorted values, linear between order statistics.
double sorted_quantile(const std::vector<double>& v, double p) {
  if (v.empty()) return 0.0;
  const double pos = p * (v.size() - 1);
  const auto i = static_cast<std::size_t>(pos);
  if (i + 1 >= v.size()) return v.back();
  return v[i] + (pos - i) * (v[i + 1] - v[i]);
}

template <class F>
void parallel_for(int n, int threads, F&& f) {
  threads = std::clamp(threads, 1, std::max(1, n));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (int i = t; i < n; i += threads) f(i);
    });
  for (int i = 0; i < n; i += threads) f(i);
  for (auto& t : pool) t.join();
}

std::string number(double v) { return model::message_number(v); }

}  // namespace

std::string ForecastSetting::check() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(projectile.mass_kg))
    return "mass = " + number(projectile.mass_kg) + " kg is out of range: > 0";
  if (!positive(projectile.diameter_m))
    return "diameter = " + number(projectile.diameter_m) + " m is out of range: > 0";
  if (!positive(gravity_mps2)) return "gravity = " + number(gravity_mps2) + " m/s^2 is out of range: > 0";
  if (!(std::isfinite(speed_mps.value) && speed_mps.value >= 0.0))
    return "velocity = " + number(speed_mps.value) + " m/s is out of range: >= 0";
  if (!(std::isfinite(speed_mps.sigma) && speed_mps.sigma >= 0.0))
    return "velocity-sigma = " + number(speed_mps.sigma) + " m/s is out of range: >= 0";
  if (!positive(depth_sigma.value))
    return "depth-sigma = " + number(depth_sigma.value) + (depth_sigma.relative ? "" : " m") +
           " is out of range: > 0";
  if (duration_sigma && !positive(duration_sigma->value))
    return "duration-sigma = " + number(duration_sigma->value) +
           (duration_sigma->relative ? "" : " s") + " is out of range: > 0";
  if (phi_free(solve_for)) {
    const Prior& r = friction_angle_range;
    if (!(r.lo > 0.0 && r.hi < 90.0 && r.lo < r.hi))
      return "friction-angle range " + number(r.lo) + ":" + number(r.hi) +
             " deg is out of range: 0 < LO < HI < 90 (a free parameter needs a range)";
  } else if (!(friction_angle_deg.value > 0.0 && friction_angle_deg.value < 90.0 &&
               friction_angle_deg.sigma >= 0.0 && std::isfinite(friction_angle_deg.sigma))) {
    return "friction angle " + number(friction_angle_deg.value) + " +/- " +
           number(friction_angle_deg.sigma) + " deg is out of range: (0, 90), sigma >= 0";
  }
  if (rho_free(solve_for)) {
    const Prior& r = bulk_density_range;
    if (!(r.lo > 0.0 && std::isfinite(r.hi) && r.lo < r.hi))
      return "bulk-density range " + number(r.lo) + ":" + number(r.hi) +
             " kg/m^3 is out of range: 0 < LO < HI (a free parameter needs a range)";
  } else if (!(positive(bulk_density_kgpm3.value) && bulk_density_kgpm3.sigma >= 0.0 &&
               std::isfinite(bulk_density_kgpm3.sigma))) {
    return "bulk density " + number(bulk_density_kgpm3.value) + " +/- " +
           number(bulk_density_kgpm3.sigma) + " kg/m^3 is out of range: > 0, sigma >= 0";
  }
  return "";
}

ForecastResult forecast(const ForecastSetting& s, const ForecastOptions& opt) {
  if (const std::string e = s.check(); !e.empty()) throw std::invalid_argument(e);
  const int n = std::max(1, opt.draws);
  const std::vector<Draw> draws = make_draws(s, n, opt.seed);
  std::vector<Outcome> out(n);
  const bool both = s.solve_for == FreeSet::both;
  parallel_for(n, opt.threads, [&](int i) {
    if (draws[i].arrest) out[i] = both ? Grid2d(s, draws[i]).run() : invert_one(s, draws[i]);
    if (opt.on_draw) opt.on_draw();
  });

  ForecastResult r;
  r.draws = n;
  if (both) {
    r.method = "grid: " + std::to_string(kCells2d) + " rows of friction angle over the mass, " +
               std::to_string(kCells2d) + " cells each over the densities about the depth's root" +
               (s.speed_mps.sigma > 0.0
                    ? "; velocity by Gauss-Hermite, " + std::to_string(kSpeedNodes2d) + " points"
                    : "");
  } else {
    r.method = "grid: the single-impact grid per draw, panels to 1e-5 of the mass";
  }
  std::vector<std::pair<std::string, std::string>> names;
  std::vector<Prior> priors;
  if (phi_free(s.solve_for)) {
    names.push_back({"friction_angle", "deg"});
    priors.push_back(s.friction_angle_range);
  }
  if (rho_free(s.solve_for)) {
    names.push_back({"bulk_density", "kg/m^3"});
    priors.push_back(s.bulk_density_range);
  }
  const std::size_t k_params = names.size();
  std::vector<std::vector<double>> w68(k_params), w95(k_params);
  std::vector<int> in68(k_params, 0), in95(k_params, 0);
  double kl = 0.0;
  for (int i = 0; i < n; ++i) {
    const Outcome& o = out[i];
    if (!draws[i].arrest) {
      ++r.no_arrest;
      ++r.flagged;
      continue;
    }
    if (!o.used) {
      ++r.no_posterior;
      ++r.flagged;
      continue;
    }
    ++r.used;
    r.no_arrest_region += o.no_arrest_region;
    r.degenerate += o.degenerate;
    r.observation_outside_model_range += o.outside;
    r.at_prior_bound += o.at_bound;
    r.flagged += o.no_arrest_region || o.degenerate || o.outside || o.at_bound;
    kl += o.kl_nats;
    for (std::size_t k = 0; k < k_params; ++k) {
      const Summary& q = o.summaries[k];
      const double truth = names[k].first == "friction_angle" ? draws[i].phi_deg : draws[i].rho_kgpm3;
      w68[k].push_back(q.ci68_hi - q.ci68_lo);
      w95[k].push_back(q.ci95_hi - q.ci95_lo);
      in68[k] += q.ci68_lo <= truth && truth <= q.ci68_hi;
      in95[k] += q.ci95_lo <= truth && truth <= q.ci95_hi;
    }
  }
  r.info_bits = r.used ? kl / r.used / kLn2 : 0.0;
  for (std::size_t k = 0; k < k_params; ++k) {
    ForecastParameter p;
    p.name = names[k].first;
    p.unit = names[k].second;
    p.prior = priors[k];
    auto& a = w68[k];
    auto& b = w95[k];
    if (!a.empty()) {
      double sa = 0.0, sb = 0.0;
      for (double w : a) sa += w;
      for (double w : b) sb += w;
      p.width68_mean = sa / a.size();
      p.width95_mean = sb / b.size();
      std::sort(a.begin(), a.end());
      std::sort(b.begin(), b.end());
      p.width68_q10 = sorted_quantile(a, 0.1);
      p.width68_q50 = sorted_quantile(a, 0.5);
      p.width68_q90 = sorted_quantile(a, 0.9);
      p.width95_q10 = sorted_quantile(b, 0.1);
      p.width95_q50 = sorted_quantile(b, 0.5);
      p.width95_q90 = sorted_quantile(b, 0.9);
      p.coverage68 = double(in68[k]) / r.used;
      p.coverage95 = double(in95[k]) / r.used;
    }
    r.parameters.push_back(p);
  }
  return r;
}

SigmaSearch depth_sigma_for_width(ForecastSetting s, double target_width, double lo, double hi,
                                  const ForecastOptions& opt) {
  if (s.solve_for == FreeSet::both)
    throw std::invalid_argument("the depth sigma for a target width takes one free parameter");
  SigmaSearch out;
  auto width_at = [&](double sigma) {
    s.depth_sigma.value = sigma;
    ++out.forecasts;
    const ForecastResult r = forecast(s, opt);
    return r.used ? r.parameters.at(0).width68_mean : -1.0;
  };
  const double w_lo = width_at(lo);
  if (w_lo < 0.0) {
    out.outcome = SigmaSearch::Outcome::no_draws;
    out.depth_sigma = lo;
    return out;
  }
  if (w_lo > target_width) {
    out.outcome = SigmaSearch::Outcome::floor_above_target;
    out.depth_sigma = lo;
    out.width68_mean = w_lo;
    return out;
  }
  const double w_hi = width_at(hi);
  if (w_hi < target_width) {
    out.outcome = SigmaSearch::Outcome::prior_suffices;
    out.depth_sigma = hi;
    out.width68_mean = w_hi;
    return out;
  }
  // TOMS 748 on the log of the sigma: the width grows about as a power of the sigma.
  auto f = [&](double log_sigma) { return width_at(std::exp(log_sigma)) - target_width; };
  std::uintmax_t iterations = 40;
  // Stop when the bracket is within 1e-3 of the sigma: far finer than the draws' spread.
  auto tol = [](double a, double b) { return std::abs(b - a) <= 1e-3; };
  const auto [a, b] = boost::math::tools::toms748_solve(f, std::log(lo), std::log(hi),
                                                        w_lo - target_width, w_hi - target_width,
                                                        tol, iterations);
  out.depth_sigma = std::exp(0.5 * (a + b));
  out.width68_mean = width_at(out.depth_sigma);
  return out;
}

std::vector<ResolvablePoint> resolvable_map(const ForecastSetting& s,
                                            const std::vector<double>& froudes,
                                            const std::vector<double>& values, int threads) {
  if (s.solve_for == FreeSet::both)
    throw std::invalid_argument("the resolvable region is drawn for one free parameter");
  if (const std::string e = s.check(); !e.empty()) throw std::invalid_argument(e);
  const int nf = static_cast<int>(froudes.size()), na = static_cast<int>(values.size());
  const bool phi_is_free = s.solve_for == FreeSet::friction_angle;
  std::vector<ResolvablePoint> out(static_cast<std::size_t>(nf) * na);
  const double unit_speed = std::sqrt(s.gravity_mps2 * s.projectile.diameter_m);
  const bool dur = s.duration_sigma.has_value();
  parallel_for(nf * na, threads, [&](int k) {
    const double fr = froudes[k / na], x = values[k % na];
    ResolvablePoint& pt = out[k];
    pt.froude = fr;
    pt.value = x;
    pt.width68 = kInf;
    const Reading r = phi_is_free ? observe(s, x, s.bulk_density_kgpm3.value, fr * unit_speed, dur)
                                  : observe(s, s.friction_angle_deg.value, x, fr * unit_speed, dur);
    if (!r.arrest) return;
    Observation obs;
    obs.depth_m = r.depth_m;
    obs.depth_sigma_m = s.depth_sigma.of(r.depth_m);
    if (dur) {
      obs.duration_s = r.duration_s;
      obs.duration_sigma_s = s.duration_sigma->of(r.duration_s);
    }
    try {
      const Posterior p = grid_posterior(one_parameter_problem(s, obs, fr), forecast_grid_options());
      pt.width68 = p.ci68_hi - p.ci68_lo;
    } catch (const NoPosterior&) {
    }
  });
  return out;
}

}  // namespace regolith::inversion
