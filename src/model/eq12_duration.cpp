#include "regolith/model/eq12_duration.h"

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/quadrature/tanh_sinh.hpp>
#include <boost/math/tools/roots.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "regolith/model/eq12_closed_form.h"
#include "regolith/model/scaled_kinetics.h"

namespace regolith::model {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// Adaptive Gauss-Kronrod (21 points, its embedded 10-point Gauss rule for the error estimate) on
// integrands that the substitutions below make smooth. A panel is bisected until |K21 - G10| is
// under kPanelTolerance of the integral's L1 norm. That estimate is the error of the lower-order
// rule, so the K21 value kept is better than it, but not always by its square: against the
// 50-digit reference of tests/model over 3,000 cases of the tested box with Fr down to 1e-6, the
// worst relative error was 1.4e-10 at 1e-8, 4.5e-11 at 1e-9 and 1.2e-11 at 1e-10 (tanh-sinh's
// 1e-11), for 15 % more work than at 1e-8. kMaxDepth bounds the bisection; a quadrature that still
// misses its tolerance there falls back to tanh-sinh.
constexpr double kPanelTolerance = 1e-10;
constexpr unsigned kMaxDepth = 12;
// Tanh-sinh, the fallback, stops when two successive levels differ by less than this; its true
// error is then about the square of that difference (observed worst 7e-16 at 1e-9).
constexpr double kTanhSinhTolerance = 1e-9;

template <class F>
double tanh_sinh_integral(F f, double a, double b) {
  // The abscissa tables are built once per thread (integrate() extends them lazily).
  thread_local boost::math::quadrature::tanh_sinh<double> quad(15);
  double err = 0.0;
  return quad.integrate(f, a, b, kTanhSinhTolerance, &err);
}

// int_a^b f. Tanh-sinh takes about 3x the time of Gauss-Kronrod on these integrands, so
// it is only the fallback, on the unsubstituted integrand g over [xa, xb].
template <class F, class G>
double smooth_integral(F f, double a, double b, G g, double xa, double xb) {
  if (!(b > a)) return 0.0;
  double err = 0.0, l1 = 0.0;
  const double value = boost::math::quadrature::gauss_kronrod<double, 21>::integrate(
      f, a, b, kMaxDepth, kPanelTolerance, &err, &l1);
  if (err <= kPanelTolerance * l1) return value;
  return tanh_sinh_integral(g, xa, xb);
}

// int_0^L dx / sqrt(u(x)) where x is the distance from one end of the interval, u(0) = u0 and
// du/dx = b there. After x = (rho^2 - u0) / b, u ~ rho^2 near that end, so the integrand
// (2 rho / b) / sqrt(u) stays smooth however small u0 is: it removes the 1/sqrt singularity
// when u0 = 0 and the near one (a feature of width u0 / b, which a fixed rule steps over)
// when u0 is small. Where u does not grow away from the end, or grows by less than u0 over the
// side (b L <= u0: the feature is wider than the side, and rho^2 - u0 would cancel), there is
// nothing to remove and x = w^2 serves.
template <class U>
double side_time(U u_of_x, double u0, double b, double L) {
  auto plain = [&](double x) { return 1.0 / std::sqrt(std::max(u_of_x(x), 1e-300)); };
  if (b > 0.0 && b * L > u0) {
    auto f = [&](double rho) {
      const double x = (rho * rho - u0) / b;
      if (!(x > 0.0)) return u0 == 0.0 ? 2.0 / b : 2.0 * rho / (b * std::sqrt(u0));
      return 2.0 * rho / (b * std::sqrt(std::max(u_of_x(x), 1e-300)));
    };
    return smooth_integral(f, std::sqrt(u0), std::sqrt(u0 + b * L), plain, 0.0, L);
  }
  auto f = [&](double w) {
    const double x = w * w;
    return x == 0.0 ? 0.0 : 2.0 * w / std::sqrt(std::max(u_of_x(x), 1e-300));
  };
  return smooth_integral(f, 0.0, std::sqrt(L), plain, 0.0, L);
}

// The linear-friction branch from the surface to z_end, where u(z_end) = u_end.
struct LinearBranch {
  double fr2, k, H, z_end, u_end, c0, s_b;

  LinearBranch(const ScaledDrag& d, double froude, double z_end_, double u_end_)
      : fr2(froude * froude), k(d.F / d.Z1), H(d.H), z_end(z_end_), u_end(u_end_) {
    c0 = k * z_end - 1.0;
    // Backward form over s <= s_b keeps 2 H s <= 1, where its terms stay O(u).
    s_b = std::min(0.5 * z_end, 0.5 / H);
  }
  double z_mid() const { return z_end - s_b; }
  double u_fwd(double z) const { return kinetics::u_forward(z, fr2, k, H); }
  double u_bwd(double s) const { return kinetics::u_backward(s, u_end, c0, k, H); }
  // u at depth z = z_end - s, from the form that has full relative precision there.
  double u_at(double z, double s) const { return (s > 0.0 && s <= s_b) ? u_bwd(s) : u_fwd(z); }
  // du/ds, s measured back from depth z toward the surface, where u = u_z: 2 (k z - 1 + H u).
  double slope_back(double z, double u_z) const { return 2.0 * (k * z - 1.0 + H * u_z); }

