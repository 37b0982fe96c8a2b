// Adaptive trajectory of a projectile in a bed: z'' = a(z, z') with z, v downward, integrated by
// Dormand-Prince 5(4) with dense output (Boost.Odeint) until the first v = 0 after motion starts.
//
// The caller works in scaled units (lengths in D, times in sqrt(D/g), accelerations in g), so one
// tolerance serves every gravity. Depths where a(z, v) has a kink are passed in: the integrator
// stops on each one and restarts there, so every step sees a smooth right-hand side and keeps its
// order. Events are located by root finding (TOMS 748) on the dense output.
#pragma once

#include <boost/numeric/odeint.hpp>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/roots.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace regolith::integrate {

struct Options {
  double rtol = 1e-12;               // relative tolerance per step
  double atol = 1e-15;               // absolute tolerance per step [scaled units]
  double initial_step = 1e-4;        // [scaled time]
  long max_steps = 1'000'000;        // accepted steps before giving up (Odeint itself gives up
                                     // after 500 rejections in a row: step_failure)
  double t_max = std::numeric_limits<double>::infinity();   // [scaled time]
  double z_max = std::numeric_limits<double>::infinity();   // [scaled depth]
  // Track the peak deceleration (costs a dense-output evaluation and three of a(z, v) per step).
  bool track_peak_deceleration = false;

  // Empty when valid, else a message naming the field; trajectory() throws std::invalid_argument
  // with it.
  std::string check() const;
};

enum class Termination {
  stopped,        // v fell to 0 at t_end (located to full precision on the dense output)
  never_moved,    // v = 0 at t = 0 and a(0, 0) <= 0: the projectile rests where it was released
  depth_limit,    // z reached Options::z_max while still moving (no arrest within the limit)
  time_limit,     // t reached Options::t_max while still moving
  step_cap,       // Options::max_steps used up
  step_failure,   // the step size could not be reduced to meet the tolerance
  non_finite,     // the state became NaN or infinite
};
const char* termination_name(Termination t);

struct Sample {
  double t, z, v, a;   // [scaled]
};

template <std::size_t N>
struct Result {
  Termination status = Termination::step_failure;
  double t_end = 0.0, z_end = 0.0, v_end = 0.0;   // [scaled]
  long steps = 0;        // accepted steps
  long restarts = 0;     // restarts at kinks
  // max of -a [scaled], when Options::track_peak_deceleration is set
  double peak_deceleration = -std::numeric_limits<double>::infinity();
  // For each watched function g_i(z, v): the first time it crosses from < 0 to >= 0, and the
  // state there; infinity when it never does.
  std::array<double, N> watch_t, watch_z, watch_v;
  Result() {
    watch_t.fill(std::numeric_limits<double>::infinity());
    watch_z.fill(std::numeric_limits<double>::infinity());
    watch_v.fill(std::numeric_limits<double>::infinity());
  }
};

// No watched functions.
struct NoWatch {
  std::array<double, 0> operator()(double, double) const { return {}; }
};

namespace detail {

using State = std::array<double, 2>;

// Odeint's default checker lets a NaN error estimate pass as a success (NaN > 1 is false);
// here a non-finite estimate is a rejected step.
struct NanRejectingErrorChecker
    : boost::numeric::odeint::default_error_checker<double, boost::numeric::odeint::array_algebra,
                                                    boost::numeric::odeint::default_operations> {
  using Base = boost::numeric::odeint::default_error_checker<
      double, boost::numeric::odeint::array_algebra, boost::numeric::odeint::default_operations>;
  using Base::Base;
  template <class S, class D, class E, class T>
  double error(const S& x_old, const D& dxdt_old, E& x_err, T dt) const {
    const double e = Base::error(x_old, dxdt_old, x_err, dt);
    return std::isfinite(e) ? e : std::numeric_limits<double>::max();
  }
  template <class S, class D, class E, class T>
  double error(boost::numeric::odeint::array_algebra& alg, const S& x_old, const D& dxdt_old,
               E& x_err, T dt) const {
    const double e = Base::error(alg, x_old, dxdt_old, x_err, dt);
    return std::isfinite(e) ? e : std::numeric_limits<double>::max();
  }
};

// Odeint's step-size controller with its formulas unchanged, but the factor error^(-1/order)
// taken in single precision: a step factor needs three digits, and the double-precision pow
// was 5 % of the whole integration's instructions.
struct StepAdjuster : boost::numeric::odeint::default_step_adjuster<double, double> {
  using Base = boost::numeric::odeint::default_step_adjuster<double, double>;
  using Base::Base;
  static double factor(double error, double exponent) {
    return static_cast<double>(std::pow(static_cast<float>(error), static_cast<float>(exponent)));
  }
  double decrease_step(double dt, double error, int error_order) const {
    dt *= std::max(0.9 * factor(error, -1.0 / (error_order - 1)), 0.2);
    if (m_max_dt != 0.0) dt = boost::numeric::odeint::detail::min_abs(dt, m_max_dt);
    return dt;
  }
  double increase_step(double dt, double error, int stepper_order) const {
    if (error < 0.5) {
      error = std::max(std::pow(5.0, -stepper_order), error);
      dt *= 0.9 * factor(error, -1.0 / stepper_order);
      if (m_max_dt != 0.0) dt = boost::numeric::odeint::detail::min_abs(dt, m_max_dt);
    }
    return dt;
  }
};

using Dopri = boost::numeric::odeint::runge_kutta_dopri5<State, double, State, double,
                                                         boost::numeric::odeint::array_algebra>;
using Controlled =
    boost::numeric::odeint::controlled_runge_kutta<Dopri, NanRejectingErrorChecker, StepAdjuster>;
using Dense = boost::numeric::odeint::dense_output_runge_kutta<Controlled>;

// One Dormand-Prince step from (t0, x0) whose end lies on depth z_target, its size found by
// Newton's method (dz/dh = v at the end) from the guess h. Returns the step size and end state.
template <class Rhs>
std::pair<double, State> step_to_depth(const Rhs& rhs, const State& x0, double t0, double h,
                                       double z_target) {
  Dopri st;
  State dxdt0, x, dxdt;
  rhs(x0, dxdt0, t0);
  for (int i = 0; i < 8; ++i) {
    st.do_step(rhs, x0, dxdt0, t0, x, dxdt, h);
    const double g = x[0] - z_target;
    if (std::fabs(g) <= 4.0 * std::numeric_limits<double>::epsilon() * std::fabs(z_target) ||
        !(x[1] > 0.0))
      break;
    h -= g / x[1];
  }
  return {h, x};
}

}  // namespace detail

