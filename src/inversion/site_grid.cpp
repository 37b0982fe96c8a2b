#include "regolith/inversion/site_grid.h"

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/quadrature/gauss.hpp>
#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>

#include "regolith/inversion/log_sum_exp.h"
#include "regolith/inversion/posterior_flags.h"
#include "regolith/inversion/quantiles.h"
#include "regolith/model/parameters.h"

namespace regolith::inversion {

ParameterSummary parameter_summary(const Summary1d& s, std::string name, std::string unit, Prior prior) {
  ParameterSummary ps;
  ps.name = std::move(name);
  ps.unit = std::move(unit);
  ps.prior = prior;
  assign_summary(ps, s);
  return ps;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxPointsPerAxis = 24;
// How many rows of the 2-D tensor grid one nested marginal takes about as long as (for the
// progress counter only).
constexpr long kMarginalStageRows = 64;
// Marginal-likelihood calls of the grid, for the work estimate: with one free parameter the
// adaptive 1-D quadrature makes 300-700 (a 30-impact site with a shared and 30 own nuisances:
// 660), rounded up to 1,500; with two, about 200,000-450,000 (the Phobos sphere with a duration).
constexpr double kCalls1d = 1500.0;
constexpr double kCalls2d = 5e5;

std::string num(double v) { return model::message_number(v); }

// A tensor Gauss-Hermite rule over a set of standardized coordinates: nodes (one vector of
// values per node, in the order of `axes`) and log weights normalized to sum to one.
struct TensorRule {
  std::vector<int> axes;
  std::vector<std::vector<double>> nodes;
  std::vector<double> logw;
};

TensorRule tensor_rule(const std::vector<int>& axes, const std::vector<int>& points) {
  TensorRule r;
  r.axes = axes;
  r.nodes.push_back({});
  r.logw.push_back(0.0);
  for (std::size_t a = 0; a < axes.size(); ++a) {
    std::vector<double> x, w;
    gauss_hermite(points[a], x, w);
    std::vector<std::vector<double>> nodes;
    std::vector<double> logw;
    for (std::size_t n = 0; n < r.nodes.size(); ++n)
      for (int j = 0; j < points[a]; ++j) {
        auto v = r.nodes[n];
        v.push_back(std::sqrt(2.0) * x[j]);   // weight exp(-x^2) -> standard normal
        nodes.push_back(std::move(v));
        logw.push_back(r.logw[n] + std::log(w[j] / std::sqrt(kPi)));
      }
    r.nodes = std::move(nodes);
    r.logw = std::move(logw);
  }
  return r;
}

// A fixed team of threads that runs one loop at a time: run(n, body) calls body(worker, i) for
// i in [0, n), i on worker i % size() (the calling thread is worker 0), and returns when all
// are done, rethrowing the first exception in worker order. The threads wait between loops, so
// a loop costs a wake-up (microseconds), not a thread start: the site grid runs one per
// likelihood call.
class Team {
 public:
  explicit Team(int size) : failed_(static_cast<std::size_t>(std::max(1, size))) {
    for (int w = 1; w < size; ++w) threads_.emplace_back([this, w] { serve(w); });
  }
  ~Team() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
    }
    start_.notify_all();
    for (auto& t : threads_) t.join();
  }
  Team(const Team&) = delete;
  Team& operator=(const Team&) = delete;
  int size() const { return static_cast<int>(threads_.size()) + 1; }

  void run(int n, const std::function<void(int, int)>& body) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      body_ = &body;
      n_ = n;
      pending_ = size() - 1;
      ++generation_;
    }
    start_.notify_all();
    slice(0);
    std::unique_lock<std::mutex> lock(mu_);
    done_.wait(lock, [this] { return pending_ == 0; });
    body_ = nullptr;
    for (auto& e : failed_)
      if (e) std::rethrow_exception(std::exchange(e, nullptr));
  }

 private:
  void slice(int w) {
    try {
      for (int i = w; i < n_; i += size()) (*body_)(w, i);
    } catch (...) {
      failed_[static_cast<std::size_t>(w)] = std::current_exception();
    }
  }
  void serve(int w) {
    long seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mu_);
        start_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) return;
        seen = generation_;
      }
      slice(w);
      std::lock_guard<std::mutex> lock(mu_);
      if (--pending_ == 0) done_.notify_one();
    }
  }

  std::vector<std::thread> threads_;
  std::vector<std::exception_ptr> failed_;
  std::mutex mu_;
  std::condition_variable start_, done_;
  const std::function<void(int, int)>* body_ = nullptr;
  int n_ = 0, pending_ = 0;
  long generation_ = 0;
  bool stop_ = false;
};

