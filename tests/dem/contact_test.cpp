#include "regolith/dem/contact.h"

#include <gtest/gtest.h>

#include <cmath>

namespace regolith::dem {
namespace {

TEST(DimensionlessCollision, UndampedDurationMatchesHertzClosedForm) {
  const double tau = dimensionless_collision(0.0).contact_time;
  // RK4 at h = 5e-5 with linear end interpolation: far below 1e-6.
  EXPECT_NEAR(tau / hertz_dimensionless_contact_time(), 1.0, 1e-6);
  // The textbook form t_c = 2.868 (m*^2 / (R* E*^2 v))^{1/5} is tau(0) (3/4)^{2/5}.
  EXPECT_NEAR(hertz_dimensionless_contact_time() * std::pow(0.75, 0.4), 2.868, 5e-4);
  // Without damping the bodies part at the speed they met.
  EXPECT_NEAR(dimensionless_collision(0.0).restitution, 1.0, 1e-6);
}

TEST(DimensionlessCollision, DampingReproducesTheRequestedRestitution) {
  for (double e : {0.1, 0.3, 0.5, 0.8, 0.97}) {
    const double c = damping_for_restitution(e);
    EXPECT_GT(c, 0.0);
    // Root finder stops at ~2^-36 relative in c; the restitution follows to ~1e-9.
    EXPECT_NEAR(dimensionless_collision(c).restitution, e, 1e-8) << "e = " << e;
  }
  EXPECT_EQ(damping_for_restitution(1.0), 0.0);
}

TEST(DimensionlessCollision, LinearSpringRestitutionIsSmallerForTheSameDamping) {
  // The linear-spring mapping LIGGGHTS uses gives, for Hertz damping ~delta^{1/4}, a different
  // restitution for the same c; the carried-over value must round-trip through its formula.
  const double c = damping_for_restitution(0.5);
  const double e_lin = linear_spring_restitution(c);
  const double beta = -std::log(e_lin) / std::sqrt(std::log(e_lin) * std::log(e_lin) + M_PI * M_PI);
  // Closed-form inverse: exact up to round-off.
  EXPECT_NEAR(beta * std::sqrt(5.0), c, 1e-12);
}

TEST(PairCoefficients, EffectiveModuliOfEqualMaterials) {
  const Material m{2500.0, 7e10, 0.24};
  const PairCoefficients pc = pair_coefficients(m, m, {0.5, 0.3, 0.1});
  // Exact algebra: E* = E / (2 (1 - nu^2)), G* = E / (4 (2 - nu)(1 + nu)).
  EXPECT_NEAR(pc.e_eff_Pa / (7e10 / (2.0 * (1.0 - 0.24 * 0.24))), 1.0, 1e-14);
  EXPECT_NEAR(pc.g_eff_Pa / (7e10 / (4.0 * (2.0 - 0.24) * 1.24)), 1.0, 1e-14);
}

TEST(ContactTime, YoungsModulusFromContactTimeRoundTrips) {
  const double r_eff = 0.0025, m_eff = 6.5e-4, v = 0.7;
  const double e = 0.5, nu = 0.24;
  const double E = youngs_modulus_for_contact_time(1e-4, e, nu, r_eff, m_eff, v);
  const Material mat{2500.0, E, nu};
  const PairCoefficients pc = pair_coefficients(mat, mat, {e, 0.5, 0.1});
  // Closed-form inversion of the same scaling; only the memoized damping's root tolerance enters.
  EXPECT_NEAR(contact_time_s(pc, r_eff, m_eff, v) / 1e-4, 1.0, 1e-9);
}

TEST(TangentialSpring, GrowsLinearlyThenSitsOnTheCoulombLimit) {
  const Material m{2500.0, 5e7, 0.24};
  const PairCoefficients pc = pair_coefficients(m, m, {1.0, 0.4, 0.0});   // no damping
  ContactHistory h;
  const double delta = 1e-5, r_eff = 0.0025, m_eff = 6e-4, dt = 1e-6;
  const Vec3 n{0, 0, 1}, v{1e-3, 0, 0};
  const double k_t = 8.0 * pc.g_eff_Pa * std::sqrt(r_eff * delta);
  const double f_n = (4.0 / 3.0) * pc.e_eff_Pa * std::sqrt(r_eff) * std::pow(delta, 1.5);
  ContactForce f = hertz_mindlin_force(pc, delta, r_eff, m_eff, n, v, h, dt);
  // One step of a spring: F_t = -k_t v dt, exactly (up to round-off).
  EXPECT_NEAR(f.force.x / (-k_t * v.x * dt), 1.0, 1e-12);
  EXPECT_NEAR(f.normal / f_n, 1.0, 1e-12);
  for (int i = 0; i < 100000; ++i) f = hertz_mindlin_force(pc, delta, r_eff, m_eff, n, v, h, dt);
  // Sliding: |F_t| = mu F_n to round-off, opposing the motion; the spring is what gives it.
  EXPECT_NEAR(-f.force.x / (0.4 * f.normal), 1.0, 1e-12);
  EXPECT_NEAR(h.xi.x * k_t / (0.4 * f.normal), 1.0, 1e-12);
  // Reversing the motion unloads the spring at once: the force drops below the limit.
  f = hertz_mindlin_force(pc, delta, r_eff, m_eff, n, {-1e-3, 0, 0}, h, dt);
  EXPECT_LT(std::abs(f.force.x), 0.4 * f.normal);
}

TEST(RollingTorque, OpposesRollingWithTheElasticLoadAndNoTorsion) {
  PairCoefficients pc;
  pc.rolling_friction = 0.1;
  const Vec3 n{0.0, 0.0, 1.0};
  const Vec3 t = rolling_torque(pc, 0.005, 2.0, {0.0, 3.0, 0.0}, n);
  EXPECT_NEAR(t.y, -0.1 * 0.005 * 2.0, 1e-15);   // exact product
  // Not capped: a tiny spin meets the full torque (LIGGGHTS's cdt), so a resting contact jitters.
  const Vec3 s = rolling_torque(pc, 0.005, 2.0, {0.0, 1e-9, 0.0}, n);
  EXPECT_NEAR(s.y, -0.1 * 0.005 * 2.0, 1e-15);
  // A spin about the normal (torsion) meets no torque; a tilted spin meets its rolling part only.
  const Vec3 z = rolling_torque(pc, 0.005, 2.0, {0.0, 0.0, 5.0}, n);
  EXPECT_EQ(norm(z), 0.0);
  const Vec3 tilt = rolling_torque(pc, 0.005, 2.0, {0.0, 3.0, 4.0}, n);
  EXPECT_NEAR(tilt.y, -0.1 * 0.005 * 2.0 * 0.6, 1e-15);   // |w_roll| / |w| = 3/5
  EXPECT_EQ(tilt.z, 0.0);
  EXPECT_EQ(norm(rolling_torque(pc, 0.005, 2.0, {}, n)), 0.0);   // no spin, no torque (no NaN)
}

TEST(TangentialSpring, SlidingForceIsTheScaledSpringWithoutDamping) {
  // LIGGGHTS's history model: the sliding test is on the spring force alone, and a sliding
  // contact carries mu F_n along the spring, its damping dropped.
  const Material m{2500.0, 5e7, 0.24};
  const PairCoefficients pc = pair_coefficients(m, m, {0.5, 0.4, 0.0});   // damped
  const double delta = 1e-5, r_eff = 0.0025, m_eff = 6e-4, dt = 1e-6;
  const Vec3 n{0, 0, 1};
  ContactHistory h;
  h.xi = {1e-3, 0.0, 0.0};   // far beyond the limit
  const ContactForce f = hertz_mindlin_force(pc, delta, r_eff, m_eff, n, {0.0, 2e-3, 0.0}, h, dt);
  const Vec3 xi_advanced{1e-3, 2e-9, 0.0};
  // The force lies along the advanced spring, of length mu F_n: no damping term along v_t.
  EXPECT_NEAR(norm(f.force - f.normal * n) / (0.4 * f.normal), 1.0, 1e-12);
  EXPECT_NEAR(f.force.y / f.force.x, xi_advanced.y / xi_advanced.x, 1e-12);
  // Below the limit the damping acts: a spring at rest, a tangential speed, a force -gamma_t v_t.
  ContactHistory h0;
  const ContactForce g = hertz_mindlin_force(pc, delta, r_eff, m_eff, n, {0.0, 1e-6, 0.0}, h0, dt);
  const double k_n = (4.0 / 3.0) * pc.e_eff_Pa * std::sqrt(r_eff * delta);
  const double k_t = 8.0 * pc.g_eff_Pa * std::sqrt(r_eff * delta);
  const double gamma_t = pc.damping * std::sqrt(2.0 / 3.0) * std::sqrt(m_eff * k_t);
  EXPECT_NEAR(g.force.y / (-(k_t * 1e-6 * dt + gamma_t * 1e-6)), 1.0, 1e-12);
  EXPECT_NEAR(g.elastic / (k_n * delta), 1.0, 1e-12);
}

TEST(ContactParameters, CheckNamesTheField) {
  ContactParameters p;
  EXPECT_EQ(p.check(), "");
  p.bead_wall.restitution = 0.0;
  EXPECT_NE(p.check().find("bead_wall.restitution = 0"), std::string::npos) << p.check();
  p = {};
  p.bead.youngs_modulus_Pa = -1.0;
  EXPECT_NE(p.check().find("bead.youngs_modulus_Pa"), std::string::npos);
}

}  // namespace
}  // namespace regolith::dem
