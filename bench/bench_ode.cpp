// One Eq. 12 trajectory to v = 0 by the project's integrator (integrate::trajectory, restart at
// the kink z = Z1) against plain peers written here:
//   - plain_dopri5: Odeint make_dense_output(atol, rtol, runge_kutta_dopri5<std::array<double,2>>)
//     stepped until v changes sign, v = 0 located by TOMS 748 on calc_state; the kink is left to
//     the min() in the right-hand side (no restart);
//   - rk4_fixed: classical RK4 (Odeint runge_kutta4) at a fixed step, v = 0 located on the cubic
//     Hermite interpolant of the last step (for the work-precision chart).
// Every run is the paper's fit, ScaledDrag{4.07, 1.66, 0.4}, in scaled units (for
// trajectory_eq12() the same law in SI, through fit_drag()), and its depth is compared with the
// closed form depth_scaled().

#include <benchmark/benchmark.h>

#include <boost/math/tools/roots.hpp>
#include <boost/numeric/odeint.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "regolith/integrate/trajectory.h"
#include "regolith/model/eq12_closed_form.h"
#include "regolith/model/parameters.h"
#include "regolith/model/prediction.h"

#include "ode_runs.h"

namespace regolith_bench {

using regolith::model::ScaledDrag;
using State = std::array<double, 2>;


namespace {
struct Eq12Accel {
  double F, H, Z1;
  double operator()(double z, double v) const {
    return 1.0 - F * std::min(z / Z1, 1.0) - H * v * v;
  }
};
constexpr double kInitialStep = 1e-4;   // the same first step for ours and the peer
constexpr double kTimeCap = 1e3;        // [scaled time]: a guard, never reached by these cases
}  // namespace

RunResult run_ours(const ScaledDrag& d, double froude, double rtol, double atol) {
  regolith::integrate::Options opt;
  opt.rtol = rtol;
  opt.atol = atol;
  opt.initial_step = kInitialStep;
  const Eq12Accel accel{d.F, d.H, d.Z1};
  const auto r = regolith::integrate::trajectory(accel, froude, {d.Z1}, opt);
  RunResult out;
  if (r.status == regolith::integrate::Termination::stopped) {
    out.z_stop = r.z_end;
    out.t_stop = r.t_end;
  }
  out.steps = r.steps;
  return out;
}

RunResult run_plain_dopri5(const ScaledDrag& d, double froude, double rtol, double atol) {
  namespace odeint = boost::numeric::odeint;
  const Eq12Accel accel{d.F, d.H, d.Z1};
  auto rhs = [&accel](const State& x, State& dxdt, double) {
    dxdt[0] = x[1];
    dxdt[1] = accel(x[0], x[1]);
  };
  auto stepper = odeint::make_dense_output(atol, rtol, odeint::runge_kutta_dopri5<State>());
  stepper.initialize(State{0.0, froude}, 0.0, kInitialStep);
  RunResult out;
  while (stepper.current_time() < kTimeCap) {
    const auto span = stepper.do_step(rhs);
    ++out.steps;
    const double v0 = stepper.previous_state()[1], v1 = stepper.current_state()[1];
    if (v0 > 0.0 && v1 <= 0.0) {
      double t_stop = span.second;
      if (v1 != 0.0) {
        auto v_at = [&stepper](double t) {
          State x;
          stepper.calc_state(t, x);
          return x[1];
        };
        boost::uintmax_t iters = 100;
        const auto r = boost::math::tools::toms748_solve(
            v_at, span.first, span.second, v0, v1,
            boost::math::tools::eps_tolerance<double>(std::numeric_limits<double>::digits - 2),
            iters);
        t_stop = 0.5 * (r.first + r.second);
      }
      State x;
      stepper.calc_state(t_stop, x);
      out.z_stop = x[0];
      out.t_stop = t_stop;
      return out;
    }
  }
  return out;
}

RunResult run_rk4_fixed(const ScaledDrag& d, double froude, double dt) {
  namespace odeint = boost::numeric::odeint;
  const Eq12Accel accel{d.F, d.H, d.Z1};
  auto rhs = [&accel](const State& x, State& dxdt, double) {
    dxdt[0] = x[1];
    dxdt[1] = accel(x[0], x[1]);
  };
  odeint::runge_kutta4<State> stepper;
  State x{0.0, froude};
  double t = 0.0;
  RunResult out;
  while (t < kTimeCap) {
    const State x0 = x;
    stepper.do_step(rhs, x, t, dt);
    ++out.steps;
    if (x0[1] > 0.0 && x[1] <= 0.0) {
      // Cubic Hermite interpolant over the step, from the states and their derivatives.
      const double a0 = accel(x0[0], x0[1]), a1 = accel(x[0], x[1]);
      auto hermite = [dt](double s, double y0, double y1, double dy0, double dy1) {
        const double h00 = (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s), h10 = s * (1.0 - s) * (1.0 - s);
        const double h01 = s * s * (3.0 - 2.0 * s), h11 = s * s * (s - 1.0);
        return h00 * y0 + h10 * dt * dy0 + h01 * y1 + h11 * dt * dy1;
      };
      double s = 1.0;
      if (x[1] != 0.0) {
        boost::uintmax_t iters = 100;
        const auto r = boost::math::tools::toms748_solve(
            [&](double si) { return hermite(si, x0[1], x[1], a0, a1); }, 0.0, 1.0, x0[1], x[1],
            boost::math::tools::eps_tolerance<double>(std::numeric_limits<double>::digits - 2),
            iters);
        s = 0.5 * (r.first + r.second);
      }
      out.z_stop = hermite(s, x0[0], x[0], x0[1], x[1]);
      out.t_stop = t + s * dt;
      return out;
    }
    t += dt;
  }
  return out;
}

namespace {

constexpr ScaledDrag kPaperFit{4.07, 1.66, 0.4};
constexpr double kRtol = 1e-10, kAtol = 1e-13;

double rel_err(double z, double ref) { return std::fabs(z - ref) / ref; }

void BM_trajectory_ours(benchmark::State& state) {
  const double fr = static_cast<double>(state.range(0));
  RunResult r;
  for (auto _ : state) {
    r = run_ours(kPaperFit, fr, kRtol, kAtol);
    benchmark::DoNotOptimize(r);
  }
  state.counters["depth_rel_err"] = rel_err(r.z_stop, regolith::model::depth_scaled(kPaperFit, fr));
  state.counters["steps"] = static_cast<double>(r.steps);
  state.SetLabel("Fr " + std::to_string(state.range(0)));
}
BENCHMARK(BM_trajectory_ours)->Arg(1)->Arg(3)->Arg(10)->Unit(benchmark::kMicrosecond);

void BM_trajectory_plain_dopri5(benchmark::State& state) {
  const double fr = static_cast<double>(state.range(0));
  RunResult r;
  for (auto _ : state) {
    r = run_plain_dopri5(kPaperFit, fr, kRtol, kAtol);
    benchmark::DoNotOptimize(r);
  }
  state.counters["depth_rel_err"] = rel_err(r.z_stop, regolith::model::depth_scaled(kPaperFit, fr));
  state.counters["steps"] = static_cast<double>(r.steps);
  state.SetLabel("Fr " + std::to_string(state.range(0)));
}
BENCHMARK(BM_trajectory_plain_dopri5)->Arg(1)->Arg(3)->Arg(10)->Unit(benchmark::kMicrosecond);

// What `predict --trajectory` costs: trajectory_eq12() with 200 samples at the default ODE
// tolerances (1 kg, 10 cm sphere, 9.81 m/s^2, fit path: the same scaled law), next to one
// trajectory by integrate::trajectory at those tolerances.
void BM_trajectory_ours_default_tol(benchmark::State& state) {
  const double fr = static_cast<double>(state.range(0));
  const regolith::integrate::Options def;
  RunResult r;
  for (auto _ : state) {
    r = run_ours(kPaperFit, fr, def.rtol, def.atol);
    benchmark::DoNotOptimize(r);
  }
  state.counters["depth_rel_err"] = rel_err(r.z_stop, regolith::model::depth_scaled(kPaperFit, fr));
  state.counters["steps"] = static_cast<double>(r.steps);
  state.SetLabel("Fr " + std::to_string(state.range(0)));
}
BENCHMARK(BM_trajectory_ours_default_tol)->Arg(1)->Arg(3)->Arg(10)->Unit(benchmark::kMicrosecond);

void BM_trajectory_eq12_200_samples(benchmark::State& state) {
  const double fr = static_cast<double>(state.range(0));
  regolith::model::Projectile p;
  p.mass_kg = 1.0;
  p.diameter_m = 0.1;
  const regolith::model::Eq12Drag d = regolith::model::fit_drag(p, 9.81);
  for (auto _ : state) {
    auto tr = regolith::model::trajectory_eq12(d, fr, 200);
    benchmark::DoNotOptimize(tr);
  }
  state.SetLabel("Fr " + std::to_string(state.range(0)));
}
BENCHMARK(BM_trajectory_eq12_200_samples)->Arg(1)->Arg(3)->Arg(10)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace regolith_bench