// Nuisance nodes per likelihood call from which a site's impacts are integrated as separate
// tasks (one per shared node and impact), for a Team to share: about 140 us a call on the
// depth alone, well above a wake-up. Below it, one loop that stops at the first impact with no
// likelihood. The choice depends on the problem only, so the evaluation count (which the
// early stop changes) is the same at any thread count.
constexpr double kSplitNodes = 2000.0;

// log of the likelihood with every nuisance integrated out, at free parameters x.
class Marginal {
 public:
  Marginal(const JointModel& m, TensorRule shared, std::vector<TensorRule> per_impact)
      : m_(m), shared_(std::move(shared)), impacts_(std::move(per_impact)),
        theta_(m.dimension(), 0.0) {
    double nodes = 0.0;
    for (const TensorRule& r : impacts_) nodes += static_cast<double>(r.nodes.size());
    split_ = impacts_.size() >= 2 && nodes * static_cast<double>(shared_.nodes.size()) >= kSplitNodes;
  }

  bool split() const { return split_; }

  // With a split problem, the impacts' integrals run on `team`, worker w on models[w - 1] (each
  // worker needs its own model, which counts its evaluations, and coordinates).
  void share(Team* team, const std::vector<JointModel>* models) {
    team_ = team;
    models_ = models;
    thetas_.assign(static_cast<std::size_t>(team ? team->size() : 1), theta_);
    starts_.clear();
    if (models_)
      for (const JointModel& wm : *models_) starts_.push_back(wm.evaluations());
  }

  // A bound on the work: after `max_evaluations` model evaluations the next call throws
  // GridTooLarge (a backstop behind the estimate checked before the grid starts). `progress`
  // is told (evaluations done, the estimate) every 64 calls.
  void set_budget(long max_evaluations, long estimate, std::function<void(long, long)> progress) {
    start_ = m_.evaluations();
    max_evaluations_ = max_evaluations;
    estimate_ = estimate;
    progress_ = std::move(progress);
  }

  // Model evaluations since set_budget, the team's included.
  long evaluations() const {
    long n = m_.evaluations() - start_;
    if (models_)
      for (std::size_t w = 0; w < models_->size(); ++w) n += (*models_)[w].evaluations() - starts_[w];
    return n;
  }

  double operator()(const double* x) const {
    const long done = evaluations();
    if (done > max_evaluations_)
      throw GridTooLarge("the grid stopped after " + num(static_cast<double>(done)) +
                         " model evaluations, beyond its budget: use --method mcmc, or "
                         "--nuisance-points N for a smaller rule");
    if (progress_ && ++calls_ % 64 == 0) progress_(std::min(done, estimate_), estimate_);
    if (split_) return split_value(x);
    for (int k = 0; k < m_.free_dimension(); ++k) theta_[k] = x[k];
    LogSumExp outer;
    for (std::size_t s = 0; s < shared_.nodes.size(); ++s) {
      set_shared(theta_, s);
      double total = shared_.logw[s];
      for (std::size_t i = 0; i < impacts_.size() && total > -kInf; ++i)
        total += impact_log_integral(m_, theta_, i);
      outer.add(total);
    }
    return outer.value();
  }

 private:
  void set_shared(std::vector<double>& theta, std::size_t s) const {
    for (std::size_t a = 0; a < shared_.axes.size(); ++a) theta[shared_.axes[a]] = shared_.nodes[s][a];
  }
  // log of impact i's likelihood with its own nuisances integrated out, the shared ones at theta.
  double impact_log_integral(const JointModel& m, std::vector<double>& theta, std::size_t i) const {
    const TensorRule& r = impacts_[i];
    LogSumExp inner;
    for (std::size_t n = 0; n < r.nodes.size(); ++n) {
      for (std::size_t a = 0; a < r.axes.size(); ++a) theta[r.axes[a]] = r.nodes[n][a];
      double chi2, correction;
      if (m.impact_chi2(theta.data(), i, chi2, &correction)) inner.add(r.logw[n] - 0.5 * chi2 + correction);
    }
    return inner.value();
  }
  // Every (shared node, impact) integral as its own task, then the sums in the order of the loop
  // above: the same value, at any team size.
  double split_value(const double* x) const {
    const std::size_t n_imp = impacts_.size(), n_shared = shared_.nodes.size();
    if (thetas_.empty()) thetas_.assign(1, theta_);
    values_.resize(n_imp * n_shared);
    const std::function<void(int, int)> task = [&](int w, int t) {
      std::vector<double>& theta = thetas_[static_cast<std::size_t>(w)];
      for (int k = 0; k < m_.free_dimension(); ++k) theta[k] = x[k];
      const auto s = static_cast<std::size_t>(t) / n_imp, i = static_cast<std::size_t>(t) % n_imp;
      set_shared(theta, s);
      values_[static_cast<std::size_t>(t)] =
          impact_log_integral(w == 0 ? m_ : (*models_)[static_cast<std::size_t>(w - 1)], theta, i);
    };
    const int n_tasks = static_cast<int>(n_imp * n_shared);
    if (team_) {
      team_->run(n_tasks, task);
    } else {
      for (int t = 0; t < n_tasks; ++t) task(0, t);
    }
    LogSumExp outer;
    for (std::size_t s = 0; s < n_shared; ++s) {
      double total = shared_.logw[s];
      for (std::size_t i = 0; i < n_imp; ++i) total += values_[s * n_imp + i];
      outer.add(total);
    }
    return outer.value();
  }

