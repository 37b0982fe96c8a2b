#include "regolith/inversion/ensemble_sampler.h"

#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "regolith/model/parameters.h"

namespace regolith::inversion {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// Uniform in [0, 1) from the top 53 bits: the same doubles from the same seed on every platform
// (std::uniform_real_distribution's algorithm is left to the library).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Standard normal by Box-Muller on uniform01, for the same reason.
double normal01(std::mt19937_64& rng) {
  constexpr double kTwoPi = 6.28318530717958647692;
  const double u1 = 1.0 - uniform01(rng);   // (0, 1]
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

// numpy's default (linear, "type 7") quantile, as the emcee cross-check uses; by selection, O(n)
// (v is reordered; measured: five selections take half the time of one sort of 32,000 samples).
double quantile(std::vector<double>& v, double q) {
  const double h = (static_cast<double>(v.size()) - 1.0) * q;
  const std::size_t i = static_cast<std::size_t>(std::floor(h));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(i), v.end());
  const double lo = v[i];
  if (i + 1 >= v.size()) return lo;
  const double hi = *std::min_element(v.begin() + static_cast<long>(i) + 1, v.end());
  return lo + (h - static_cast<double>(i)) * (hi - lo);
}

double checked(double lp) {
  if (std::isnan(lp)) throw std::domain_error("the log density returned NaN");
  return lp;
}

// The state of a running ensemble, kept so a run can be extended in place.
struct Ensemble {
  int dim = 0, walkers = 0;
  std::vector<double> pos, lp;          // current positions (walkers x dim) and log densities
  std::vector<double> chain, chain_lp;  // all steps
  std::vector<int> accepted;            // accepted moves per step
  std::vector<double> best;
  double best_lp = -kInf;
  long evaluations = 0;
};

// One stretch-move step of both halves, the second moving against the first's new positions.
void step(Ensemble& e, const LogDensityFn& f, double a, std::mt19937_64& rng,
          std::vector<double>& trial) {
  const int half = e.walkers / 2;
  int acc = 0;
  for (int h = 0; h < 2; ++h) {
    const int first = h * half, other = (1 - h) * half;
    for (int w = first; w < first + half; ++w) {
      // z ~ g(z) = 1/sqrt(z) on [1/a, a], by inversion: z = ((a - 1) u + 1)^2 / a.
      const double s = (a - 1.0) * uniform01(rng) + 1.0;
      const double z = s * s / a;
      const int j = other + std::min(half - 1, static_cast<int>(uniform01(rng) * half));
      const double* xk = &e.pos[static_cast<std::size_t>(w) * e.dim];
      const double* xj = &e.pos[static_cast<std::size_t>(j) * e.dim];
      for (int k = 0; k < e.dim; ++k) trial[k] = xj[k] + z * (xk[k] - xj[k]);
      const double lq = checked(f(trial.data()));
      ++e.evaluations;
      const double log_ratio = (e.dim - 1) * std::log(z) + lq - e.lp[w];
      const double u = uniform01(rng);
      if (lq > -kInf && std::log(u) < log_ratio) {
        std::copy(trial.begin(), trial.end(), e.pos.begin() + static_cast<long>(w) * e.dim);
        e.lp[w] = lq;
        ++acc;
        if (lq > e.best_lp) {
          e.best_lp = lq;
          e.best = trial;
        }
      }
    }
  }
  e.chain.insert(e.chain.end(), e.pos.begin(), e.pos.end());
  e.chain_lp.insert(e.chain_lp.end(), e.lp.begin(), e.lp.end());
  e.accepted.push_back(acc);
}

double tau_of(const double* chain, long n, int walkers, int dim, int coord, double c,
              long* window);

// tau and window of every coordinate; returns the largest tau.
double max_tau(const double* chain, long steps, int walkers, int dim, double c,
               std::vector<double>* taus = nullptr, std::vector<long>* windows = nullptr) {
  double t = 0.0;
  if (taus) taus->assign(dim, 0.0);
  if (windows) windows->assign(dim, 0);
  for (int k = 0; k < dim; ++k) {
    long w = 0;
    const double tk = tau_of(chain, steps, walkers, dim, k, c, &w);
    if (taus) (*taus)[k] = tk;
    if (windows) (*windows)[k] = w;
    t = std::max(t, tk);
  }
  return t;
}

}  // namespace

