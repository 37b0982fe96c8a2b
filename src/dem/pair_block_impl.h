// pair_block (pair_block.h) for one instruction set: included by one pair_block_*.cpp, with
// REGOLITH_PAIR_LANES naming its namespace. Only this file's own always-inline functions and
// builtins are used, so that nothing compiled for a wider instruction set can stand in, at link
// time, for a function another file calls.
//
// Each step below is the scalar law's step (contact.h's hertz_mindlin_force and rolling_torque,
// and the sphere-sphere composition of simulation.cpp) written on lanes in the same order; a
// branch of the scalar law is a select between both sides, computed in every lane (a side a lane
// does not take may hold inf or NaN, never used).
#include <cstddef>
#include <cstdint>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include "pair_block.h"

namespace regolith::dem::REGOLITH_PAIR_LANES {
namespace {

// One register a vector, of the widest width the instruction set has.
#if defined(__AVX512F__)
using V = double __attribute__((vector_size(64)));
#elif defined(__AVX__)
using V = double __attribute__((vector_size(32)));
#else
using V = double __attribute__((vector_size(16)));
#endif
constexpr std::size_t kWidth = sizeof(V) / sizeof(double);

#define REGOLITH_PAIR_LANE inline __attribute__((always_inline))

REGOLITH_PAIR_LANE V splat(double c) { return V{} + c; }

// Correctly rounded in every lane, as the scalar square root.
REGOLITH_PAIR_LANE V sqrt_lanes(V x) {
#if defined(__AVX512F__)
  // The zero-masked form with every lane set: _mm512_sqrt_pd's undefined pass-through trips GCC
  // 12's -Wmaybe-uninitialized.
  return reinterpret_cast<V>(_mm512_maskz_sqrt_pd(static_cast<__mmask8>(0xFF), reinterpret_cast<__m512d>(x)));
#elif defined(__AVX__)
  return reinterpret_cast<V>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(x)));
#elif defined(__SSE2__)
  return reinterpret_cast<V>(_mm_sqrt_pd(reinterpret_cast<__m128d>(x)));
#else
  V r;
  for (std::size_t l = 0; l < kWidth; ++l) r[l] = __builtin_sqrt(x[l]);
  return r;
#endif
}