  // Time from the surface to z_b <= z_end, t = int_0^z_b dz / sqrt(u), by side_time from each
  // end (the singular points are the ends: z_end in regime I, the surface when Fr = 0). When
  // Fr^2 > z_b the surface's near-singular point (u ~ Fr^2 + 2 z) lies more than z_b / 2 away,
  // and one side over the whole branch needs fewer panels. At z_b = z_end the points next to the
  // end use the backward form.
  double time_to(double z_b) const {
    if (!(z_b > 0.0)) return 0.0;
    const bool at_end = z_b == z_end;
    const double u_b = at_end ? u_end : u_fwd(z_b);
    auto back_from_z_b = [this, z_b, at_end](double s) {
      return at_end ? u_at(z_b - s, s) : u_fwd(z_b - s);
    };
    const double slope_b = slope_back(z_b, u_b);
    if (fr2 > z_b) return side_time(back_from_z_b, u_b, slope_b, z_b);
    const double z_split = 0.5 * z_b;
    auto from_surface = [this, at_end](double z) {
      return at_end ? u_at(z, z_end - z) : u_fwd(z);
    };
    return side_time(from_surface, fr2, 2.0 * (1.0 - H * fr2), z_split) +
           side_time(back_from_z_b, u_b, slope_b, z_b - z_split);
  }
  double total_time() const { return time_to(z_end); }

  // Time over the last s_v of the branch.
  double tail_time(double s_v) const {
    return side_time([this](double s) { return u_bwd(s); }, u_end, slope_back(z_end, u_end), s_v);
  }
};

LinearBranch branch_of(const ScaledDrag& d, double froude, double* u1_out) {
  const double u1 = speed2_at_z1_scaled(d, froude);
  *u1_out = u1;
  if (u1 > 0.0) return LinearBranch(d, froude, d.Z1, u1);
  return LinearBranch(d, froude, depth_regime1_scaled(d, froude), 0.0);
}

// Time from speed v_a down to v_b < v_a under constant friction F > 1 and drag H.
double constant_friction_time(const ScaledDrag& d, double v_a, double v_b) {
  const double fm1 = d.F - 1.0;
  const double sigma = std::sqrt(d.H / fm1);
  const double a = v_a * sigma, b = v_b * sigma;
  // atan(a) - atan(b) = atan((a - b) / (1 + a b)) for a, b >= 0; atan(x)/x keeps H -> 0 exact.
  const double x = (a - b) / (1.0 + a * b);
  const double atan_over_x = x < 1e-8 ? 1.0 - x * x / 3.0 : std::atan(x) / x;
  return (v_a - v_b) / (1.0 + a * b) / fm1 * atan_over_x;
}
}  // namespace

Durations durations_scaled(const ScaledDrag& d, double froude, double vstar) {
  if (d.F <= 1.0) return {kInf, kInf};
  double u1 = 0.0;
  const LinearBranch br = branch_of(d, froude, &u1);
  const double z_mid = br.z_mid();
  const double t_branch = br.total_time();
  Durations out;
  out.t_stop = u1 > 0.0 ? t_branch + constant_friction_time(d, std::sqrt(u1), 0.0) : t_branch;

  const double vs2 = vstar * vstar;
  const double z_peak = std::min(speed_peak_depth_scaled(d, froude), br.z_end);
  const double u_peak = z_peak == 0.0 ? froude * froude : br.u_fwd(z_peak);
  if (u_peak <= vs2) {
    out.t_vstar = br.time_to(z_peak);
  } else if (u1 >= vs2) {
    // The speed falls through vstar under constant friction, past Z1.
    out.t_vstar = t_branch + constant_friction_time(d, std::sqrt(u1), vstar);
  } else {
    // The crossing lies in the linear branch, where u decreases from z_peak to z_end.
    boost::math::tools::eps_tolerance<double> tol(52);
    boost::uintmax_t iters = 200;
    if (z_mid <= z_peak || br.u_bwd(br.s_b) >= vs2) {
      const double s_hi = std::min(br.s_b, br.z_end - z_peak);
      auto f = [&](double s) { return br.u_bwd(s) - vs2; };
      const auto r =
          boost::math::tools::toms748_solve(f, 0.0, s_hi, br.u_end - vs2, f(s_hi), tol, iters);
      // Close to the end: the branch time less the short tail from s_v back to the end.
      out.t_vstar = t_branch - br.tail_time(0.5 * (r.first + r.second));
    } else {
      auto f = [&](double z) { return br.u_fwd(z) - vs2; };
      const auto r =
          boost::math::tools::toms748_solve(f, z_peak, z_mid, u_peak - vs2, f(z_mid), tol, iters);
      out.t_vstar = br.time_to(0.5 * (r.first + r.second));
    }
  }
  return out;
}

double duration_scaled(const ScaledDrag& d, double froude) {
  if (d.F <= 1.0) return kInf;
  double u1 = 0.0;
  const LinearBranch br = branch_of(d, froude, &u1);
  double t = br.total_time();
  if (u1 > 0.0) t += constant_friction_time(d, std::sqrt(u1), 0.0);
  return t;
}

double duration_vstar_scaled(const ScaledDrag& d, double froude, double vstar) {
  return durations_scaled(d, froude, vstar).t_vstar;
}

}  // namespace regolith::model