std::string EnsembleOptions::check() const {
  const EnsembleOptions& o = *this;
  if (o.walkers < 2 || o.walkers % 2 != 0) return "walkers must be an even number >= 2";
  if (!(o.stretch_a > 1.0)) return "stretch_a must be > 1";
  if (o.steps < 8) return "steps must be >= 8";
  if (o.max_steps < o.steps) return "max_steps must be >= steps";
  if (!(o.tau_multiple > 0.0)) return "tau_multiple must be > 0";
  if (!(o.burn_in_tau >= 0.0)) return "burn_in_tau must be >= 0";
  if (!(o.window_c > 0.0)) return "window_c must be > 0";
  if (!(o.init_ball > 0.0)) return "init_ball must be > 0";
  return "";
}

namespace {
// emcee 3's estimator: each walker's autocorrelation function by FFT (zero-padded to a power of
// two >= 2n, so it is the linear, not circular, 1/n estimator), normalized, averaged over walkers.
// The average is taken in the frequency domain: each walker's power spectrum divided by its
// lag-0 value (Parseval: sum |X|^2 / len), summed, and one inverse transform, where emcee makes
// one per walker; the transform is linear, so the result is the same to rounding.
double tau_of(const double* chain, long n, int walkers, int dim, int coord, double c,
              long* window) {
  std::size_t len = 1;
  while (len < 2 * static_cast<std::size_t>(n)) len <<= 1;
  Eigen::FFT<double> fft;
  std::vector<double> x(len), acf(len);
  std::vector<std::complex<double>> spectrum, total(len, 0.0);
  int used = 0;
  for (int w = 0; w < walkers; ++w) {
    double mean = 0.0;
    for (long s = 0; s < n; ++s) mean += chain[(static_cast<std::size_t>(s) * walkers + w) * dim + coord];
    mean /= static_cast<double>(n);
    std::fill(x.begin(), x.end(), 0.0);
    for (long s = 0; s < n; ++s)
      x[s] = chain[(static_cast<std::size_t>(s) * walkers + w) * dim + coord] - mean;
    fft.fwd(spectrum, x);
    double power = 0.0;
    for (auto& z : spectrum) power += std::norm(z);
    if (!(power > 0.0)) continue;   // a walker that never moved: emcee gives it NaN; skip
    for (std::size_t i = 0; i < spectrum.size(); ++i) total[i] += std::norm(spectrum[i]) / power;
    ++used;
  }
  if (used == 0) return kInf;
  fft.inv(acf, total);
  const double lag0 = acf[0];   // used, up to rounding
  double tau = 1.0;   // tau(0) = 2 rho(0) - 1
  long m = 0;
  for (long t = 1; t < n; ++t) {
    if (static_cast<double>(m) >= c * tau) break;   // emcee: first M with M >= c tau(M)
    tau += 2.0 * acf[t] / lag0;
    m = t;
  }
  if (window) *window = m;
  return tau;
}
}  // namespace

double integrated_autocorrelation_time(const std::vector<double>& chain, long steps, int walkers,
                                       int dim, int coord, double c, long* window) {
  return tau_of(chain.data(), steps, walkers, dim, coord, c, window);
}

