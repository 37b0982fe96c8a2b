// Squared speed along the path for the Eq. 12 law in scaled units, written so that no term
// cancels: the forms the closed-form depth and the duration quadrature are evaluated on.
//
// In the linear-friction branch (z <= Z1), u = v^2 obeys du/dz = 2 (1 - k z - H u), k = F / Z1.
// Forward from the surface (u(0) = Fr^2), with x = 2 H z:
//     u(z) = Fr^2 e^{-x} + 2 z phi1(x) - 2 k z^2 phi2(x)
// Backward from a depth z_e where u(z_e) = u_e, with s = z_e - z, y = 2 H s, c0 = k z_e - 1:
//     u(s) = u_e e^{y} + 2 c0 s psi1(y) - 2 k s^2 psi2(y)
// The printed forms (paper Eq. A.8) subtract terms that grow like 1/H^2 when H -> 0.
#pragma once

#include <cmath>

namespace regolith::model::kinetics {

// Series of sum_{n>=0} (sign x)^n / (n+2)!, for |x| < 0.1: 9 terms reach 1e-18.
inline double phi2_series(double sx) {
  return 0.5 + sx * (1.0 / 6 + sx * (1.0 / 24 + sx * (1.0 / 120 + sx * (1.0 / 720 +
         sx * (1.0 / 5040 + sx * (1.0 / 40320 + sx * (1.0 / 362880 + sx / 3628800)))))));
}

// phi1(x) = (1 - e^{-x}) / x and phi2(x) = (e^{-x} - 1 + x) / x^2 from one expm1. The closed form
// of phi2 has relative error ~ eps / x, so below x = 0.1 it is replaced by its series.
struct Phi {
  double e;      // e^{-x}
  double phi1;
  double phi2;
};
inline Phi phi(double x) {
  // One transcendental: expm1 where e^{-x} is near 1, exp where e^{-x} - 1 is far from 0 (and
  // e^{-x} itself may be tiny, where 1 + expm1 would lose its relative precision).
  if (x >= 0.3) {
    const double e = std::exp(-x);
    const double em = e - 1.0;
    return {e, -em / x, (em + x) / (x * x)};
  }
  const double em = std::expm1(-x);
  if (x < 0.1) {
    const double p2 = phi2_series(-x);
    return {1.0 + em, 1.0 - x * p2, p2};   // phi1 = 1 - x phi2 holds exactly
  }
  return {1.0 + em, -em / x, (em + x) / (x * x)};
}
inline double phi1(double x) { return phi(x).phi1; }
inline double phi2(double x) { return phi(x).phi2; }

// psi1(y) = (e^{y} - 1) / y and psi2(y) = (e^{y} - 1 - y) / y^2, likewise.
struct Psi {
  double e;      // e^{y}
  double psi1;
  double psi2;
};
inline Psi psi(double y) {
  const double em = std::expm1(y);
  if (y < 0.1) {
    const double p2 = phi2_series(y);
    return {1.0 + em, 1.0 + y * p2, p2};
  }
  return {1.0 + em, em / y, (em - y) / (y * y)};
}

// Forward form, valid for 0 <= z <= Z1. fr2 = Fr^2, k = F / Z1.
inline double u_forward(double z, double fr2, double k, double H) {
  const Phi p = phi(2.0 * H * z);
  return fr2 * p.e + 2.0 * z * (p.phi1 - k * z * p.phi2);
}

// Backward form from z_e (u(z_e) = u_e, c0 = k z_e - 1), valid for z_e - s in [0, Z1].
// Accurate while y = 2 H s stays O(1); beyond, its terms grow like e^y and cancel.
inline double u_backward(double s, double u_e, double c0, double k, double H) {
  const Psi p = psi(2.0 * H * s);
  return u_e * p.e + 2.0 * s * (c0 * p.psi1 - k * s * p.psi2);
}

}  // namespace regolith::model::kinetics
