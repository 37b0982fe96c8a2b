// Soft-sphere contact law of the embedded DEM: Hertz normal force with restitution damping,
// Mindlin tangential spring with contact history and Coulomb limit, constant-torque rolling
// resistance (docs/dem.md): the law of LIGGGHTS's `model hertz tangential history
// rolling_friction cdt limitForce on`, so that a deck written from the same parameters runs the
// same physics. The parameters of a scene (materials and pair laws) live in one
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
  double kt_over_kn = 0.0;          // k_t / k_n = 6 G* / E*
  double tangential_damping = 0.0;  // gamma_t / sqrt(m* k_n) = c sqrt(4 G* / E*) (LIGGGHTS's ratio)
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
  Vec3 force;            // on body i, from body j
  double normal = 0.0;   // |F_n| [N], damping included (the Coulomb limit's load)
  double elastic = 0.0;  // k_n delta [N] (the rolling torque's load)
};

// Force on body i from body j. n: unit vector from j to i; overlap delta > 0 [m]; v_rel: velocity
// of i's contact point relative to j's [m/s]; the history is advanced by dt. The tangential part
// is the one LIGGGHTS's `tangential history` applies, so that both engines run one law
// (docs/dem.md "Contact law"): the spring advanced by v_t dt and projected onto the current
// tangent plane; sliding when the spring force alone exceeds mu |F_n|, and then the force is the
// spring's, scaled onto the limit, without damping.
inline ContactForce hertz_mindlin_force(const PairCoefficients& pc, double delta, double r_eff,
                                        double m_eff, Vec3 n, Vec3 v_rel, ContactHistory& h,
                                        double dt) {
  const double sqrt_rd = std::sqrt(r_eff * delta);
  const double k_n = (4.0 / 3.0) * pc.e_eff_Pa * sqrt_rd;
  const double f_el = k_n * delta;
  const double v_n = dot(v_rel, n);
  const double sqrt_mk = std::sqrt(m_eff * k_n);
  double f_n = f_el - pc.damping * sqrt_mk * v_n;
  if (f_n < 0.0) f_n = 0.0;   // a contact pushes, never pulls (no cohesion)

  const Vec3 v_t = v_rel - v_n * n;
  Vec3 xi = h.xi + dt * v_t;
  xi = xi - dot(xi, n) * n;
  const double k_t = pc.kt_over_kn * k_n;   // 8 G* sqrt(R* delta)
  const double f_max = pc.friction * f_n;
  const double xi2 = dot(xi, xi);
  Vec3 f_t;
  if (k_t * k_t * xi2 > f_max * f_max) {
    // Sliding: the spring is shortened to what the Coulomb limit allows, and that is the force.
    xi = (f_max / (k_t * std::sqrt(xi2))) * xi;
    f_t = (-k_t) * xi;
  } else {
    f_t = -1.0 * (k_t * xi + (pc.tangential_damping * sqrt_mk) * v_t);
  }
  h.xi = xi;
  return {f_n * n + f_t, f_n, f_el};
}

// Rolling resistance torque on body i (LIGGGHTS's `rolling_friction cdt`, the same law in both
// engines): magnitude mu_r R* k_n delta against the relative angular velocity w_rel = w_i - w_j,
// its component about the normal n removed (no torsion). Body j gets the opposite torque. It is not
// capped: on a contact at rest the torque flips with the spin from step to step, a jitter of
// amplitude |T| dt / I, as in LIGGGHTS.
inline Vec3 rolling_torque(const PairCoefficients& pc, double r_eff, double f_elastic, Vec3 w_rel,
                           Vec3 n) {
  const double w2 = dot(w_rel, w_rel);
  if (!(w2 > 0.0)) return {};
  const Vec3 t = (-pc.rolling_friction * r_eff * f_elastic / std::sqrt(w2)) * w_rel;
  return t - dot(t, n) * n;
}

}  // namespace regolith::dem