  const JointModel& m_;
  TensorRule shared_;
  std::vector<TensorRule> impacts_;
  mutable std::vector<double> theta_;
  bool split_ = false;
  Team* team_ = nullptr;
  const std::vector<JointModel>* models_ = nullptr;
  std::vector<long> starts_;
  mutable std::vector<std::vector<double>> thetas_;
  mutable std::vector<double> values_;
  long start_ = 0;
  long max_evaluations_ = std::numeric_limits<long>::max();
  long estimate_ = 0;
  std::function<void(long, long)> progress_;
  mutable long calls_ = 0;
};

// Points for one nuisance whose 1-sigma shift moves the observables by `ratio` observation
// sigmas: Gauss-Hermite nodes near the centre are about pi / sqrt(n) sigmas apart, and must
// resolve a likelihood about 1 / ratio sigmas wide (as for the single-impact grid).
int points_for(double ratio) {
  if (!std::isfinite(ratio)) return kMaxPointsPerAxis;
  const double n = std::ceil(std::pow(kPi * ratio, 2.0)) + 6.0;
  return static_cast<int>(std::clamp(n, 8.0, double(kMaxPointsPerAxis)));
}

// Largest shift of any impact's observables, in observation sigmas, when coordinate `axis`
// moves by +/- 1 from theta.
double effect_ratio(const JointModel& m, std::vector<double> theta, int axis) {
  const auto& p = m.problem();
  double r = 0.0;
  for (std::size_t i = 0; i < p.impacts.size(); ++i) {
    theta[axis] = 1.0;
    const auto up = m.forward(theta.data(), i);
    theta[axis] = -1.0;
    const auto dn = m.forward(theta.data(), i);
    theta[axis] = 0.0;
    const auto& obs = p.impacts[i].obs;
    const double dz = std::abs(up.depth_m - dn.depth_m) / 2.0 / obs.depth_sigma_m;
    if (std::isfinite(dz)) r = std::max(r, dz);
    if (obs.duration_s) {
      const double dt = std::abs(up.duration_s - dn.duration_s) / 2.0 / *obs.duration_sigma_s;
      if (std::isfinite(dt)) r = std::max(r, dt);
    }
  }
  return r;
}


// The least chi^2 over every coordinate (nuisance prior terms included), from `start`, by
// BOBYQA: the posterior predictive check behind observations_inconsistent.
double least_chi2(const JointModel& m, std::vector<double> start) {
  const int n = m.dimension();
  std::vector<double> lo(n), hi(n);
  for (int k = 0; k < n; ++k) {
    lo[k] = k < m.free_dimension() ? m.coordinates()[k].lo : -8.0;
    hi[k] = k < m.free_dimension() ? m.coordinates()[k].hi : 8.0;
    start[k] = std::clamp(start[k], lo[k], hi[k]);
  }
  std::vector<double> r(m.residual_count());
  auto f = [&](const std::vector<double>& th) {
    if (!m.residuals(th.data(), r.data())) return 1e300;
    double s = 0.0;
    for (double v : r) s += v * v;
    return s;
  };
  nlopt::opt o(n >= 2 ? nlopt::LN_BOBYQA : nlopt::LN_COBYLA, n);   // BOBYQA needs n >= 2
  o.set_lower_bounds(lo);
  o.set_upper_bounds(hi);
  using Fn = decltype(f);
  o.set_min_objective(
      [](const std::vector<double>& th, std::vector<double>&, void* data) {
        return (*static_cast<Fn*>(data))(th);
      },
      &f);
  o.set_ftol_abs(1e-10);
  o.set_xtol_rel(1e-12);
  o.set_maxeval(20000);
  std::vector<double> step(n);
  for (int k = 0; k < n; ++k) step[k] = k < m.free_dimension() ? 1e-3 * (hi[k] - lo[k]) : 0.1;
  o.set_initial_step(step);
  double best = f(start);
  try {
    double v = best;
    o.optimize(start, v);
    best = std::min(best, v);
  } catch (const std::exception&) {
    // A failed polish leaves the start's chi^2, an upper bound: the check stays conservative.
  }
  return best;
}