double split_rhat(const std::vector<double>& chain, long steps, int walkers, int dim, int coord) {
  const long half = steps / 2;
  if (half < 2) return kInf;
  const int chains = 2 * walkers;
  std::vector<double> mean(chains, 0.0), var(chains, 0.0);
  for (int w = 0; w < walkers; ++w)
    for (int h = 0; h < 2; ++h) {
      const int c = 2 * w + h;
      const long s0 = steps - 2 * half + h * half;   // an odd first step is dropped
      for (long s = s0; s < s0 + half; ++s)
        mean[c] += chain[(static_cast<std::size_t>(s) * walkers + w) * dim + coord];
      mean[c] /= static_cast<double>(half);
      for (long s = s0; s < s0 + half; ++s) {
        const double d = chain[(static_cast<std::size_t>(s) * walkers + w) * dim + coord] - mean[c];
        var[c] += d * d;
      }
      var[c] /= static_cast<double>(half - 1);
    }
  double grand = 0.0, within = 0.0;
  for (int c = 0; c < chains; ++c) {
    grand += mean[c];
    within += var[c];
  }
  grand /= chains;
  within /= chains;
  double between = 0.0;
  for (int c = 0; c < chains; ++c) between += (mean[c] - grand) * (mean[c] - grand);
  between *= static_cast<double>(half) / (chains - 1);
  if (!(within > 0.0)) return kInf;
  const double n = static_cast<double>(half);
  return std::sqrt(((n - 1.0) / n * within + between / n) / within);
}

