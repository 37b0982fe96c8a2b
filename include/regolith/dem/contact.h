// Soft-sphere contact law of the embedded DEM: Hertz normal force with restitution damping,
// Mindlin tangential spring with contact history and Coulomb limit, constant-torque rolling
// resistance (docs/dem.md). The parameters of a scene (materials and pair laws) live in one
// struct, ContactParameters, so that a second engine (a LIGGGHTS deck) can be written from the
// same numbers; the per-contact force code below only sees the derived PairCoefficients.
#pragma once

#include <cmath>
#include <string>

namespace regolith::dem {

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;
};
inline Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(double s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(Vec3 a) { return std::sqrt(dot(a, a)); }

// Elastic properties of one body class.
struct Material {
  double density_kgpm3 = 2500.0;
  double youngs_modulus_Pa = 5e7;
  double poisson_ratio = 0.24;
};

// What a pair of body classes does on contact.
struct PairLaw {
  double restitution = 0.5;        // normal coefficient of restitution, the one a collision shows
  double friction = 0.5;           // Coulomb sliding friction coefficient
  double rolling_friction = 0.1;   // rolling resistance coefficient (lever arm R_eff)
};

// Every contact parameter of a scene. Defaults: docs/dem.md "Parameters" (glass beads; the
// values and their sources, and which are assumptions).
struct ContactParameters {
  Material bead{2500.0, 5e7, 0.24};
  Material projectile{1909.86, 5e7, 0.24};   // the paper's 1 kg, 10 cm sphere: m / (pi D^3 / 6)
  Material wall{2500.0, 5e7, 0.24};
  PairLaw bead_bead{0.5, 0.5, 0.1};
  PairLaw bead_wall{0.5, 0.5, 0.1};
  PairLaw bead_projectile{0.5, 0.5, 0.1};
  std::string source = "docs/dem.md defaults (E 5e7 Pa, nu 0.24, e 0.5, mu 0.5, mu_r 0.1)";

  // Empty when valid, else a message naming the field, its value and the accepted range.
  std::string check() const;
};

// The pair law reduced to what the force code needs.
struct PairCoefficients {
  double e_eff_Pa = 0.0;        // E* = 1 / ((1 - nu1^2)/E1 + (1 - nu2^2)/E2)
  double g_eff_Pa = 0.0;        // G* = 1 / (2 (2 - nu1)(1 + nu1)/E1 + 2 (2 - nu2)(1 + nu2)/E2)
  double damping = 0.0;         // c of gamma_n = c sqrt(m* k_n), from the restitution
  double friction = 0.0;
  double rolling_friction = 0.0;
};
PairCoefficients pair_coefficients(const Material& a, const Material& b, const PairLaw& law);

// Dimensionless Hertz collision x'' = -x^{3/2} - c x^{1/4} x' (x(0) = 0, x'(0) = 1; the force
// clamped at zero so that it never pulls): its restitution and its contact duration. In SI units
// the contact lasts tau(c) L / v with L = (m* v^2 / k)^{2/5}, k = (4/3) E* sqrt(R*). The
// restitution does not depend on the speed, masses or stiffness: one number per pair law.
struct DimensionlessCollision {
  double restitution = 1.0;
  double contact_time = 0.0;
};
DimensionlessCollision dimensionless_collision(double damping);
// The c that gives restitution e (0.05 <= e <= 1), by root finding on the collision above.
double damping_for_restitution(double restitution);
// tau(0) from the closed form: 2 (5/4)^{2/5} (2/5) B(2/5, 1/2) = 3.2181...
double hertz_dimensionless_contact_time();

// Duration of a collision (the time the force acts: with damping the force reaches zero, and the
// bodies part, slightly before the overlap closes) of a pair (effective radius and mass) at relative normal speed v.
double contact_time_s(const PairCoefficients& pc, double r_eff_m, double m_eff_kg,
                      double speed_mps);
// The Young's modulus (both bodies of one material with Poisson ratio nu) that makes a pair
// collide for `contact_time` at relative speed v.
double youngs_modulus_for_contact_time(double contact_time_s, double restitution,
                                       double poisson_ratio, double r_eff_m, double m_eff_kg,
                                       double speed_mps);
// The restitution LIGGGHTS's `model hertz` must be given (it maps e to its damping with the
// linear-spring relation beta = ln e / sqrt(ln^2 e + pi^2)) to reproduce `damping`.
double linear_spring_restitution(double damping);

// History of one contact: the tangential spring displacement [m].
struct ContactHistory {
  Vec3 xi;
};

struct ContactForce {
  Vec3 force;        // on body i, from body j
  double normal = 0.0;   // |F_n| [N] (for the rolling torque)
};

// Force on body i from body j. n: unit vector from j to i; overlap delta > 0 [m]; v_rel: velocity
// of i's contact point relative to j's [m/s]; the history is advanced by dt.
inline ContactForce hertz_mindlin_force(const PairCoefficients& pc, double delta, double r_eff,
                                        double m_eff, Vec3 n, Vec3 v_rel, ContactHistory& h,
                                        double dt) {
  const double sqrt_rd = std::sqrt(r_eff * delta);
  const double k_n = (4.0 / 3.0) * pc.e_eff_Pa * sqrt_rd;
  const double v_n = dot(v_rel, n);
  double f_n = k_n * delta - pc.damping * std::sqrt(m_eff * k_n) * v_n;
  if (f_n < 0.0) f_n = 0.0;   // a contact pushes, never pulls (no cohesion)

  const Vec3 v_t = v_rel - v_n * n;
  // Rotate the stored spring into the current tangent plane, keeping its length.
  const double xi_len = norm(h.xi);
  Vec3 xi = h.xi - dot(h.xi, n) * n;
  const double xi_proj = norm(xi);
  if (xi_proj > 0.0) xi = (xi_len / xi_proj) * xi;
  xi = xi + dt * v_t;

  const double k_t = 8.0 * pc.g_eff_Pa * sqrt_rd;
  // gamma_t / gamma_n = sqrt(2/3) sqrt(k_t / k_n): the ratio LIGGGHTS's hertz model uses.
  const double gamma_t = pc.damping * std::sqrt(2.0 / 3.0) * std::sqrt(m_eff * k_t);
  Vec3 f_t = -1.0 * (k_t * xi + gamma_t * v_t);
  const double f_t_len = norm(f_t);
  const double f_max = pc.friction * f_n;
  if (f_t_len > f_max) {
    // Sliding: the force sits on the Coulomb limit and the spring is what would give it.
    f_t = (f_t_len > 0.0 ? f_max / f_t_len : 0.0) * f_t;
    xi = (-1.0 / k_t) * (f_t + gamma_t * v_t);
  }
  h.xi = xi;
  return {f_n * n + f_t, f_n};
}

// Rolling resistance torque on body i: magnitude mu_r R* |F_n| against the relative angular
// velocity w_rel = w_i - w_j, but never more than what stops w_rel within one step (so that a
// constant torque does not make a resting contact spin back and forth).
inline Vec3 rolling_torque(const PairCoefficients& pc, double r_eff, double f_n, Vec3 w_rel,
                           double i_red, double dt) {
  const double w = norm(w_rel);
  if (w <= 0.0) return {};
  double t = pc.rolling_friction * r_eff * f_n;
  const double t_stop = i_red * w / dt;
  if (t > t_stop) t = t_stop;
  return (-t / w) * w_rel;
}

}  // namespace regolith::dem