// Vec3's operations (contact.h), component by component in the same order.
struct L3 {
  V x, y, z;
};
REGOLITH_PAIR_LANE L3 add(L3 a, L3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
REGOLITH_PAIR_LANE L3 sub(L3 a, L3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
REGOLITH_PAIR_LANE L3 scale(V s, L3 a) { return {s * a.x, s * a.y, s * a.z}; }
REGOLITH_PAIR_LANE V dot(L3 a, L3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
REGOLITH_PAIR_LANE L3 cross(L3 a, L3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
// where mask: a, else b.
template <class M>
REGOLITH_PAIR_LANE L3 select(M mask, L3 a, L3 b) {
  return {mask ? a.x : b.x, mask ? a.y : b.y, mask ? a.z : b.z};
}

// Lane l from p[idx[l] * stride + offset].
REGOLITH_PAIR_LANE V gather(const double* p, const std::uint32_t* idx, std::size_t stride = 1,
                            std::size_t offset = 0) {
  V v;
  for (std::size_t l = 0; l < kWidth; ++l) v[l] = p[idx[l] * stride + offset];
  return v;
}
REGOLITH_PAIR_LANE L3 gather3(const double* p, const std::uint32_t* idx) {
  return {gather(p, idx, 3, 0), gather(p, idx, 3, 1), gather(p, idx, 3, 2)};
}
REGOLITH_PAIR_LANE void scatter3(double* p, const std::uint32_t* idx, std::size_t lanes, L3 v) {
  for (std::size_t l = 0; l < lanes; ++l) {
    double* q = p + static_cast<std::size_t>(idx[l]) * 3;
    q[0] = v.x[l], q[1] = v.y[l], q[2] = v.z[l];
  }
}

}  // namespace

void pair_block(const PairArrays& a, const PairKernelLaw& law, std::size_t begin, std::size_t end) {
  const double dt = law.dt_s;
  for (std::size_t at = begin; at < end; at += kWidth) {
    // A last, partial vector repeats its last pair in the spare lanes, whose results are not kept.
    const std::size_t lanes = end - at < kWidth ? end - at : kWidth;
    std::uint32_t k[kWidth], i[kWidth], j[kWidth];
    for (std::size_t l = 0; l < kWidth; ++l) {
      k[l] = static_cast<std::uint32_t>(at + (l < lanes ? l : lanes - 1));
      i[l] = a.pair_i[k[l]], j[l] = a.nbr[k[l]];
    }
    const V ri = gather(a.r, i), rj = gather(a.r, j);
    const L3 d = {gather(a.x, i) - gather(a.x, j), gather(a.y, i) - gather(a.y, j), gather(a.z, i) - gather(a.z, j)};
    // The engine's test: a pair apart gets no force and loses its spring.
    const V rs = ri + rj;
    const V d2 = dot(d, d);
    const auto apart = d2 >= rs * rs;
    const L3 vi = {gather(a.vx, i), gather(a.vy, i), gather(a.vz, i)};
    const L3 vj = {gather(a.vx, j), gather(a.vy, j), gather(a.vz, j)};
    const L3 wi = {gather(a.wx, i), gather(a.wy, i), gather(a.wz, i)};
    const L3 wj = {gather(a.wx, j), gather(a.wy, j), gather(a.wz, j)};
    const V r_eff = gather(a.r_eff, k), m_eff = gather(a.m_eff, k);

    // The sphere-sphere geometry (simulation.cpp's sphere_contact).
    const V dist = sqrt_lanes(d2);
    const L3 nrm = scale(1.0 / dist, d);
    const V delta = ri + rj - dist;
    const V cri = ri - 0.5 * delta, crj = rj - 0.5 * delta;
    const L3 v_rel = sub(sub(vi, vj), cross(add(scale(cri, wi), scale(crj, wj)), nrm));

    // hertz_mindlin_force.
    const V sqrt_rd = sqrt_lanes(r_eff * delta);
    const V k_n = law.four_thirds_e_eff_Pa * sqrt_rd;
    const V f_el = k_n * delta;
    const V v_n = dot(v_rel, nrm);
    const V sqrt_mk = sqrt_lanes(m_eff * k_n);
    V f_n = f_el - law.damping * sqrt_mk * v_n;
    f_n = f_n < 0.0 ? splat(0.0) : f_n;
    const L3 v_t = sub(v_rel, scale(v_n, nrm));
    L3 xi = add(gather3(a.spring, k), scale(splat(dt), v_t));
    xi = sub(xi, scale(dot(xi, nrm), nrm));
    const V k_t = law.kt_over_kn * k_n;
    const V f_max = law.friction * f_n;
    const V xi2 = dot(xi, xi);
    const auto sliding = k_t * k_t * xi2 > f_max * f_max;
    const L3 xi_slid = scale(f_max / (k_t * sqrt_lanes(xi2)), xi);
    const L3 f_t = select(sliding, scale(-k_t, xi_slid),
                          scale(splat(-1.0), add(scale(k_t, xi), scale(law.tangential_damping * sqrt_mk, v_t))));
    xi = select(sliding, xi_slid, xi);
    const L3 force = add(scale(f_n, nrm), f_t);

    // The torques, rolling_torque's included (none where the relative spin is zero).
    const L3 zero{splat(0.0), splat(0.0), splat(0.0)};
    const L3 c = cross(nrm, sub(force, scale(f_n, nrm)));
    const L3 w_rel = sub(wi, wj);
    const V w2 = dot(w_rel, w_rel);
    const L3 t = scale(-law.rolling_friction * r_eff * f_el / sqrt_lanes(w2), w_rel);
    const L3 roll = select(w2 > 0.0, sub(t, scale(dot(t, nrm), nrm)), zero);
    const L3 torque_i = add(scale(-cri, c), roll), torque_j = sub(scale(-crj, c), roll);

    scatter3(a.spring, k, lanes, select(apart, zero, xi));
    scatter3(a.force, k, lanes, select(apart, zero, force));
    scatter3(a.torque_i, k, lanes, select(apart, zero, torque_i));
    scatter3(a.torque_j, k, lanes, select(apart, zero, torque_j));
  }
}

}  // namespace regolith::dem::REGOLITH_PAIR_LANES
