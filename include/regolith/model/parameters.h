// Inputs of the collision model (Sunday et al. 2022, Eqs. 2, 6, 10-12) and their reduction to the
// three dimensionless numbers that, with the Froude number, fix every Eq. 12 result.
#pragma once

#include <cmath>
#include <optional>
#include <string>

namespace regolith::model {

// A projectile. The cross-section defaults to a sphere's, pi D^2 / 4, and the bulk density to
// m / (pi D^3 / 6); a lander gives both explicitly (D is then the effective diameter
// D' = 2 sqrt(A / pi) of paper Sect. 4.3 when only the area is known).
struct Projectile {
  double mass_kg = 0.0;
  double diameter_m = 0.0;
  std::optional<double> area_m2;               // cross-section facing the surface
  std::optional<double> density_kgpm3;         // projectile bulk density rho_p

  double area() const {                         // [m^2]
    return area_m2 ? *area_m2 : 3.14159265358979323846 * diameter_m * diameter_m / 4.0;
  }
  double density() const {                      // [kg/m^3]
    return density_kgpm3 ? *density_kgpm3
                         : mass_kg / (3.14159265358979323846 * diameter_m * diameter_m * diameter_m / 6.0);
  }
};

struct Material {
  double friction_angle_rad = 0.0;              // internal friction angle phi
  double bulk_density_kgpm3 = 0.0;              // rho_g
};

// Physical scaling of Eqs. 10-12: f_o = alpha mu sqrt(rho_p rho_g) g A z_1, h = eta mu rho_g A,
// z_1 = z1_ratio D. Defaults are the values printed in the paper's Eq. 12.
struct ScalingConstants {
  double alpha = 19.6;
  double eta = 3.7;
  double z1_ratio = 0.4;
};

// The scaling constants with their uncertainty, as `regolith calibrate` writes them to a constants
// file (docs/calibration.md): a full 3x3 covariance in the order (alpha, eta, z1_ratio), zero
// where a constant is taken as exact. The inversion marginalizes over it; predict uses `value`.
struct ScalingConstantsWithCovariance {
  ScalingConstants value;
  double covariance[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  std::string source;      // where the numbers came from (file path, "paper Eq. 12", ...)
};

// Fit constants of the Froude form (paper Sect. 3.1): f_o = f0_prime g, h = h_prime / D,
// z_1 = z1_ratio D. Defaults are the paper's glass-bead fit for a 1 kg, 10 cm sphere.
struct FitConstants {
  double f0_prime_kg = 4.07;
  double h_prime_kg = 1.66;
  double z1_ratio = 0.4;
};

// The Eq. 12 drag law in SI units for one projectile at one gravity.
struct Eq12Drag {
  double mass_kg = 0.0;
  double diameter_m = 0.0;
  double gravity_mps2 = 0.0;
  double f_o_N = 0.0;        // saturated quasi-static friction
  double h_kgpm = 0.0;       // inertial drag coefficient
  double z_1_m = 0.0;        // depth where friction saturates
};

// Dimensionless form: lengths in D, times in sqrt(D/g), speeds in sqrt(g D), forces in m g.
//   dv/dt = 1 - F min(z / Z1, 1) - H v^2
struct ScaledDrag {
  double F = 0.0;    // f_o / (m g)       = f'_o / m
  double H = 0.0;    // h D / m           = h' / m
  double Z1 = 0.0;   // z_1 / D           = z'_1
};

Eq12Drag physical_drag(const Projectile& p, const Material& mat, double gravity_mps2,
                       const ScalingConstants& c = {});
// Inline, as scaled and froude_number: a column of fit-path cases derives them case by case
// (model::depth_fit_columns).
inline Eq12Drag fit_drag(const Projectile& p, double gravity_mps2, const FitConstants& c = {}) {
  Eq12Drag d;
  d.mass_kg = p.mass_kg;
  d.diameter_m = p.diameter_m;
  d.gravity_mps2 = gravity_mps2;
  d.z_1_m = c.z1_ratio * p.diameter_m;
  d.f_o_N = c.f0_prime_kg * gravity_mps2;
  d.h_kgpm = c.h_prime_kg / p.diameter_m;
  return d;
}
inline ScaledDrag scaled(const Eq12Drag& d) {
  // Ratios are formed so that g cancels exactly for the physical path's F (f_o carries one g).
  ScaledDrag s;
  s.F = d.f_o_N / (d.mass_kg * d.gravity_mps2);
  s.H = d.h_kgpm * d.diameter_m / d.mass_kg;
  s.Z1 = d.z_1_m / d.diameter_m;
  return s;
}

inline double froude_number(double speed_mps, double gravity_mps2, double diameter_m) {
  return speed_mps / std::sqrt(gravity_mps2 * diameter_m);
}

// alpha and eta that reproduce a given drag for a projectile and material (paper Sect. 4.1).
struct AlphaEta {
  double alpha = 0.0;
  double eta = 0.0;
};
AlphaEta alpha_eta_from_drag(const Eq12Drag& d, const Projectile& p, const Material& mat);

// A number for a message or warning: `digits` significant digits ("%g" style; inf and nan spelt
// out).
std::string message_number(double v, int digits = 6);

// Checks of user-facing numbers. Each returns a message naming the field, its value and the
// accepted range, or nothing when the value is acceptable.
std::optional<std::string> check_positive_finite(const std::string& field, double value,
                                                 const std::string& unit);
std::optional<std::string> check_non_negative_finite(const std::string& field, double value,
                                                     const std::string& unit);
std::optional<std::string> check_friction_angle_deg(const std::string& field, double value_deg);
std::optional<std::string> check_projectile(const Projectile& p);

}  // namespace regolith::model
