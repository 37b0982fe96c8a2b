// The bead-bead contact kernel over a range of listed pairs, several pairs a vector
// (pair_block_impl.h, included by pair_block_*.cpp): compiled for the baseline and, with GCC on
// x86-64, for the AVX2 (x86-64-v3) and AVX-512 (x86-64-v4) levels, one picked when the library
// loads. Every pair gets the bits the scalar law of contact.h gives it (hertz_mindlin_force and
// rolling_torque, as Simulation composed them): the same operations in the same order, each
// correctly rounded in every instruction set, none fused (-ffp-contract=off).
//
// Why: the scalar loop was bound by the latency of its square roots and divisions (five and three
// a touching pair, one after another) and by mispredicted branches (touching or not, sliding or
// not); lanes run several pairs' chains side by side and turn the branches into selects, a pair
// apart included, whose lanes are spent (docs/performance.md section 7).
#pragma once

#include <cstddef>
#include <cstdint>

namespace regolith::dem {

// What the kernel reads and writes, as plain pointers and doubles: the files compiled for wider
// instruction sets call no inline function that another file shares.
struct PairArrays {
  const double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz, *r;   // per bead
  const std::uint32_t *pair_i, *nbr;                           // i and j of each listed pair
  const double *r_eff, *m_eff;                                 // per listed pair
  double* spring;                 // tangential spring of each pair, 3 doubles (ContactHistory)
  double *force, *torque_i, *torque_j;   // results of each pair, 3 doubles (Vec3)
};

// The pair law as the force code uses it (PairCoefficients), with (4/3) E* formed once as the
// scalar code forms it.
struct PairKernelLaw {
  double four_thirds_e_eff_Pa, damping, friction, kt_over_kn, tangential_damping, rolling_friction;
  double dt_s;
};

// Listed pairs k in [begin, end), between beads pair_i[k] and nbr[k]: where they touch, the
// force, the torques and the advanced spring; where they are apart, zeros (the spring is lost).
#define REGOLITH_PAIR_BLOCK_DECL \
  void pair_block(const PairArrays& a, const PairKernelLaw& law, std::size_t begin, std::size_t end)
namespace pair_base { REGOLITH_PAIR_BLOCK_DECL; }
namespace pair_v3 { REGOLITH_PAIR_BLOCK_DECL; }
namespace pair_v4 { REGOLITH_PAIR_BLOCK_DECL; }
// The loop for the best instruction set this processor has.
REGOLITH_PAIR_BLOCK_DECL;
#undef REGOLITH_PAIR_BLOCK_DECL

}  // namespace regolith::dem
