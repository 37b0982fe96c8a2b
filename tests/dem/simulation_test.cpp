#include "regolith/dem/simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

namespace regolith::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;

double sphere_mass(double density, double r) { return density * 4.0 / 3.0 * kPi * r * r * r; }

struct Collision {
  double contact_time_s = 0.0;
  double restitution = 0.0;
  double energy_ratio = 0.0;    // kinetic energy after / before
  double momentum_error = 0.0;  // |p_after - p_before| / |m v|
};

// Two equal beads meeting head-on at relative speed v (or with a sideways offset), no gravity,
// no walls, stepped at t_c / steps_per_contact.
Collision collide(const ContactParameters& cp, double v, double offset_ratio = 0.0,
                  double steps_per_contact = 500.0, int threads = 1) {
  const double r = 0.005;
  const PairCoefficients pc = pair_coefficients(cp.bead, cp.bead, cp.bead_bead);
  const double m = sphere_mass(cp.bead.density_kgpm3, r);
  const double t_c = contact_time_s(pc, 0.5 * r, 0.5 * m, v);
  Beads b;
  b.add({-r - 1e-5, 0.0, 0.0}, r, {0.5 * v, 0.0, 0.0}, {0.0, 0.0, 40.0});
  b.add({r + 1e-5, offset_ratio * r, 0.0}, r, {-0.5 * v, 0.0, 0.0});
  SimulationOptions opt;
  opt.gravity_mps2 = 0.0;
  opt.time_step_s = t_c / steps_per_contact;
  opt.skin_m = 1e-3;
  opt.threads = threads;
  Simulation sim(cp, Container{std::numeric_limits<double>::infinity(), false}, b, {}, opt);
  const double e0 = sim.bead_kinetic_energy_J();
  auto momentum = [&]() {
    const Beads& s = sim.beads();
    return Vec3{m * (s.vx[0] + s.vx[1]), m * (s.vy[0] + s.vy[1]), m * (s.vz[0] + s.vz[1])};
  };
  const Vec3 p0 = momentum();
  std::int64_t in_contact = 0;
  bool touched = false;
  for (int s = 0; s < 100000; ++s) {
    sim.step();
    const Beads& q = sim.beads();
    (void)q;
    const bool touching = sim.bead_contacts() > 0;   // a force acts
    if (touching) touched = true, ++in_contact;
    if (touched && !touching) break;
  }
  Collision c;
  const Beads& q = sim.beads();
  c.contact_time_s = static_cast<double>(in_contact) * opt.time_step_s;
  c.restitution = (q.vx[1] - q.vx[0]) / v;
  c.energy_ratio = sim.bead_kinetic_energy_J() / e0;
  c.momentum_error = norm(momentum() - p0) / (m * v);
  return c;
}

TEST(TwoSphereCollision, UndampedContactTimeIsHertzAndEnergyIsKept) {
  ContactParameters cp;
  cp.bead_bead = {1.0, 0.0, 0.0};   // e = 1, frictionless
  const double v = 0.8, r = 0.005;
  const Collision c = collide(cp, v);
  const PairCoefficients pc = pair_coefficients(cp.bead, cp.bead, cp.bead_bead);
  const double m_eff = 0.5 * sphere_mass(cp.bead.density_kgpm3, r);
  const double k = (4.0 / 3.0) * pc.e_eff_Pa * std::sqrt(0.5 * r);
  const double hertz = hertz_dimensionless_contact_time() * std::pow(m_eff * v * v / k, 0.4) / v;
  // 2 % is the required bound; at 500 steps per contact the step count resolves 0.2 %.
  EXPECT_NEAR(c.contact_time_s / hertz, 1.0, 0.02);
  // Velocity Verlet keeps the energy of a smooth collision to O(dt^2): 1e-4 is the bound.
  EXPECT_NEAR(c.energy_ratio, 1.0, 1e-4);
  EXPECT_NEAR(c.restitution, 1.0, 1e-4);
}