struct Grid2d {
  std::vector<double> x, y, wx, wy;   // nodes and Gauss-Legendre weights per axis
  std::vector<double> ll;             // log marginal likelihood, row-major in x
};

// Gauss-Legendre nodes of `panels` panels of 8 points on [a, b].
void panel_nodes(double a, double b, int panels, std::vector<double>& x, std::vector<double>& w) {
  x.clear();
  w.clear();
  const auto& ab = boost::math::quadrature::gauss<double, 8>::abscissa();
  const auto& wt = boost::math::quadrature::gauss<double, 8>::weights();
  for (int k = 0; k < panels; ++k) {
    const double pa = a + (b - a) * k / panels, pb = a + (b - a) * (k + 1) / panels;
    const double c = 0.5 * (pa + pb), h = 0.5 * (pb - pa);
    std::vector<std::pair<double, double>> pts;
    for (std::size_t j = 0; j < ab.size(); ++j) {
      pts.emplace_back(c - h * ab[j], h * wt[j]);
      if (ab[j] != 0.0) pts.emplace_back(c + h * ab[j], h * wt[j]);
    }
    std::sort(pts.begin(), pts.end());
    for (const auto& [xx, ww] : pts) {
      x.push_back(xx);
      w.push_back(ww);
    }
  }
}

// A marginal known at panel nodes, normalized, with its CDF at the nodes (for the figure).
void marginal_curve(const std::vector<double>& x, const std::vector<double>& w,
                    const std::vector<double>& dens, std::vector<PosteriorSample>& curve) {
  double Z = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) Z += w[i] * dens[i];
  if (!(Z > 0.0)) Z = 1.0;
  curve.clear();
  double cum = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    cum += w[i] * dens[i];
    curve.push_back({x[i], dens[i] / Z, (cum - 0.5 * w[i] * dens[i]) / Z});
  }
}

}  // namespace

std::string nuisance_name(const JointModel& m, int axis) {
  std::string n = m.coordinates()[axis].name;
  if (n.rfind("u_", 0) == 0) n = n.substr(2);
  if (m.problem().impacts.size() == 1) {
    const auto bracket = n.find('[');
    if (bracket != std::string::npos) n = n.substr(0, bracket);
  }
  std::replace(n.begin(), n.end(), '_', '-');
  return n;
}

std::string SiteGridOptions::check() const {
  if (std::string bad = grid.check(); !bad.empty()) return bad;
  if (!(nuisance_points >= 0 && nuisance_points <= 64)) return "nuisance_points must lie in [0, 64]";
  if (!(max_nodes >= 1)) return "max_nodes must be >= 1";
  if (!(max_evaluations > 0.0)) return "max_evaluations must be > 0";
  if (!(coarse_2d >= 3)) return "coarse_2d must be >= 3";
  if (!(panels_2d >= 1)) return "panels_2d must be >= 1";
  if (!(threads >= 1 && threads <= 256)) return "threads must lie in [1, 256]";
  return "";
}

