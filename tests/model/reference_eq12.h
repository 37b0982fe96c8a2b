// An independent high-precision reference for the Eq. 12 closed forms, for tests only.
//
// It uses the printed kinetic-energy forms (paper Eq. A.8, Eq. 4 with exp(2 h z_1 / m)) in
// 50-digit arithmetic, where their cancellation (up to ~16 digits at h' = 1e-8 m) is harmless;
// roots by plain bisection; durations by Gauss-Kronrod after the substitutions z = (r^2 - Fr^2) / 2
// and z = z_e - w^2, which remove the 1/sqrt end singularities. Nothing here is shared with the
// production code (no Lambert W, no rewritten forms; its own rule, 31 points, and substitutions).
#pragma once

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/multiprecision/cpp_bin_float.hpp>

#include <limits>

#include "regolith/model/parameters.h"

namespace regolith::model::test {

using Real = boost::multiprecision::cpp_bin_float_50;

struct ReferenceEq12 {
  Real F, H, Z1, fr2, k, a;

  ReferenceEq12(const ScaledDrag& d, double froude)
      : F(d.F), H(d.H), Z1(d.Z1), fr2(Real(froude) * Real(froude)) {
    k = F / Z1;
    a = 1 / H + k / (2 * H * H);   // particular solution's constant (Eq. A.8 scaled by m g D / 2)
  }
  // u = v^2 in the linear branch, printed form.
  Real u_linear(const Real& z) const { return (fr2 - a) * exp(-2 * H * z) + a - (k / H) * z; }
  Real u1() const { return u_linear(Z1); }
  // Past Z1, constant friction.
  Real u_const(const Real& z) const {
    const Real c = (F - 1) / H;
    return (u1() + c) * exp(-2 * H * (z - Z1)) - c;
  }
  Real accel_linear(const Real& z) const { return 1 - k * z - H * u_linear(z); }

  template <class G>
  static Real bisect(G g, Real lo, Real hi) {   // g(lo) > 0 >= g(hi)
    for (int i = 0; i < 200 && hi - lo > Real("1e-48") * hi; ++i) {
      const Real mid = (lo + hi) / 2;
      (g(mid) > 0 ? lo : hi) = mid;
    }
    return (lo + hi) / 2;
  }

  bool passes_z1() const { return u1() > 0; }
  Real z_peak() const {
    if (accel_linear(0) <= 0) return 0;
    Real hi = Z1;
    if (accel_linear(hi) > 0) return Z1;
    return bisect([&](const Real& z) { return accel_linear(z); }, Real(0), hi);
  }
  // End of the linear branch: Z1, or the regime I stop.
  Real z_end() const {
    if (passes_z1()) return Z1;
    Real lo = z_peak();
    if (lo == 0) lo = Real("1e-60");
    return bisect([&](const Real& z) { return u_linear(z); }, lo, Z1);
  }
  Real depth() const {
    if (!passes_z1()) return z_end();
    // Paper Eq. 4 in scaled form.
    const Real c = F / (2 * H * Z1);
    return log((H * fr2 - 1 + c * (exp(2 * H * Z1) - 1)) / (F - 1)) / (2 * H);
  }
  // Time to go from z = 0 to z = zb <= z_end within the linear branch.
  Real linear_time(const Real& zb) const {
    using boost::math::quadrature::gauss_kronrod;
    const Real half = zb / 2;
    const Real wmax = sqrt(half);
    // Next to the surface z = (r^2 - Fr^2) / 2, so that u ~ Fr^2 + 2 z ~ r^2 and the integrand
    // r / sqrt(u) stays smooth however small Fr is (z = w^2 would leave a feature of width Fr).
    auto left = [&](const Real& r) {
      const Real z = (r * r - fr2) / 2;
      const Real u = u_linear(z);
      return z > 0 && u > 0 ? Real(r / sqrt(u)) : Real(1);
    };
    auto right = [&](const Real& w) {
      const Real u = u_linear(zb - w * w);
      return u > 0 ? Real(2 * w / sqrt(u)) : Real(2 / sqrt(2 * (k * zb - 1)));
    };
    // Far below the 1e-10 target, and above the ~1e-27 rounding noise of the printed form.
    const Real tol("1e-20");
    return gauss_kronrod<Real, 31>::integrate(left, sqrt(fr2), sqrt(fr2 + 2 * half), 10, tol) +
           gauss_kronrod<Real, 31>::integrate(right, Real(0), wmax, 10, tol);
  }
  // First instant after the speed peak where u < vs2 (the paper's Appendix B end of collision),
  // or the instant of the peak when the peak speed is already below it.
  Real duration_vstar(const Real& vs2) const {
    const Real ze = z_end();
    const Real zp = z_peak() < ze ? z_peak() : ze;
    if (u_linear(zp) <= vs2) return linear_time(zp);
    if (passes_z1() && u1() >= vs2) {
      const Real s = sqrt(H / (F - 1));
      return linear_time(ze) + (atan(sqrt(u1()) * s) - atan(sqrt(vs2) * s)) / sqrt(H * (F - 1));
    }
    return linear_time(bisect([&](const Real& z) { return u_linear(z) - vs2; }, zp, ze));
  }
  Real duration() const {
    const Real ze = z_end();
    Real t = linear_time(ze);
    if (passes_z1()) {
      const Real v1 = sqrt(u1());
      t += atan(v1 * sqrt(H / (F - 1))) / sqrt(H * (F - 1));
    }
    return t;
  }
};

inline double reference_depth(const ScaledDrag& d, double froude) {
  if (d.F <= 1.0) return std::numeric_limits<double>::infinity();
  return static_cast<double>(ReferenceEq12(d, froude).depth());
}

inline double reference_duration_vstar(const ScaledDrag& d, double froude, double vstar) {
  if (d.F <= 1.0) return std::numeric_limits<double>::infinity();
  return static_cast<double>(ReferenceEq12(d, froude).duration_vstar(Real(vstar) * Real(vstar)));
}

inline double reference_duration(const ScaledDrag& d, double froude) {
  if (d.F <= 1.0) return std::numeric_limits<double>::infinity();
  return static_cast<double>(ReferenceEq12(d, froude).duration());
}

}  // namespace regolith::model::test
