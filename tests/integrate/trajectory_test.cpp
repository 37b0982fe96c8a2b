#include "regolith/integrate/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace regolith::integrate {
namespace {

// Invalid options are refused before any step, naming the field.
TEST(Trajectory, InvalidOptionsAreRefused) {
  auto accel = [](double, double) { return -1.0; };
  Options o;
  o.rtol = 0.0;
  try {
    trajectory(accel, 1.0, {}, o);
    FAIL() << "rtol = 0 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rtol must lie in (0, 1)"), std::string::npos) << e.what();
  }
  o = Options{};
  o.max_steps = 0;
  EXPECT_THROW(trajectory(accel, 1.0, {}, o), std::invalid_argument);
  EXPECT_NO_THROW(trajectory(accel, 1.0, {}, Options{}));
}

TEST(Trajectory, ConstantDecelerationHasExactStop) {
  // z'' = -2 from v0 = 3: stops at t = 1.5, z = 2.25.
  auto accel = [](double, double) { return -2.0; };
  const auto r = trajectory(accel, 3.0, {}, Options{});
  ASSERT_EQ(r.status, Termination::stopped);
  EXPECT_NEAR(r.t_end, 1.5, 1e-12);    // polynomial solution: dopri5 is exact, event to 1e-12
  EXPECT_NEAR(r.z_end, 2.25, 1e-12);
}

TEST(Trajectory, RestartsAtKinkAndStopsOnDensePrecision) {
  // a = 1 - 4 min(z/0.4, 1): the Eq. 12 law without drag. Linear branch is harmonic.
  auto accel = [](double z, double) { return 1.0 - 4.0 * std::min(z / 0.4, 1.0); };
  const double v0 = 2.0;
  const auto r = trajectory(accel, v0, {0.4}, Options{});
  ASSERT_EQ(r.status, Termination::stopped);
  EXPECT_EQ(r.restarts, 1);
  // Energy balance per unit mass: v0^2/2 + z = friction work = 4 * 0.4 / 2 + 4 (z - 0.4).
  const double z_expected = (v0 * v0 / 2.0 + 4.0 * 0.4 - 0.8) / 3.0;
  EXPECT_NEAR(r.z_end, z_expected, 1e-10);   // per-step rtol 1e-12, accumulated over ~100 steps
}

TEST(Trajectory, NeverMovedWhenHeldAtRest) {
  auto accel = [](double, double) { return -1.0; };
  const auto r = trajectory(accel, 0.0, {}, Options{});
  EXPECT_EQ(r.status, Termination::never_moved);
}

TEST(Trajectory, DepthLimitWhenNoArrest) {
  auto accel = [](double, double v) { return 0.5 - v * v; };
  Options o;
  o.z_max = 10.0;
  const auto r = trajectory(accel, 1.0, {}, o);
  EXPECT_EQ(r.status, Termination::depth_limit);
  EXPECT_NEAR(r.z_end, 10.0, 0.0);
}

TEST(Trajectory, StepCapGivesStatusNotHang) {
  auto accel = [](double, double) { return 0.0; };
  Options o;
  o.max_steps = 5;
  const auto r = trajectory(accel, 1.0, {}, o);
  EXPECT_EQ(r.status, Termination::step_cap);
  EXPECT_EQ(r.steps, 5);
}

TEST(Trajectory, NonFiniteRightHandSideIsRejectedNotAccepted) {
  // The RHS is NaN beyond z = 0.5: steps that reach there must be rejected, shrinking until the
  // step-size adjustment gives up, never accepted with a NaN state.
  auto accel = [](double z, double) { return z > 0.5 ? std::nan("") : -0.1; };
  const auto r = trajectory(accel, 1.0, {}, Options{});
  EXPECT_TRUE(r.status == Termination::step_failure || r.status == Termination::non_finite);
  EXPECT_TRUE(std::isfinite(r.z_end));
  EXPECT_LE(r.z_end, 0.5);
}