TEST(TwoSphereCollision, RestitutionAndContactTimeAsSet) {
  ContactParameters cp;
  cp.bead_bead = {0.5, 0.5, 0.1};
  for (double v : {0.1, 1.0, 3.0}) {
    const Collision c = collide(cp, v);
    // The required bounds: restitution within 1 %, duration within 2 % of the set values.
    EXPECT_NEAR(c.restitution / 0.5, 1.0, 0.01) << "v = " << v;
    const PairCoefficients pc = pair_coefficients(cp.bead, cp.bead, cp.bead_bead);
    const double r = 0.005, m = sphere_mass(cp.bead.density_kgpm3, r);
    EXPECT_NEAR(c.contact_time_s / contact_time_s(pc, 0.5 * r, 0.5 * m, v), 1.0, 0.02);
  }
}

TEST(TwoSphereCollision, ParametersFromContactTimeGiveThatContactTime) {
  ContactParameters cp;
  const double r = 0.005, m = sphere_mass(cp.bead.density_kgpm3, r), v = 0.5;
  cp.bead.youngs_modulus_Pa = youngs_modulus_for_contact_time(2e-4, 0.7, 0.24, 0.5 * r, 0.5 * m, v);
  cp.bead_bead = {0.7, 0.0, 0.0};
  const Collision c = collide(cp, v);
  EXPECT_NEAR(c.contact_time_s / 2e-4, 1.0, 0.02);   // the required 2 %
  EXPECT_NEAR(c.restitution / 0.7, 1.0, 0.01);       // the required 1 %
}

TEST(TwoSphereCollision, ObliqueFrictionalCollisionConservesMomentum) {
  ContactParameters cp;
  const Collision c = collide(cp, 1.0, 0.6, 50.0);
  // Each kick adds +F and -F; only the division and multiplication by m round: ~1e-16 a step.
  EXPECT_LT(c.momentum_error, 1e-12);
  EXPECT_LT(c.energy_ratio, 1.0);   // friction and damping only remove energy
}

TEST(Floor, SphereAtRestCarriesItsWeightWithTheHertzOverlap) {
  ContactParameters cp;
  const double r = 0.005, g = 9.81;
  Beads b;
  b.add({0.0, 0.0, r}, r);
  const PairCoefficients pw = pair_coefficients(cp.bead, cp.wall, cp.bead_wall);
  const double m = sphere_mass(cp.bead.density_kgpm3, r);
  SimulationOptions opt;
  opt.gravity_mps2 = g;
  opt.time_step_s = contact_time_s(pw, r, m, 0.01) / 50.0;
  Simulation sim(cp, Container{}, b, {}, opt);
  sim.run(20000);
  const double delta = std::pow(m * g / ((4.0 / 3.0) * pw.e_eff_Pa * std::sqrt(r)), 2.0 / 3.0);
  // The oscillation has decayed by e^{-many}: what is left is round-off on a ~1e-6 m overlap.
  EXPECT_NEAR((r - sim.beads().z[0]) / delta, 1.0, 1e-6);
  EXPECT_NEAR(sim.bead_force(0).z / (m * g), 0.0, 1e-6);
}

TEST(Projectile, HeadOnOnABeadRestitutionAsSet) {
  ContactParameters cp;
  cp.bead_projectile = {0.6, 0.0, 0.0};
  const double r = 0.005, big = 0.05, v = 1.0;
  const double m = sphere_mass(cp.bead.density_kgpm3, r), mp = 1.0;
  Beads b;
  b.add({0.0, 0.0, 0.0}, r);
  const PairCoefficients pc = pair_coefficients(cp.bead, cp.projectile, cp.bead_projectile);
  const double m_eff = m * mp / (m + mp), r_eff = r * big / (r + big);
  SimulationOptions opt;
  opt.gravity_mps2 = 0.0;
  opt.time_step_s = contact_time_s(pc, r_eff, m_eff, v) / 500.0;
  Body p;
  p.pos = {0.0, 0.0, r + big + 1e-6};
  p.vel = {0.0, 0.0, -v};
  p.radius_m = big;
  p.mass_kg = mp;
  Simulation sim(cp, Container{std::numeric_limits<double>::infinity(), false}, b, p, opt);
  for (int s = 0; s < 20000; ++s) sim.step();
  const double v_rel = sim.projectile()->vel.z - sim.beads().vz[0];
  EXPECT_NEAR(v_rel / v, 0.6, 0.006);   // the required 1 %
  // Momentum of the pair: only round-off.
  EXPECT_NEAR(mp * sim.projectile()->vel.z + m * sim.beads().vz[0], -mp * v, 1e-12);
}