EnsembleResult run_ensemble(const LogDensityFn& f, const std::vector<double>& start,
                            const std::vector<double>& scale, const EnsembleOptions& opt_in,
                            std::mt19937_64& rng) {
  const std::string bad = opt_in.check();
  if (!bad.empty()) throw std::invalid_argument("ensemble options: " + bad);
  const int dim = static_cast<int>(start.size());
  if (dim < 1 || scale.size() != start.size())
    throw std::invalid_argument("ensemble start and scale must have the same, positive size");
  EnsembleOptions opt = opt_in;
  opt.walkers = std::max(opt.walkers, 2 * dim);

  Ensemble e;
  e.dim = dim;
  e.walkers = opt.walkers;
  e.pos.resize(static_cast<std::size_t>(e.walkers) * dim);
  e.lp.resize(e.walkers);
  e.best = start;
  e.best_lp = checked(f(start.data()));
  ++e.evaluations;
  if (!(e.best_lp > -kInf)) throw std::invalid_argument("the ensemble start has zero density");
  std::vector<double> trial(dim);
  for (int w = 0; w < e.walkers; ++w) {
    double lp = -kInf;
    for (int attempt = 0; attempt < 1000 && !(lp > -kInf); ++attempt) {
      for (int k = 0; k < dim; ++k) trial[k] = start[k] + opt.init_ball * scale[k] * normal01(rng);
      lp = checked(f(trial.data()));
      ++e.evaluations;
    }
    if (!(lp > -kInf)) throw std::invalid_argument("no walker start with positive density");
    std::copy(trial.begin(), trial.end(), e.pos.begin() + static_cast<long>(w) * dim);
    e.lp[w] = lp;
    if (lp > e.best_lp) {
      e.best_lp = lp;
      e.best = trial;
    }
  }

  EnsembleResult r;
  r.dimension = dim;
  r.walkers = e.walkers;
  long target = opt.steps;
  long burn = 0;
  double tau = kInf;
  std::vector<double> taus;
  std::vector<long> windows;
  for (;;) {
    e.chain.reserve(static_cast<std::size_t>(target) * e.walkers * dim);
    e.chain_lp.reserve(static_cast<std::size_t>(target) * e.walkers);
    while (static_cast<long>(e.accepted.size()) < target) {
      step(e, f, opt.stretch_a, rng, trial);
      const long done = static_cast<long>(e.accepted.size());
      if (opt.progress && (done % 64 == 0 || done == target)) opt.progress(done, target);
    }
    const long n = static_cast<long>(e.accepted.size());
    // Burn-in from tau on the second half (nearer stationarity), at most half the run.
    const long half = n / 2;
    const std::size_t row = static_cast<std::size_t>(e.walkers) * dim;
    const double tau_tail =
        max_tau(e.chain.data() + (n - half) * row, half, e.walkers, dim, opt.window_c);
    burn = std::min(half, static_cast<long>(std::ceil(opt.burn_in_tau * tau_tail)));
    tau = max_tau(e.chain.data() + burn * row, n - burn, e.walkers, dim, opt.window_c, &taus,
                  &windows);
    const double needed = opt.tau_multiple * tau;
    if (static_cast<double>(n - burn) >= needed || !opt.extend) break;
    if (n >= opt.max_steps) {
      r.hit_step_cap = true;
      break;
    }
    const double want = static_cast<double>(burn) + 1.2 * needed;
    target = std::min(opt.max_steps,
                      std::max(2 * n, static_cast<long>(std::min(want, 1e15))));
  }

  const long n = static_cast<long>(e.accepted.size());
  r.steps = n;
  r.burn_in_steps = burn;
  r.kept_steps = n - burn;
  // The kept steps move into the result (the burn-in shifted out in place): a copy would
  // allocate and fault in a second chain, a fifth of a depth-only run (perf).
  e.chain.erase(e.chain.begin(), e.chain.begin() + static_cast<long>(burn) * e.walkers * dim);
  e.chain_lp.erase(e.chain_lp.begin(), e.chain_lp.begin() + static_cast<long>(burn) * e.walkers);
  r.samples = std::move(e.chain);
  r.log_density = std::move(e.chain_lp);
  r.map_point = e.best;
  r.map_log_density = e.best_lp;
  long acc = 0;
  for (long s = burn; s < n; ++s) acc += e.accepted[s];
  r.acceptance_fraction =
      static_cast<double>(acc) / (static_cast<double>(r.kept_steps) * e.walkers);
  r.evaluations = e.evaluations;
  r.max_autocorrelation_time_steps = tau;

  const std::size_t count = static_cast<std::size_t>(r.kept_steps) * e.walkers;
  std::vector<double> v(count);
  for (int k = 0; k < dim; ++k) {
    CoordinateSummary c;
    double sum = 0.0;
    for (std::size_t i = 0; i < count; ++i) {
      v[i] = r.samples[i * dim + k];
      sum += v[i];
    }
    c.mean = sum / static_cast<double>(count);
    double ss = 0.0;
    for (double x : v) ss += (x - c.mean) * (x - c.mean);
    c.sd = std::sqrt(ss / static_cast<double>(count > 1 ? count - 1 : 1));
    c.min = *std::min_element(v.begin(), v.end());
    c.max = *std::max_element(v.begin(), v.end());
    c.median = quantile(v, 0.5);
    c.ci68_lo = quantile(v, 0.15865525393145707);   // Phi(-1)
    c.ci68_hi = quantile(v, 0.8413447460685429);
    c.ci95_lo = quantile(v, 0.025);
    c.ci95_hi = quantile(v, 0.975);
    c.map = e.best[k];
    c.autocorrelation_time_steps = taus[k];
    c.window_steps = windows[k];
    c.effective_sample_size = static_cast<double>(count) / c.autocorrelation_time_steps;
    c.split_rhat = split_rhat(r.samples, r.kept_steps, e.walkers, dim, k);
    r.coordinates.push_back(c);
  }
  r.chain_too_short = static_cast<double>(r.kept_steps) < opt.tau_multiple * tau;
  if (r.chain_too_short) {
    std::ostringstream m;
    m << "chain of " << r.kept_steps << " steps after burn-in is shorter than "
      << opt.tau_multiple << " autocorrelation times (tau = " << tau << " steps"
      << (r.hit_step_cap ? ", step cap reached" : "")
      << "): the quantiles are not reliable";
    r.message = m.str();
  }
  return r;
}

}  // namespace regolith::inversion