TEST(Trajectory, WatchedCrossingLocated) {
  // Harmonic: z'' = -z from v0 = 1: z = sin t, v = cos t. Watch z - 0.5: t = pi/6.
  auto accel = [](double z, double) { return -z; };
  auto watch = [](double z, double) { return std::array<double, 1>{z - 0.5}; };
  Options o;
  o.track_peak_deceleration = true;
  const auto r = trajectory(accel, 1.0, {}, o, watch, {}, [](const Sample&) {});
  ASSERT_EQ(r.status, Termination::stopped);
  EXPECT_NEAR(r.t_end, M_PI / 2, 1e-11);
  EXPECT_NEAR(r.watch_t[0], M_PI / 6, 1e-11);
  EXPECT_NEAR(r.peak_deceleration, 1.0, 1e-11);   // at z = 1
}

TEST(Trajectory, SamplesAtRequestedTimes) {
  auto accel = [](double z, double) { return -z; };
  std::vector<double> times{0.0, 0.5, 1.0};
  std::vector<Sample> got;
  trajectory(accel, 1.0, {}, Options{}, NoWatch{}, times, [&](const Sample& s) { got.push_back(s); });
  ASSERT_EQ(got.size(), 4u);   // three requested, one at the stop
  EXPECT_NEAR(got[1].z, std::sin(0.5), 1e-10);   // dense output is 4th order; steps are small
  EXPECT_NEAR(got[2].v, std::cos(1.0), 1e-10);
  EXPECT_NEAR(got[3].t, M_PI / 2, 1e-11);
}

TEST(Trajectory, KinkStateKeepsTheTolerance) {
  // a = 1 - 4 min(z/0.4, 1) - v^2 from v0 = 10 (the paper's fit at Fr 10 with H = 1): the step
  // that straddles the kink is retaken so that it ends there; the stop then agrees with the
  // exact regime II depth to about the tolerance, not to the straddling interpolant's ~1e-8.
  const double F = 4.0, H = 1.0, Z1 = 0.4, fr = 10.0;
  auto accel = [&](double z, double v) { return 1.0 - F * std::min(z / Z1, 1.0) - H * v * v; };
  Options o;
  o.rtol = 1e-10;
  o.atol = 1e-13;
  const auto r = trajectory(accel, fr, {Z1}, o);
  ASSERT_EQ(r.status, Termination::stopped);
  // Exact: u(Z1) from the linear-branch solution, then log1p form past Z1.
  const double k = F / Z1, b = 2 * H;
  const double a = 1 / H + k / (2 * H * H);
  const double u1 = (fr * fr - a) * std::exp(-b * Z1) + a - (k / H) * Z1;
  const double z_exact = Z1 + std::log1p(H * u1 / (F - 1)) / (2 * H);
  EXPECT_NEAR(r.z_end / z_exact, 1.0, 1e-9);   // rtol 1e-10 per step, ~100 steps
}

// Order: with a fixed step (tolerances so loose that no step is rejected), halving the step
// divides the global error of a 5th-order method by about 2^5.
TEST(Trajectory, ConvergenceOrderOfStepper) {
  using State = detail::State;
  auto rhs = [](const State& x, State& dxdt, double) {
    dxdt[0] = x[1];
    dxdt[1] = -x[0];
  };
  auto run = [&](int n) {
    detail::Dopri st;
    State x{0.0, 1.0};
    const double h = 1.0 / n;
    for (int i = 0; i < n; ++i) st.do_step(rhs, x, i * h, h);
    return std::fabs(x[0] - std::sin(1.0));
  };
  const double e1 = run(8), e2 = run(16), e3 = run(32);
  EXPECT_NEAR(std::log2(e1 / e2), 5.0, 0.3);   // asymptotic regime reached at h = 1/16
  EXPECT_NEAR(std::log2(e2 / e3), 5.0, 0.2);
}

}  // namespace
}  // namespace regolith::integrate
