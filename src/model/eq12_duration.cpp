#include "regolith/model/eq12_duration.h"

#include <boost/math/quadrature/gauss.hpp>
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
// Tanh-sinh stops when two successive levels differ by less than this relative amount; its
// true error is then about the square of that difference, so 1e-9 still leaves the 1e-10 target
// met by orders of magnitude (observed worst 7e-16 against the 50-digit reference of
// tests/model over the whole tested box; 1e-8 already lets 2e-14 through).
constexpr double kQuadratureTolerance = 1e-9;

// f is called as f(x) or f(x, xc) with xc the signed distance to the nearest end (negative near a).
template <class F>
double tanh_sinh_integral(F f, double a, double b) {
  if (!(b > a)) return 0.0;
  // The abscissa tables are built once per thread (integrate() extends them lazily).
  thread_local boost::math::quadrature::tanh_sinh<double> quad(15);
  double err = 0.0;
  return quad.integrate(f, a, b, kQuadratureTolerance, &err);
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
  double forward_time(double z0, double z1) const {
    return tanh_sinh_integral([this](double z) { return 1.0 / std::sqrt(std::max(u_fwd(z), 1e-300)); },
                              z0, z1);
  }
  double backward_time(double s0, double s1) const {
    return tanh_sinh_integral([this](double s) { return 1.0 / std::sqrt(std::max(u_bwd(s), 1e-300)); },
                              s0, s1);
  }
  // Time over the last s_v of the branch, where v < v*. In regime I (u_end = 0) the substitution
  // s = w^2 turns 1/sqrt(u) ~ 1/sqrt(2 c0 s) into the smooth 2 / sqrt(u / w^2), which a 20-point
  // Gauss-Legendre rule integrates to rounding (u changes by under 1e-4 over the tail); tanh-sinh
  // would spend 74 evaluations or more on it. Otherwise the general quadrature.
  double tail_time(double s_v) const {
    if (u_end != 0.0) return backward_time(0.0, s_v);
    auto f = [this](double w) {
      if (w == 0.0) return 2.0 / std::sqrt(2.0 * c0);
      return 2.0 * w / std::sqrt(std::max(u_bwd(w * w), 1e-300));
    };
    return boost::math::quadrature::gauss<double, 20>::integrate(f, 0.0, std::sqrt(s_v));
  }

  // Time over the whole branch in one quadrature: points within s_b of its end use the
  // backward form at s = xc, the exact distance the quadrature hands over.
  double total_time() const {
    return tanh_sinh_integral(
        [this](double z, double zc) {
          const double u = (zc > 0.0 && zc <= s_b) ? u_bwd(zc) : u_fwd(z);
          return 1.0 / std::sqrt(std::max(u, 1e-300));
        },
        0.0, z_end);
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
    out.t_vstar = br.forward_time(0.0, z_peak);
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
      out.t_vstar = br.forward_time(0.0, 0.5 * (r.first + r.second));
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
