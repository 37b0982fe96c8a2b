// The bead-bead contact kernel (src/dem/pair_block.h) against the scalar law it replaces in the
// engine's loop (sphere_contact, from contact.h's hertz_mindlin_force and rolling_torque): the same
// bits for every pair, in every instruction set the processor has, on contacts that take each
// branch of the law (sticking and sliding springs, a damping force clamped at zero, no relative
// spin), on pairs apart (zeros, the spring lost) and on ranges whose length leaves a partial last
// vector.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "dem/pair_block.h"
#include "dem/sphere_contact.h"

namespace regolith::dem {
namespace {

std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

// Pair q is between beads pair_i[q] and nbr[q], stored at shuffled places; most touch, every
// sixth is apart (one of them at the sum of the radii). What the kernel needs, and how
// often the scalar law takes each branch.
struct Contacts {
  std::vector<double> x, y, z, vx, vy, vz, wx, wy, wz, r;
  std::vector<std::uint32_t> pair_i, nbr;
  std::vector<double> r_eff, m_eff;
  std::vector<Vec3> spring, force, torque_i, torque_j;
  int sliding = 0, clamped = 0, no_spin = 0, apart = 0;
};

Contacts make_contacts(std::size_t pairs, const PairCoefficients& pc, double dt, std::uint32_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), unit(0.0, 1.0);
  Contacts c;
  const std::size_t beads = 2 * pairs;
  for (auto* v : {&c.x, &c.y, &c.z, &c.vx, &c.vy, &c.vz, &c.wx, &c.wy, &c.wz, &c.r}) v->assign(beads, 0.0);
  std::vector<std::uint32_t> place(beads);
  for (std::size_t b = 0; b < beads; ++b) place[b] = static_cast<std::uint32_t>(b);
  std::shuffle(place.begin(), place.end(), rng);
  auto bead = [&](std::uint32_t b, Vec3 p, double r, Vec3 v, Vec3 w) {
    c.x[b] = p.x, c.y[b] = p.y, c.z[b] = p.z;
    c.vx[b] = v.x, c.vy[b] = v.y, c.vz[b] = v.z;
    c.wx[b] = w.x, c.wy[b] = w.y, c.wz[b] = w.z;
    c.r[b] = r;
  };
  auto random_vec = [&](double scale) { return Vec3{scale * u(rng), scale * u(rng), scale * u(rng)}; };
  for (std::size_t q = 0; q < pairs; ++q) {
    const double ri = 0.005 * (1.0 + 0.05 * u(rng)), rj = 0.005 * (1.0 + 0.05 * u(rng));
    Vec3 n = random_vec(1.0);
    n = (1.0 / norm(n)) * n;
    // Overlaps from 1e-6 to 1e-2 of the radii: the bed's range and beyond; gaps for pairs apart.
    double overlap = (ri + rj) * std::pow(10.0, -6.0 + 4.0 * unit(rng));
    if (q % 6 == 5) overlap = q % 12 == 5 ? -overlap : 0.0;
    const Vec3 xj = random_vec(0.1);
    Vec3 xi = xj + (ri + rj - overlap) * n;
    if (q == 5) xi = xj + Vec3{ri + rj, 0.0, 0.0};   // at the sum of the radii, to rounding
    // Approach and separation speeds up to 1 m/s (a fast separation clamps the damped force).
    Vec3 vi = random_vec(0.5), vj = random_vec(0.5);
    Vec3 wi = random_vec(50.0), wj = random_vec(50.0);
    if (q % 7 == 0) wj = wi;   // no relative spin: no rolling torque
    if (q % 11 == 0) vi = vj;  // at rest relative to each other
    const std::uint32_t bi = place[2 * q], bj = place[2 * q + 1];
    bead(bi, xi, ri, vi, wi), bead(bj, xj, rj, vj, wj);
    c.pair_i.push_back(bi), c.nbr.push_back(bj);
    c.r_eff.push_back(ri * rj / (ri + rj));
    const double mi = 2500.0 * ri * ri * ri * 4.18879, mj = 2500.0 * rj * rj * rj * 4.18879;
    c.m_eff.push_back(mi * mj / (mi + mj));
    // Springs from none to far beyond the Coulomb limit: both branches of the tangential law.
    c.spring.push_back(q % 5 == 0 ? Vec3{} : random_vec(std::abs(overlap) * std::pow(10.0, -2.0 + 3.0 * unit(rng))));
  }
  // Results start as garbage: the kernel writes every pair's.
  c.force.assign(pairs, {1.0, 2.0, 3.0}), c.torque_i.assign(pairs, {1.0, 2.0, 3.0}), c.torque_j.assign(pairs, {1.0, 2.0, 3.0});
  for (std::size_t q = 0; q < pairs; ++q) {
    const std::size_t i = c.pair_i[q], j = c.nbr[q];
    const Vec3 d{c.x[i] - c.x[j], c.y[i] - c.y[j], c.z[i] - c.z[j]};
    const double rs = c.r[i] + c.r[j];
    if (dot(d, d) >= rs * rs) {
      ++c.apart;
      continue;
    }
    const double dist = std::sqrt(dot(d, d));
    ContactHistory h{c.spring[q]};
    const ContactForce cf = hertz_mindlin_force(pc, rs - dist, c.r_eff[q], c.m_eff[q], (1.0 / dist) * d,
                                                Vec3{c.vx[i] - c.vx[j], c.vy[i] - c.vy[j], c.vz[i] - c.vz[j]}, h, dt);
    c.clamped += cf.normal == 0.0;
    c.sliding += cf.normal > 0.0 &&
                 std::abs(norm(cf.force - cf.normal * ((1.0 / dist) * d)) - pc.friction * cf.normal) < 1e-9 * cf.normal;
    c.no_spin += c.wx[i] == c.wx[j] && c.wy[i] == c.wy[j] && c.wz[i] == c.wz[j];
  }
  return c;
}

using Kernel = void (*)(const PairArrays&, const PairKernelLaw&, std::size_t, std::size_t);

// The kernel's results for a range of pairs against sphere_contact's (zeros for a pair apart), bit
// for bit, and the pairs outside the range left as they were.
// Lists long enough to meet every branch of the law show that they did.
void expect_scalar_bits(Kernel kernel, const std::string& name, std::size_t pairs, std::uint32_t seed) {
  SCOPED_TRACE(name + ", " + std::to_string(pairs) + " pairs");
  const ContactParameters params;
  const PairCoefficients pc = pair_coefficients(params.bead, params.bead, params.bead_bead);
  const double dt = 8.33e-6;
  Contacts c = make_contacts(pairs, pc, dt, seed);
  if (pairs >= 1000) {
    EXPECT_GT(c.sliding, 100);
    EXPECT_GT(c.clamped, 100);
    EXPECT_GT(c.no_spin, 100);
    EXPECT_GT(c.apart, 100);
    EXPECT_GT(static_cast<int>(pairs) - c.sliding - c.clamped - c.apart, 100);   // sticking springs under load
  }

  std::vector<ContactHistory> want_spring(pairs);
  std::vector<SphereContact> want(pairs);
  for (std::size_t q = 0; q < pairs; ++q) {
    const std::size_t i = c.pair_i[q], j = c.nbr[q];
    const Vec3 d = Vec3{c.x[i], c.y[i], c.z[i]} - Vec3{c.x[j], c.y[j], c.z[j]};
    const double rs = c.r[i] + c.r[j];
    if (dot(d, d) >= rs * rs) continue;   // the engine's test: zeros, the spring lost
    want_spring[q].xi = c.spring[q];
    want[q] = sphere_contact(pc, d, std::sqrt(dot(d, d)), c.r[i], c.r[j], c.r_eff[q], c.m_eff[q],
                             {c.vx[i], c.vy[i], c.vz[i]}, {c.vx[j], c.vy[j], c.vz[j]},
                             {c.wx[i], c.wy[i], c.wz[i]}, {c.wx[j], c.wy[j], c.wz[j]}, want_spring[q], dt);
  }
  // The range leaves the first and the last pair out, which must keep what they held.
  const std::size_t begin = pairs > 2 ? 1 : 0, end = pairs > 2 ? pairs - 1 : pairs;
  for (std::size_t q : {std::size_t{0}, pairs - 1})
    if (q < begin || q >= end) {
      want[q] = {{1.0, 2.0, 3.0}, {1.0, 2.0, 3.0}, {1.0, 2.0, 3.0}};
      want_spring[q].xi = c.spring[q];
    }

  const PairArrays a{c.x.data(), c.y.data(), c.z.data(), c.vx.data(), c.vy.data(), c.vz.data(),
                     c.wx.data(), c.wy.data(), c.wz.data(), c.r.data(), c.pair_i.data(), c.nbr.data(),
                     c.r_eff.data(), c.m_eff.data(), reinterpret_cast<double*>(c.spring.data()),
                     reinterpret_cast<double*>(c.force.data()), reinterpret_cast<double*>(c.torque_i.data()),
                     reinterpret_cast<double*>(c.torque_j.data())};
  const PairKernelLaw law{(4.0 / 3.0) * pc.e_eff_Pa, pc.damping, pc.friction, pc.kt_over_kn,
                          pc.tangential_damping, pc.rolling_friction, dt};
  kernel(a, law, begin, end);

  int wrong = 0;
  for (std::size_t q = 0; q < pairs && wrong < 5; ++q) {
    const Vec3 got[] = {c.force[q], c.torque_i[q], c.torque_j[q], c.spring[q]};
    const Vec3 exp[] = {want[q].force, want[q].torque_i, want[q].torque_j, want_spring[q].xi};
    for (int v = 0; v < 4; ++v)
      for (int e = 0; e < 3; ++e) {
        const double g = (&got[v].x)[e], w = (&exp[v].x)[e];
        if (bits(g) != bits(w)) {
          ADD_FAILURE() << "pair " << q << ", output " << v << " component " << e << ": " << g << " against " << w;
          ++wrong;
        }
      }
  }
}

TEST(PairBlock, EachInstructionSetGivesTheScalarLawsBits) {
  // Ranges of 1 to 4,097 pairs: a partial last vector of every width, and a single pair alone.
  for (std::size_t pairs : {std::size_t{4099}, std::size_t{1}, std::size_t{3}, std::size_t{15}}) {
    expect_scalar_bits(pair_base::pair_block, "baseline", pairs, 17 + static_cast<std::uint32_t>(pairs));
    expect_scalar_bits(pair_block, "the chosen loop", pairs, 29 + static_cast<std::uint32_t>(pairs));
#if defined(REGOLITH_PAIR_X86_LEVELS)
    __builtin_cpu_init();
    if (__builtin_cpu_supports("x86-64-v3"))
      expect_scalar_bits(pair_v3::pair_block, "AVX2", pairs, 31 + static_cast<std::uint32_t>(pairs));
    if (__builtin_cpu_supports("x86-64-v4"))
      expect_scalar_bits(pair_v4::pair_block, "AVX-512", pairs, 37 + static_cast<std::uint32_t>(pairs));
#endif
  }
}

TEST(PairBlock, AnEmptyRangeReadsNothing) {
  const PairArrays a{};   // null arrays: a read would crash
  pair_block(a, PairKernelLaw{}, 0, 0);
}

}  // namespace
}  // namespace regolith::dem
