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

// phi1(x) = (1 - e^{-x}) / x
inline double phi1(double x) {
  if (x < 1e-8) return 1.0 - 0.5 * x;
  return -std::expm1(-x) / x;
}

// phi2(x) = (e^{-x} - 1 + x) / x^2, by its Taylor series where the closed form cancels
// (relative error of the closed form ~ eps / x; the series at x <= 0.5 needs 18 terms).
inline double phi2(double x) {
  if (x < 0.5) {
    double term = 0.5, sum = 0.5;
    for (int n = 1; n < 24; ++n) {
      term *= -x / (n + 2);
      sum += term;
      if (std::fabs(term) < 1e-17 * sum) break;
    }
    return sum;
  }
  return (std::expm1(-x) + x) / (x * x);
}

// psi1(y) = (e^{y} - 1) / y
inline double psi1(double y) {
  if (y < 1e-8) return 1.0 + 0.5 * y;
  return std::expm1(y) / y;
}

// psi2(y) = (e^{y} - 1 - y) / y^2
inline double psi2(double y) {
  if (y < 0.5) {
    double term = 0.5, sum = 0.5;
    for (int n = 1; n < 24; ++n) {
      term *= y / (n + 2);
      sum += term;
      if (term < 1e-17 * sum) break;
    }
    return sum;
  }
  return (std::expm1(y) - y) / (y * y);
}

// Forward form, valid for 0 <= z <= Z1. fr2 = Fr^2, k = F / Z1.
inline double u_forward(double z, double fr2, double k, double H) {
  const double x = 2.0 * H * z;
  return fr2 * std::exp(-x) + 2.0 * z * phi1(x) - 2.0 * k * z * z * phi2(x);
}

// Backward form from z_e (u(z_e) = u_e, c0 = k z_e - 1), valid for z_e - s in [0, Z1].
// Accurate while y = 2 H s stays O(1); beyond, its terms grow like e^y and cancel.
inline double u_backward(double s, double u_e, double c0, double k, double H) {
  const double y = 2.0 * H * s;
  return u_e * std::exp(y) + 2.0 * c0 * s * psi1(y) - 2.0 * k * s * s * psi2(y);
}

}  // namespace regolith::model::kinetics