// Integrates from z = 0, v = v0 >= 0 at t = 0. `kinks` are the depths > 0 where `accel` is not
// smooth, in any order. `watch(z, v)` returns an array of functions whose first upward zero
// crossings are located (see Result). `on_sample(Sample)` is called for each time in
// `sample_times` (sorted, scaled) that falls before the end, and once at the end.
template <class Accel, class Watch, class OnSample>
auto trajectory(const Accel& accel, double v0, std::vector<double> kinks, const Options& opt,
                const Watch& watch, const std::vector<double>& sample_times, OnSample&& on_sample) {
  using detail::State;
  if (const std::string bad = opt.check(); !bad.empty())
    throw std::invalid_argument("integrate options: " + bad);
  constexpr std::size_t N = std::tuple_size<decltype(watch(0.0, 0.0))>::value;
  Result<N> res;
  std::sort(kinks.begin(), kinks.end());
  auto next_kink = [&](double z) {
    for (double k : kinks)
      if (k > z) return k;
    return std::numeric_limits<double>::infinity();
  };
  auto rhs = [&accel](const State& x, State& dxdt, double) {
    dxdt[0] = x[1];
    dxdt[1] = accel(x[0], x[1]);
  };
  std::size_t next_sample = 0;
  auto emit_until = [&](double t_hi, auto&& state_at) {
    while (next_sample < sample_times.size() && sample_times[next_sample] < t_hi) {
      const double ts = sample_times[next_sample++];
      State xs = state_at(ts);
      on_sample(Sample{ts, xs[0], xs[1], accel(xs[0], xs[1])});
    }
  };
  auto finish = [&](Termination status, double t, const State& x) {
    res.status = status;
    res.t_end = t;
    res.z_end = x[0];
    res.v_end = x[1];
    on_sample(Sample{t, x[0], x[1], status == Termination::stopped ||
                                            status == Termination::never_moved
                                        ? 0.0
                                        : accel(x[0], x[1])});
    return res;
  };

  State x{0.0, v0};
  double t = 0.0;
  if (v0 == 0.0 && accel(0.0, 0.0) <= 0.0) return finish(Termination::never_moved, 0.0, x);

  detail::Dense stepper(detail::Controlled(detail::NanRejectingErrorChecker(opt.atol, opt.rtol)));
  stepper.initialize(x, t, opt.initial_step);
  double kink = next_kink(0.0);
  boost::math::tools::eps_tolerance<double> tol(std::numeric_limits<double>::digits - 2);

  // Set after a step that straddled a kink was discarded: the retaken step ends on the kink.
  bool retaking = false;
  while (true) {
    if (res.steps >= opt.max_steps) return finish(Termination::step_cap, t, x);
    std::pair<double, double> span;
    try {
      span = stepper.do_step(rhs);
    } catch (const boost::numeric::odeint::step_adjustment_error&) {
      return finish(Termination::step_failure, t, x);
    }
    ++res.steps;
    const double t0 = span.first, t1 = span.second;
    const State& x0 = stepper.previous_state();
    const State& x1 = stepper.current_state();
    if (!std::isfinite(x1[0] + x1[1] + t1))   // a NaN or infinity anywhere poisons the sum
      return finish(Termination::non_finite, t0, x0);
    auto dense_at = [&](double ts) {
      State xs;
      stepper.calc_state(ts, xs);
      return xs;
    };
    auto locate = [&](auto&& g, double g0, double g1) {
      boost::uintmax_t iters = 100;
      const auto r = boost::math::tools::toms748_solve(g, t0, t1, g0, g1, tol, iters);
      return 0.5 * (r.first + r.second);
    };

    // Earliest event inside (t0, t1]: stop (v falls through 0), kink, depth or time limit.
    enum class Ev { none, stop, kink, zlim, tlim } ev = Ev::none;
    double t_ev = t1;
    if (x0[1] > 0.0 && x1[1] <= 0.0) {
      t_ev = x1[1] == 0.0 ? t1 : locate([&](double ts) { return dense_at(ts)[1]; }, x0[1], x1[1]);
      ev = Ev::stop;
    }
    const bool on_kink = retaking && std::fabs(x1[0] - kink) <= 1e-12 * kink;
    retaking = false;
    auto consider_depth = [&](double zc, Ev kind) {
      if (x0[0] < zc && x1[0] >= zc) {
        const double te = x1[0] == zc ? t1
                                      : locate([&](double ts) { return dense_at(ts)[0] - zc; },
                                               x0[0] - zc, x1[0] - zc);
        if (te < t_ev || ev == Ev::none) {
          t_ev = te;
          ev = kind;
        }
      }
    };
    if (on_kink) {
      if (ev == Ev::none) ev = Ev::kink;
    } else {
      consider_depth(kink, Ev::kink);
      if (ev == Ev::kink) {
        // The step's stages were partly evaluated past the kink, so its interpolant is off by
        // more than the tolerance there. Discard it and take it again from t0, sized (Newton on
        // the step size) so that it ends on the kink; nothing has read this step yet.
        const double h = detail::step_to_depth(rhs, x0, t0, t_ev - t0, kink).first;
        stepper.initialize(x0, t0, h);
        retaking = true;
        continue;
      }
    }
    if (opt.z_max != std::numeric_limits<double>::infinity()) consider_depth(opt.z_max, Ev::zlim);
    if (t1 >= opt.t_max && (ev == Ev::none || t_ev > opt.t_max)) {
      t_ev = opt.t_max;
      ev = Ev::tlim;
    }

    // Watched crossings within [t0, t_ev].
    {
      const auto w0 = watch(x0[0], x0[1]);
      const auto w1 = watch(x1[0], x1[1]);
      for (std::size_t i = 0; i < N; ++i) {
        if (res.watch_t[i] != std::numeric_limits<double>::infinity()) continue;
        if (w0[i] < 0.0 && w1[i] >= 0.0) {
          const double tw =
              w1[i] == 0.0 ? t1
                           : locate([&](double ts) {
                               const State xs = dense_at(ts);
                               return watch(xs[0], xs[1])[i];
                             }, w0[i], w1[i]);
          if (tw > t_ev) continue;   // past the end of the motion
          const State xw = dense_at(tw);
          res.watch_t[i] = tw;
          res.watch_z[i] = xw[0];
          res.watch_v[i] = xw[1];
        }
      }
    }
    // Peak deceleration over [t0, t_ev]: the ends, and a golden-section search where the midpoint
    // rises above both (an interior maximum).
    auto track_peak = [&](double t_hi, const State& x_hi) {
      if (!opt.track_peak_deceleration) return;
      auto decel = [&](double ts) {
        const State xs = dense_at(ts);
        return -accel(xs[0], xs[1]);
      };
      const double d0 = -accel(x0[0], x0[1]), d1 = -accel(x_hi[0], x_hi[1]);
      double best = std::max(d0, d1);
      if (t_hi > t0 && decel(0.5 * (t0 + t_hi)) > best) {
        const auto r = boost::math::tools::brent_find_minima(
            [&](double ts) { return -decel(ts); }, t0, t_hi, std::numeric_limits<double>::digits / 2);
        best = std::max(best, -r.second);
      }
      res.peak_deceleration = std::max(res.peak_deceleration, best);
    };

    if (ev == Ev::none) {
      track_peak(t1, x1);
      emit_until(t1, dense_at);
      t = t1;
      x = x1;
      continue;
    }
    emit_until(t_ev, dense_at);
    State xe = ev == Ev::kink && t_ev == t1 ? x1 : dense_at(t_ev);
    if (ev == Ev::stop) xe[1] = 0.0;
    if (ev == Ev::kink) xe[0] = kink;   // snap: the branch switch happens exactly at the kink
    track_peak(t_ev, xe);
    switch (ev) {
      case Ev::stop:
        return finish(Termination::stopped, t_ev, xe);
      case Ev::zlim:
        xe[0] = opt.z_max;
        return finish(Termination::depth_limit, t_ev, xe);
      case Ev::tlim:
        return finish(Termination::time_limit, t_ev, xe);
      case Ev::kink:
      default:
        t = t_ev;
        x = xe;
        ++res.restarts;
        stepper.initialize(x, t, std::max(stepper.current_time_step(), 1e-3 * opt.initial_step));
        kink = next_kink(kink);
        break;
    }
  }
}

// Same, with no watched functions and no samples.
template <class Accel>
auto trajectory(const Accel& accel, double v0, std::vector<double> kinks, const Options& opt) {
  return trajectory(accel, v0, std::move(kinks), opt, NoWatch{}, std::vector<double>{},
                    [](const Sample&) {});
}

}  // namespace regolith::integrate