TEST(Projectile, BouncesOffTheFloorAndTheCylinderWithTheWallLaw) {
  // No beads: the projectile alone against the floor, then against the cylinder, with the
  // bead-wall pair law (restitution 0.7 here) and the projectile's material.
  ContactParameters cp;
  cp.bead_wall = {0.7, 0.0, 0.0};
  const double rp = 0.02, mp = 0.064, v = 1.0, rc = 0.06;
  const PairCoefficients pc = pair_coefficients(cp.projectile, cp.wall, cp.bead_wall);
  SimulationOptions opt;
  opt.gravity_mps2 = 0.0;
  opt.time_step_s = contact_time_s(pc, rp, mp, v) / 500.0;
  for (int wall = 0; wall < 2; ++wall) {
    Body p;
    p.radius_m = rp;
    p.mass_kg = mp;
    if (wall == 0) p.pos = {0.0, 0.0, rp + 1e-6}, p.vel = {0.0, 0.0, -v};
    else p.pos = {rc - rp - 1e-6, 0.0, 0.05}, p.vel = {v, 0.0, 0.0};
    Simulation sim(cp, Container{rc, true}, Beads{}, p, opt);
    for (int s = 0; s < 5000; ++s) sim.step();
    const Vec3 out = sim.projectile()->vel;
    // The required 1 %: the damping is solved for the restitution, the step is t_c / 500.
    EXPECT_NEAR((wall == 0 ? out.z : -out.x) / v, 0.7, 0.007) << (wall == 0 ? "floor" : "cylinder");
    EXPECT_EQ(wall == 0 ? out.x : out.z, 0.0);   // head-on: no sideways push
  }
}

// A lively, dense gas of beads with a projectile ploughing through it.
Simulation gas(double skin, int threads, std::uint32_t seed = 7) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Beads b;
  const double d = 0.01;
  for (int ix = 0; ix < 8; ++ix)
    for (int iy = 0; iy < 8; ++iy)
      for (int iz = 0; iz < 10; ++iz) {
        const double r = 0.5 * d * (0.95 + 0.1 * u(rng));
        b.add({(ix - 3.5) * 0.98 * d + 0.001 * u(rng), (iy - 3.5) * 0.98 * d + 0.001 * u(rng),
               0.006 + iz * 0.98 * d},
              r, {u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5},
              {100.0 * (u(rng) - 0.5), 100.0 * (u(rng) - 0.5), 100.0 * (u(rng) - 0.5)});   // spin: lever arms count
      }
  Body p;
  p.pos = {0.0, 0.0, 0.14};
  p.vel = {0.0, 0.0, -3.0};
  p.radius_m = 0.02;
  p.mass_kg = 0.1;
  SimulationOptions opt;
  opt.gravity_mps2 = 9.81;
  opt.time_step_s = 2e-6;
  opt.skin_m = skin;
  opt.threads = threads;
  opt.parallel_min_beads = 0;   // every loop parallel, however small
  return Simulation(ContactParameters{}, Container{0.05, true}, b, p, opt);
}

TEST(Neighbours, ForcesMatchABruteForceSum) {
  Simulation sim = gas(1e-3, 1);
  const Beads& b = sim.beads();
  ContactParameters cp;
  const PairCoefficients pc = pair_coefficients(cp.bead, cp.bead, cp.bead_bead);
  const std::size_t n = b.size();
  std::vector<Vec3> f(n);
  double fmax = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec3 d{b.x[i] - b.x[j], b.y[i] - b.y[j], b.z[i] - b.z[j]};
      const double dist = norm(d), rs = b.r[i] + b.r[j];
      if (dist >= rs) continue;
      const Vec3 nrm = (1.0 / dist) * d;
      const double mi = sim.bead_mass(i), mj = sim.bead_mass(j);
      const double half = 0.5 * (rs - dist);   // contact point: the middle of the overlap
      const Vec3 v_rel = Vec3{b.vx[i] - b.vx[j], b.vy[i] - b.vy[j], b.vz[i] - b.vz[j]} -
                         cross((b.r[i] - half) * Vec3{b.wx[i], b.wy[i], b.wz[i]} +
                                   (b.r[j] - half) * Vec3{b.wx[j], b.wy[j], b.wz[j]}, nrm);
      ContactHistory h;
      const ContactForce cf = hertz_mindlin_force(pc, rs - dist, b.r[i] * b.r[j] / rs, mi * mj / (mi + mj),
                                                  nrm, v_rel, h, sim.options().time_step_s);
      f[i] = f[i] + cf.force;
      f[j] = f[j] - cf.force;
      fmax = std::max(fmax, norm(cf.force));
    }
  ASSERT_GT(fmax, 0.0);
  std::size_t checked = 0;
  for (std::size_t i = 0; i < n; ++i) {
    // Beads on a wall or the floor, or touching the projectile, carry other forces: skip them.
    const double rho = std::hypot(b.x[i], b.y[i]);
    if (b.z[i] < b.r[i] || rho + b.r[i] > 0.05) continue;
    const Vec3 fs = sim.bead_force(i) + Vec3{0.0, 0.0, sim.bead_mass(i) * 9.81};
    // Same terms, another summation order: round-off of the largest force.
    EXPECT_NEAR(norm(fs - f[i]) / fmax, 0.0, 1e-12) << "bead " << i;
    ++checked;
  }
  EXPECT_GT(checked, n / 2);
}