SitePosterior site_grid_posterior(const JointModel& m, const SiteGridOptions& opt) {
  if (const std::string bad = opt.check(); !bad.empty())
    throw std::invalid_argument("site grid options: " + bad);
  const SiteProblem& p = m.problem();
  SitePosterior post;
  post.solve_for = p.solve_for;
  const int nf = m.free_dimension();
  std::vector<Prior> priors;
  std::vector<std::string> names, units;
  if (p.solve_for != FreeSet::bulk_density) {
    priors.push_back(p.friction_angle_prior);
    names.push_back("friction_angle");
    units.push_back("deg");
  }
  if (p.solve_for != FreeSet::friction_angle) {
    priors.push_back(p.bulk_density_prior);
    names.push_back("bulk_density");
    units.push_back("kg/m^3");
  }

  // Where the mode is, with every nuisance at its mean: the point each nuisance's effect is
  // measured at.
  std::vector<double> theta(m.dimension(), 0.0);
  auto ll_nominal = [&](const double* x) {
    for (int k = 0; k < nf; ++k) theta[k] = x[k];
    for (int k = nf; k < m.dimension(); ++k) theta[k] = 0.0;
    return m.log_likelihood(theta.data());
  };
  std::vector<double> x0(nf);
  {
    double best = -kInf;
    const int n = nf == 1 ? 129 : 33;
    std::vector<double> x(nf);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < (nf == 2 ? n : 1); ++j) {
        x[0] = priors[0].lo + (priors[0].hi - priors[0].lo) * i / (n - 1);
        if (nf == 2) x[1] = priors[1].lo + (priors[1].hi - priors[1].lo) * j / (n - 1);
        const double l = ll_nominal(x.data());
        if (l > best) {
          best = l;
          x0 = x;
        }
      }
    if (best == -kInf) {
      x0.assign(nf, 0.0);
      for (int k = 0; k < nf; ++k) x0[k] = 0.5 * (priors[k].lo + priors[k].hi);
    }
  }

  // The nuisance rule: points per axis from each axis's effect at x0.
  std::vector<double> th0(m.dimension(), 0.0);
  for (int k = 0; k < nf; ++k) th0[k] = x0[k];
  auto points = [&](const std::vector<int>& axes) {
    std::vector<int> pts;
    for (int a : axes)
      pts.push_back(opt.nuisance_points > 0 ? opt.nuisance_points
                                            : points_for(effect_ratio(m, th0, a)));
    return pts;
  };
  auto count = [](const std::vector<int>& pts) {
    double c = 1.0;
    for (int n : pts) c *= n;
    return c;
  };
  std::string desc;
  auto describe = [&](const std::vector<int>& axes, const std::vector<int>& pts) {
    for (std::size_t a = 0; a < axes.size(); ++a) {
      if (!desc.empty()) desc += " x ";
      desc += "gauss-hermite " + std::to_string(pts[a]) + " points (" + nuisance_name(m, axes[a]) + ")";
    }
  };
  const std::vector<int> shared_axes = m.shared_nuisances();
  const std::vector<int> shared_pts = points(shared_axes);
  if (count(shared_pts) > double(opt.max_nodes))
    throw GridTooLarge("the grid would need " + num(count(shared_pts)) +
                       " Gauss-Hermite nodes for the shared nuisances (at most " +
                       std::to_string(opt.max_nodes) + "): use --method mcmc");
  describe(shared_axes, shared_pts);
  std::vector<TensorRule> per_impact;
  for (std::size_t i = 0; i < p.impacts.size(); ++i) {
    const std::vector<int> axes = m.impact_nuisances(i);
    const std::vector<int> pts = points(axes);
    if (count(pts) > double(opt.max_nodes))
      throw GridTooLarge("the grid would need " + num(count(pts)) + " Gauss-Hermite nodes for " +
                         p.impacts[i].label + "'s nuisances (at most " +
                         std::to_string(opt.max_nodes) + "): use --method mcmc");
    describe(axes, pts);
    per_impact.push_back(tensor_rule(axes, pts));
  }
  post.nuisance = desc.empty() ? "none" : desc;
  // The work before it is done: nodes per marginal-likelihood call times the calls the method
  // makes (kCalls1d, kCalls2d).
  double nodes_per_call = 0.0;
  {
    double inner = 0.0;
    for (std::size_t i = 0; i < p.impacts.size(); ++i) inner += count(points(m.impact_nuisances(i)));
    nodes_per_call = count(shared_pts) * inner;
  }
  const double estimate = nodes_per_call * (nf == 1 ? kCalls1d : kCalls2d);
  if (estimate > opt.max_evaluations)
    throw GridTooLarge("the grid would need about " + num(estimate) + " model evaluations (" +
                       num(nodes_per_call) + " nuisance nodes per likelihood call, about " +
                       num(nf == 1 ? kCalls1d : kCalls2d) + " calls), beyond its budget of " +
                       num(opt.max_evaluations) + ": use --method mcmc, or --nuisance-points N "
                       "for a smaller rule");
  const TensorRule shared_rule = tensor_rule(shared_axes, shared_pts);
  Marginal marginal(m, shared_rule, per_impact);
  // The backstop at 3x the estimate's budget: the estimate is a typical count, not a bound.
  marginal.set_budget(static_cast<long>(3.0 * opt.max_evaluations), static_cast<long>(estimate),
                      nf == 1 ? opt.progress : std::function<void(long, long)>());
  const long evals_before = m.evaluations();
  // The other workers' copies of the model (each counts its own evaluations). Two free
  // parameters: each worker has its own marginal and takes whole grid rows. One: the 1-D
  // quadrature is sequential, and a site large enough to split shares each likelihood call's
  // impacts over a team.
  const bool team_1d = nf == 1 && marginal.split() && opt.threads > 1;
  const int workers = (nf == 2 || team_1d) ? opt.threads : 1;
  std::vector<JointModel> worker_models(static_cast<std::size_t>(workers - 1), m);
  std::vector<Marginal> worker_marginals;
  worker_marginals.reserve(worker_models.size());
  if (nf == 2) {
    for (const JointModel& wm : worker_models) {
      worker_marginals.emplace_back(wm, shared_rule, per_impact);
      worker_marginals.back().set_budget(static_cast<long>(3.0 * opt.max_evaluations),
                                         static_cast<long>(estimate), {});
    }
  }
  std::optional<Team> team;
  if (workers > 1) team.emplace(workers);
  if (team_1d) marginal.share(&*team, &worker_models);
  // body(worker, row) for every row: on the team, row i on worker i % workers, or here. Each row
  // writes only its own results, so they are the same at any worker count.
  auto rows_of = [&](int n, const std::function<void(int, int)>& body) {
    if (team) {
      team->run(n, body);
    } else {
      for (int i = 0; i < n; ++i) body(0, i);
    }
  };
  auto marginal_of = [&](int w) -> const Marginal& {
    return w == 0 ? marginal : worker_marginals[static_cast<std::size_t>(w - 1)];
  };
  auto worker_evaluations = [&] {
    long n = 0;
    for (const JointModel& wm : worker_models) n += wm.evaluations() - evals_before;
    return n;
  };

  if (nf == 1) {
    auto ll = [&](double x) { return marginal(&x); };
    const auto s = summarize_1d(ll, priors[0].lo, priors[0].hi, x0[0], opt.grid);
    if (!s)
      throw NoPosterior("no " + names[0] + " in the prior range gives a finite likelihood (no "
                        "arrest everywhere)");
    post.parameters.push_back(parameter_summary(*s, names[0], units[0], priors[0]));
    flag_1d(*s, priors[0].lo, priors[0].hi, names[0], units[0], post.caveats);
    if (opt.grid.curve_points > 0) post.curve = curve_1d(ll, *s, opt.grid.curve_points);
  } else {
    // Zooming coarse passes: the box where log L is within tail_log_drop of its maximum, shrunk
    // until it stops shrinking, then a Gauss-Legendre tensor grid over it.
    double box[2][2] = {{priors[0].lo, priors[0].hi}, {priors[1].lo, priors[1].hi}};
    double lmax = -kInf;
    std::vector<double> xmap = x0;
    const int nc = std::max(9, opt.coarse_2d);
    // Progress in stages: 4 coarse passes, the tensor grid's rows, then the two nested
    // marginals, each weighted as many rows as it takes about as long (measured).
    const long rows = 8L * opt.panels_2d;
    const long marginal_weight = kMarginalStageRows;
    const long stages = 4 + rows + 2 * marginal_weight;
    long stage = 0;
    auto advance = [&](long to) {
      stage = to;
      if (opt.progress) opt.progress(stage, stages);
    };
    for (int pass = 0; pass < 4; ++pass) {
      advance(pass);
      std::vector<double> ll(nc * nc);
      auto node = [&](int i, int j, double* xy) {
        xy[0] = box[0][0] + (box[0][1] - box[0][0]) * i / (nc - 1);
        xy[1] = box[1][0] + (box[1][1] - box[1][0]) * j / (nc - 1);
      };
      rows_of(nc, [&](int w, int i) {
        double xy[2];
        for (int j = 0; j < nc; ++j) {
          node(i, j, xy);
          ll[i * nc + j] = marginal_of(w)(xy);
        }
      });
      double best = -kInf;
      for (int i = 0; i < nc; ++i)
        for (int j = 0; j < nc; ++j)
          if (ll[i * nc + j] > best) {
            best = ll[i * nc + j];
            double xy[2];
            node(i, j, xy);
            xmap = {xy[0], xy[1]};
          }
      if (best == -kInf) {
        if (pass == 0)
          throw NoPosterior("no (friction angle, bulk density) pair in the prior box gives a "
                            "finite likelihood (no arrest everywhere)");
        break;
      }
      lmax = std::max(lmax, best);
      int i0 = nc, i1 = -1, j0 = nc, j1 = -1;
      for (int i = 0; i < nc; ++i)
        for (int j = 0; j < nc; ++j)
          if (ll[i * nc + j] > best - opt.grid.tail_log_drop) {
            i0 = std::min(i0, i);
            i1 = std::max(i1, i);
            j0 = std::min(j0, j);
            j1 = std::max(j1, j);
          }
      double nb[2][2];
      const double dx = (box[0][1] - box[0][0]) / (nc - 1), dy = (box[1][1] - box[1][0]) / (nc - 1);
      nb[0][0] = std::max(priors[0].lo, box[0][0] + (i0 - 1) * dx);
      nb[0][1] = std::min(priors[0].hi, box[0][0] + (i1 + 1) * dx);
      nb[1][0] = std::max(priors[1].lo, box[1][0] + (j0 - 1) * dy);
      nb[1][1] = std::min(priors[1].hi, box[1][0] + (j1 + 1) * dy);
      const double shrink = ((nb[0][1] - nb[0][0]) * (nb[1][1] - nb[1][0])) /
                            ((box[0][1] - box[0][0]) * (box[1][1] - box[1][0]));
      std::copy(&nb[0][0], &nb[0][0] + 4, &box[0][0]);
      if (shrink > 0.25) break;
    }
    advance(4);
    Grid2d g;
    panel_nodes(box[0][0], box[0][1], opt.panels_2d, g.x, g.wx);
    panel_nodes(box[1][0], box[1][1], opt.panels_2d, g.y, g.wy);
    const std::size_t nx = g.x.size(), ny = g.y.size();
    g.ll.resize(nx * ny);
    rows_of(static_cast<int>(nx), [&](int w, int row) {
      const auto i = static_cast<std::size_t>(row);
      if (w == 0) advance(4 + static_cast<long>(i));
      for (std::size_t j = 0; j < ny; ++j) {
        const double xy[2] = {g.x[i], g.y[j]};
        g.ll[i * ny + j] = marginal_of(w)(xy);
      }
    });
    for (std::size_t i = 0; i < nx; ++i)
      for (std::size_t j = 0; j < ny; ++j)
        if (g.ll[i * ny + j] > lmax) {
          lmax = g.ll[i * ny + j];
          xmap = {g.x[i], g.y[j]};
        }
    // MAP: polish the best node with a bounded simplex on the marginal.
    {
      nlopt::opt o(nlopt::LN_NELDERMEAD, 2);
      o.set_lower_bounds({priors[0].lo, priors[1].lo});
      o.set_upper_bounds({priors[0].hi, priors[1].hi});
      auto neg = [&](const std::vector<double>& xy) {
        const double l = marginal(xy.data());
        return l == -kInf ? 1e300 : -l;
      };
      using Fn = decltype(neg);
      o.set_min_objective(
          [](const std::vector<double>& xy, std::vector<double>&, void* d) {
            return (*static_cast<Fn*>(d))(xy);
          },
          &neg);
      o.set_initial_step({(box[0][1] - box[0][0]) / 200.0, (box[1][1] - box[1][0]) / 200.0});
      o.set_xtol_rel(1e-10);
      o.set_maxeval(2000);
      std::vector<double> xm = xmap;
      double v;
      try {
        o.optimize(xm, v);
        if (-v > lmax) {
          lmax = -v;
          xmap = xm;
        }
      } catch (const std::exception&) {
        // The best node stands.
      }
    }
    post.x_nodes = g.x;
    post.y_nodes = g.y;
    post.density.resize(nx * ny);
    std::vector<double> mx(nx, 0.0), my(ny, 0.0);
    double Z = 0.0;
    for (std::size_t i = 0; i < nx; ++i)
      for (std::size_t j = 0; j < ny; ++j) {
        const double l = g.ll[i * ny + j];
        const double d = l == -kInf ? 0.0 : std::exp(l - lmax);
        post.density[i * ny + j] = d;
        mx[i] += g.wy[j] * d;
        my[j] += g.wx[i] * d;
        Z += g.wx[i] * g.wy[j] * d;
      }
    for (double& d : post.density) d /= Z;
    // Marginal curves for the figure from the tensor grid; quantiles from nested adaptive
    // quadrature: the log marginal of one parameter at x is the 1-D integral over the other
    // (support found per x, so a ridge narrower than the tensor grid's nodes is still resolved),
    // and that smooth function gets the same 1-D quadrature as a single-parameter posterior.
    post.marginals.resize(2);
    marginal_curve(g.x, g.wx, mx, post.marginals[0]);
    marginal_curve(g.y, g.wy, my, post.marginals[1]);
    GridOptions inner = opt.grid;
    inner.panels = 8;   // an integral to ~1e-6 relative; no quantiles needed
    inner.quantiles = false;
    GridOptions outer = opt.grid;
    outer.panels = 16;
    // The two marginals are independent: with two workers, one each.
    advance(4 + rows);
    std::optional<Summary1d> summaries[2];
    rows_of(2, [&](int w, int k) {
      const int o = 1 - k;
      const Marginal& mw = marginal_of(w);
      auto ll_k = [&](double v) {
        auto ll_other = [&](double x) {
          double xy[2];
          xy[k] = v;
          xy[o] = x;
          return mw(xy);
        };
        const auto s = summarize_1d(ll_other, priors[o].lo, priors[o].hi, xmap[o], inner);
        return s ? s->log_integral : -kInf;
      };
      summaries[k] = summarize_1d(ll_k, priors[k].lo, priors[k].hi, xmap[k], outer);
      if (w == 0 && workers == 1 && k == 0) advance(4 + rows + marginal_weight);
    });
    for (int k = 0; k < 2; ++k) {
      const auto& s = summaries[k];
      if (!s) throw NoPosterior("the marginal of " + names[k] + " has no mass in its prior range");
      ParameterSummary ps = parameter_summary(*s, names[k], units[k], priors[k]);
      ps.map = xmap[k];   // the joint MAP, not the marginal's
      post.parameters.push_back(ps);
      flag_1d(*s, priors[k].lo, priors[k].hi, names[k], units[k], post.caveats);
    }
    advance(stages);
    // One depth cannot separate the pair (MODEL-NOTES "Sensitivity"); nor can observables whose
    // gradients in (phi, rho_g) are parallel. The test: the observables' Jacobian at the MAP, in
    // observation sigmas, and its singular values.
    int n_obs = 0;
    double jac[64][2];
    std::vector<double> th(m.dimension(), 0.0);
    for (std::size_t i = 0; i < p.impacts.size(); ++i) {
      const bool with_t = p.impacts[i].obs.duration_s.has_value();
      for (int k = 0; k < 2; ++k) {
        const double h = 1e-6 * (priors[k].hi - priors[k].lo);
        th[0] = xmap[0];
        th[1] = xmap[1];
        th[k] = xmap[k] + h;
        const auto up = m.forward(th.data(), i);
        th[k] = xmap[k] - h;
        const auto dn = m.forward(th.data(), i);
        if (n_obs < 63) {
          jac[n_obs][k] = (up.depth_m - dn.depth_m) / (2 * h) / p.impacts[i].obs.depth_sigma_m;
          if (with_t)
            jac[n_obs + 1][k] = (up.duration_s - dn.duration_s) / (2 * h) /
                                *p.impacts[i].obs.duration_sigma_s;
        }
      }
      n_obs += with_t ? 2 : 1;
    }
    n_obs = std::min(n_obs, 64);
    double a = 0, b = 0, c = 0;   // J^T J
    for (int r = 0; r < n_obs; ++r) {
      a += jac[r][0] * jac[r][0];
      b += jac[r][0] * jac[r][1];
      c += jac[r][1] * jac[r][1];
    }
    const double tr = a + c, det = a * c - b * b;
    const double disc = std::sqrt(std::max(0.0, tr * tr / 4 - det));
    const double e_hi = tr / 2 + disc, e_lo = std::max(0.0, tr / 2 - disc);
    if (n_obs < 2 || !(e_lo > 1e-10 * e_hi)) {
      post.caveats.raise(
          util::Flag::degenerate,
          n_obs < 2
              ? "one depth cannot separate friction angle from bulk density (they enter "
                "through mu sqrt(rho_g / rho_p) and mu rho_g / rho_p); the 2-D posterior is a ridge "
                "bounded only by the prior. Add a duration or impacts at other Froude numbers"
              : "the observables' sensitivities to friction angle and bulk density "
                "are parallel at the MAP; the pair is not separated (a ridge bounded by the prior)");
    }
  }

  // Per impact at the nominal inputs: the depths the prior box reaches (depth falls as either
  // parameter rises, so the box's corners bound it) and whether its low corner has no arrest.
  {
    std::vector<double> lo_corner(m.dimension(), 0.0), hi_corner(m.dimension(), 0.0);
    for (int k = 0; k < nf; ++k) {
      lo_corner[k] = priors[k].lo;
      hi_corner[k] = priors[k].hi;
    }
    flag_model_reach(m, p, lo_corner, hi_corner, /*record_reach=*/false, post);
  }

  // Posterior predictive check over all coordinates.
  const int dof = observable_count(p) - nf;
  double chi2 = 0.0;
  if (dof >= 1) {
    std::vector<double> start(m.dimension(), 0.0);
    for (int k = 0; k < nf; ++k) start[k] = post.parameters[k].map;
    chi2 = least_chi2(m, start);
  }
  flag_inconsistency(chi2, dof, post);
  post.evaluations = m.evaluations() - evals_before + worker_evaluations();
  return post;
}

}  // namespace regolith::inversion