bool same_state(const Simulation& a, const Simulation& b) {
  const Beads &p = a.beads(), &q = b.beads();
  return p.x == q.x && p.y == q.y && p.z == q.z && p.vx == q.vx && p.wz == q.wz &&
         a.projectile()->pos.z == b.projectile()->pos.z && a.projectile()->vel.z == b.projectile()->vel.z;
}

TEST(Neighbours, SkinDoesNotChangeTheTrajectoryBitwise) {
  // A missed contact or a lost spring would show at once: the sums meet the same nonzero terms
  // in the same order whatever the skin, so the runs agree to the last bit.
  Simulation a = gas(2e-4, 1), b = gas(4e-3, 1);
  a.run(3000), b.run(3000);
  EXPECT_TRUE(same_state(a, b));
  EXPECT_GT(a.list_builds(), b.list_builds());
  EXPECT_GT(a.list_builds(), 3);
  EXPECT_GT(a.projectile()->vel.z, -3.0);   // the projectile has met beads
}

TEST(Determinism, OneAndTwoThreadsGiveTheSameBits) {
  // A thin skin, so that the lists are rebuilt within the run.
  Simulation a = gas(2e-4, 1), b = gas(2e-4, 2), c = gas(2e-4, 2);
  a.run(200), b.run(200), c.run(200);
  EXPECT_GT(a.list_builds(), 1);
  EXPECT_TRUE(same_state(b, c));
  EXPECT_TRUE(same_state(a, b));
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const Vec3& a, const Vec3& b) { return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z); }

// Every number of two states, bit for bit.
void expect_same_state(const SimulationState& a, const SimulationState& b) {
  EXPECT_TRUE(same_bits(a.time_s, b.time_s));
  const Beads &p = a.beads, &q = b.beads;
  ASSERT_EQ(p.size(), q.size());
  for (auto m : {&Beads::x, &Beads::y, &Beads::z, &Beads::vx, &Beads::vy, &Beads::vz, &Beads::wx, &Beads::wy, &Beads::wz})
    EXPECT_EQ(0, std::memcmp((p.*m).data(), (q.*m).data(), sizeof(double) * p.size()));
  ASSERT_EQ(a.projectile.has_value(), b.projectile.has_value());
  if (a.projectile) {
    EXPECT_TRUE(same_bits(a.projectile->pos, b.projectile->pos));
    EXPECT_TRUE(same_bits(a.projectile->vel, b.projectile->vel));
    EXPECT_TRUE(same_bits(a.projectile->omega, b.projectile->omega));
  }
  const ContactState &c = a.contacts, &d = b.contacts;
  EXPECT_EQ(c.steps, d.steps);
  ASSERT_EQ(c.bead_bead.size(), d.bead_bead.size());
  for (std::size_t k = 0; k < c.bead_bead.size(); ++k) {
    EXPECT_EQ(c.bead_bead[k].i, d.bead_bead[k].i);
    EXPECT_EQ(c.bead_bead[k].j, d.bead_bead[k].j);
    EXPECT_TRUE(same_bits(c.bead_bead[k].xi, d.bead_bead[k].xi));
  }
  auto springs = [](const std::vector<BeadSpring>& x, const std::vector<BeadSpring>& y) {
    ASSERT_EQ(x.size(), y.size());
    for (std::size_t k = 0; k < x.size(); ++k) {
      EXPECT_EQ(x[k].i, y[k].i);
      EXPECT_TRUE(same_bits(x[k].xi, y[k].xi));
    }
  };
  springs(c.bead_floor, d.bead_floor);
  springs(c.bead_wall, d.bead_wall);
  springs(c.projectile_bead, d.projectile_bead);
  EXPECT_TRUE(same_bits(c.projectile_floor, d.projectile_floor));
  EXPECT_TRUE(same_bits(c.projectile_wall, d.projectile_wall));
  ASSERT_EQ(c.force.size(), d.force.size());
  for (std::size_t i = 0; i < c.force.size(); ++i) {
    EXPECT_TRUE(same_bits(c.force[i], d.force[i])) << "bead " << i;
    EXPECT_TRUE(same_bits(c.torque[i], d.torque[i])) << "bead " << i;
  }
  EXPECT_TRUE(same_bits(c.projectile_force, d.projectile_force));
  EXPECT_TRUE(same_bits(c.projectile_torque, d.projectile_torque));
}

TEST(SimulationState, ARestoredRunContinuesBitwiseAtEitherThreadCount) {
  // Thin skin: lists are rebuilt every hundred steps or so, and the restored run builds its own
  // at other moments; the springs are keyed by bead pair, so that does not matter.
  Simulation a = gas(2e-4, 1);
  a.run(4000);   // the projectile (3 m/s, 2 cm above the gas) is among the beads by 6 ms
  const SimulationState s = a.export_state();
  // The state carries springs of every kind the gas has by now: bead-bead, floor, wall, projectile.
  EXPECT_GT(s.contacts.bead_bead.size(), 100u);
  EXPECT_FALSE(s.contacts.bead_floor.empty());
  EXPECT_FALSE(s.contacts.bead_wall.empty());
  EXPECT_FALSE(s.contacts.projectile_bead.empty());
  EXPECT_EQ(s.contacts.steps, 4000);
  SimulationOptions two = a.options();
  two.threads = 2;   // gas() runs every loop in parallel however small
  Simulation b(ContactParameters{}, Container{0.05, true}, s, a.options());
  Simulation c(ContactParameters{}, Container{0.05, true}, s, two);
  expect_same_state(b.export_state(), s);   // restore then export: the same state
  a.run(300), b.run(300), c.run(300);
  EXPECT_GT(b.list_builds(), 1);
  expect_same_state(b.export_state(), a.export_state());
  expect_same_state(c.export_state(), a.export_state());
}

TEST(SimulationState, WithoutItsSpringsOrItsForcesTheRunDiffers) {
  // What a restore must carry: a run from the bodies alone (forces recomputed, which advances
  // every spring once more from zero) or without the springs is another run.
  Simulation a = gas(1e-3, 1);
  a.run(4000);
  SimulationState s = a.export_state();
  Simulation no_forces(ContactParameters{}, Container{0.05, true}, s.beads, s.projectile, a.options());
  s.contacts.bead_bead.clear();
  Simulation no_springs(ContactParameters{}, Container{0.05, true}, s, a.options());
  a.run(200), no_forces.run(200), no_springs.run(200);
  EXPECT_FALSE(same_state(a, no_forces));
  EXPECT_FALSE(same_state(a, no_springs));
}

TEST(SimulationState, AStateNoRunCouldHaveIsRejected) {
  Simulation a = gas(1e-3, 1);
  a.run(100);
  SimulationState s = a.export_state();
  const std::uint32_t last = static_cast<std::uint32_t>(s.beads.size() - 1);
  s.contacts.bead_bead.push_back({0, last, {1e-6, 0.0, 0.0}});   // two beads far apart
  EXPECT_THROW(Simulation(ContactParameters{}, Container{0.05, true}, s, a.options()), std::invalid_argument);
  s = a.export_state();
  s.contacts.force.pop_back();
  EXPECT_THROW(Simulation(ContactParameters{}, Container{0.05, true}, s, a.options()), std::invalid_argument);
  s = a.export_state();
  s.contacts.bead_floor.push_back({last + 1, {}});
  EXPECT_THROW(Simulation(ContactParameters{}, Container{0.05, true}, s, a.options()), std::invalid_argument);
  // Not after an edit of the beads, before the forces follow it.
  a.mutable_beads();
  EXPECT_THROW(a.export_state(), std::logic_error);
}

}  // namespace
}  // namespace regolith::dem
